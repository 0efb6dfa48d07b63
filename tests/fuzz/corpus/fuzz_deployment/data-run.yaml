# A run: block names the scenario and the run parameters once; the launcher
# checks the scenario and passes them to every component.
name: run
run:
  scenario: scenario.yaml
  policy: ideal
  noise: 0.05
  seed: 7
  duration: 0.5
timeout: 20
processes:
  - name: a
    component: test-child
    args: [dump, "${out}/a.txt"]
  - name: b                       # its own --policy wins over run.policy
    component: test-child
    args: [dump, "${out}/b.txt", --policy, open]
  - name: c                       # opts out of the run arguments
    component: test-child
    run_args: false
    args: [dump, "${out}/c.txt"]
  - name: tool                    # a command gets none; the variables still work
    command: [sh, -c, "echo $0 $1 $2 $3", "${policy}", "${noise}", "${seed}", "${duration}"]
