# A paper run paced at real time (4 s wall), so a test can kill a component
# mid-run. tests/integration/launcher_kill.py
name: slow
vendor: fastdds
domain: 31
scenario: ../../../deploy/scenarios/paper.yaml
timeout: 60
processes:
  - name: logger
    component: logger
    args: [--scenario, "${scenario}", --out, "${out}"]
  - name: plant
    component: plant
    args: [--scenario, "${scenario}"]
  - name: scheduler
    component: scheduler
    until: stop
    args: [--scenario, "${scenario}"]
  - name: executor
    component: executor
    args: [--scenario, "${scenario}", --speed, "1"]
