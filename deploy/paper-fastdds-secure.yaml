# The paper's case study as a multi-process DDS deployment, in lockstep, with DDS
# Security on: authentication (PKI-DH), access control and encryption (AES-GCM).
# Otherwise as deploy/paper-fastdds.yaml; the outputs are byte-identical to it.
# First: build/release/bin/fbsched security init security/paper-fastdds-secure deploy/paper-fastdds-secure.yaml
# Run:   build/release/bin/fbsched-launch deploy/paper-fastdds-secure.yaml
name: paper-fastdds-secure
vendor: fastdds
domain: 19
run:
  scenario: scenarios/paper.yaml
  policy: ffs
  noise: 0.1
  seed: 1
out: results/paper-fastdds-secure-${policy}
summary: ${out}/summary.json
timeout: 120
# DDS Security (docs/security.md): every process runs on its own identity in
# security/<name>/identities/<process>, written by
#   fbsched security init security/paper-fastdds-secure deploy/paper-fastdds-secure.yaml
security:
  dir: security/${name}
processes:
  - name: logger
    component: logger
    args: [--out, "${out}"]
  - name: plant
    component: plant
  - name: scheduler
    component: scheduler
    until: stop
  - name: executor
    component: executor
