# The paper's case study as a multi-process DDS deployment, in lockstep.
# Mixed vendors: scheduler and logger on Cyclone DDS, plant and executor on Fast DDS.
# Run: fbsched-launch deploy/paper-mixed.yaml [--set policy=ideal] [--set noise=0]
# The logger's outputs equal `fbsched simulate` byte for byte (docs/deploy.md).
name: paper-mixed
vars:
  policy: ffs
  noise: "0.1"
  seed: "1"
vendor: fastdds
domain: 21
scenario: scenarios/paper.yaml
out: results/paper-mixed-${policy}
summary: ${out}/summary.json
timeout: 120
processes:
  - name: logger
    component: logger
    args: [--scenario, "${scenario}", --policy, "${policy}", --noise, "${noise}", --seed, "${seed}", --out, "${out}"]
    vendor: cyclonedds
  - name: plant
    component: plant
    args: [--scenario, "${scenario}", --policy, "${policy}", --noise, "${noise}", --seed, "${seed}"]
  - name: scheduler
    component: scheduler
    until: stop
    args: [--scenario, "${scenario}", --policy, "${policy}", --noise, "${noise}", --seed, "${seed}"]
    vendor: cyclonedds           # the scheduler speaks Cyclone DDS; the rest Fast DDS
  - name: executor
    component: executor
    args: [--scenario, "${scenario}", --policy, "${policy}", --noise, "${noise}", --seed, "${seed}"]
