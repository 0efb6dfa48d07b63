# Issue 5 "bad commands": the paper run with an injector publishing malformed
# period commands next to the real scheduler. tests/integration/bad_commands.py
name: inject
vars: {policy: ffs, noise: "0.1"}
vendor: fastdds
domain: 30
scenario: ../../../deploy/scenarios/paper.yaml
summary: ${out}/summary.json
timeout: 90
processes:
  - name: logger
    component: logger
    args: [--scenario, "${scenario}", --policy, "${policy}", --noise, "${noise}", --out, "${out}"]
  - name: plant
    component: plant
    args: [--scenario, "${scenario}", --policy, "${policy}", --noise, "${noise}"]
  - name: scheduler
    component: scheduler
    until: stop
    args: [--scenario, "${scenario}", --policy, "${policy}", --noise, "${noise}"]
  - name: injector
    component: test-injector
    until: stop
    args: [--from, "50", --every, "10", --count, "10"]
  - name: executor
    component: executor
    args: [--scenario, "${scenario}", --policy, "${policy}", --noise, "${noise}", --scheduler-timeout, "2"]
