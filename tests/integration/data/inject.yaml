# Issue 5 "bad commands": the paper run with an injector publishing malformed
# period commands next to the real scheduler. tests/integration/bad_commands.py
# The lockstep run is paced (--speed 2: 2 s wall) and the injector attacks
# reports 10..55, so its last burst has over a second to arrive before the run
# ends: unpaced, the run lasts 0.3 s, and an injector held off the CPU for
# 90 ms (a loaded CI machine) sent its last bursts after the executor's last
# report, which left them uncounted (CI: 64 of 80 rejected).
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
    args: [--from, "10", --every, "5", --count, "10"]
  - name: executor
    component: executor
    args: [--scenario, "${scenario}", --policy, "${policy}", --noise, "${noise}", --scheduler-timeout, "2",
           --speed, "2"]
