# A fleet (issue 6): one scheduler steers 100 executors in real time, hosted
# 50 per process, each with its own executor id, scenario (cycling over three
# task sets) and seed; plants run inside the executors. Every report must get
# its command before the next one (missed_decisions in fleet.csv).
# Run: fbsched-launch deploy/fleet-100.yaml [--dds-vendor cyclonedds] [--set duration=10]
name: fleet-100
vars:
  scenarios: ${deployment_dir}/scenarios/paper.yaml,${deployment_dir}/scenarios/fleet-light.yaml,${deployment_dir}/scenarios/fleet-heavy.yaml
vendor: cyclonedds   # Fast DDS misses a few decisions at this load: docs/realtime.md
domain: 23
run:               # passed to every component: --scenario, --policy, --noise, --duration
  scenario: scenarios/paper.yaml   # checked by the launcher; the executors cycle over ${scenarios}
  policy: ffs
  noise: 0.1
  duration: 10
out: results/fleet-100
timeout: 120
processes:
  - name: scheduler
    component: scheduler
    until: stop
    # The executor falls back while it is gone: restart it, and never end the run for it.
    restart: on-failure
    restart_limit: 3
    restart_backoff: 0.5
    required: false
  - name: executors-a
    component: executor
    args: [--mode, realtime, --scenarios, "${scenarios}", --executors, "50", --executor-id, "1",
           --step, "0.002", --out, "${out}/a"]
  - name: executors-b
    component: executor
    args: [--mode, realtime, --scenarios, "${scenarios}", --executors, "50", --executor-id, "51",
           --step, "0.002", --out, "${out}/b"]
