# The paper's case study as a multi-process DDS deployment, in lockstep.
# Every process on fastdds.
# Run: fbsched-launch deploy/paper-fastdds.yaml [--set policy=ideal] [--set noise=0]
# The logger's outputs equal `fbsched simulate` byte for byte (docs/deploy.md).
name: paper-fastdds
vendor: fastdds
domain: 19
# The run, named once: the launcher checks the scenario before it starts
# anything and passes --scenario, --policy, --noise and --seed to every component.
run:
  scenario: scenarios/paper.yaml
  policy: ffs
  noise: 0.1
  seed: 1
out: results/paper-fastdds-${policy}
summary: ${out}/summary.json
timeout: 120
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
