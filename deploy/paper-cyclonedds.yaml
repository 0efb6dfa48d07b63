# The paper's case study as a multi-process DDS deployment, in lockstep.
# Every process on cyclonedds.
# Run: fbsched-launch deploy/paper-cyclonedds.yaml [--set policy=ideal] [--set noise=0]
# The logger's outputs equal `fbsched simulate` byte for byte (docs/deploy.md).
name: paper-cyclonedds
vars:
  policy: ffs
  noise: "0.1"
  seed: "1"
vendor: cyclonedds
domain: 20
scenario: scenarios/paper.yaml
out: results/paper-cyclonedds-${policy}
summary: ${out}/summary.json
timeout: 120
processes:
  - name: logger
    component: logger
    args: [--scenario, "${scenario}", --policy, "${policy}", --noise, "${noise}", --seed, "${seed}", --out, "${out}"]
  - name: plant
    component: plant
    args: [--scenario, "${scenario}", --policy, "${policy}", --noise, "${noise}", --seed, "${seed}"]
  - name: scheduler
    component: scheduler
    until: stop
    args: [--scenario, "${scenario}", --policy, "${policy}", --noise, "${noise}", --seed, "${seed}"]
  - name: executor
    component: executor
    args: [--scenario, "${scenario}", --policy, "${policy}", --noise, "${noise}", --seed, "${seed}"]
