# The paper's case study as a multi-process DDS deployment, in lockstep.
# Mixed vendors: scheduler and logger on Cyclone DDS, plant and executor on Fast DDS.
# Run: fbsched-launch deploy/paper-mixed.yaml [--set policy=ideal] [--set noise=0]
# The logger's outputs equal `fbsched simulate` byte for byte (docs/deploy.md).
name: paper-mixed
vendor: fastdds
domain: 21
# The run, named once: the launcher checks the scenario before it starts
# anything and passes --scenario, --policy, --noise and --seed to every component.
run:
  scenario: scenarios/paper.yaml
  policy: ffs
  noise: 0.1
  seed: 1
out: results/paper-mixed-${policy}
summary: ${out}/summary.json
timeout: 120
processes:
  - name: logger
    component: logger
    args: [--out, "${out}"]
    vendor: cyclonedds
  - name: plant
    component: plant
  - name: scheduler
    component: scheduler
    until: stop
    vendor: cyclonedds           # the scheduler speaks Cyclone DDS; the rest Fast DDS
  - name: executor
    component: executor
