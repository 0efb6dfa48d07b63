# Arguments, environment, variables and a plain command.
name: env
vendor: cyclonedds
processes:
  - name: dumper
    component: test-child
    env: {FBSCHED_TEST_VAR: "${name}-${domain}"}
    args: [dump, "${out}/dump.txt"]
  - name: shell
    command: [sh, -c, "echo hello from sh; echo $0", "${out}"]
  - name: late
    component: test-child
    start_delay: 0.3
    fbsched_args: false
    args: [dump, "${out}/late.txt"]
