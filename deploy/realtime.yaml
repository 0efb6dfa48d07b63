# The paper's case study in real time (issue 6): virtual time follows the wall
# clock at `speed` (1 = real time, 4 s); the plant integrates in real time and
# publishes its outputs at `rate` Hz; the executor never waits on the
# scheduler, and a command applies at the first FS boundary after it arrives.
# Results are not byte-identical to lockstep; docs/realtime.md gives the
# measured difference. Run: fbsched-launch deploy/realtime.yaml [--dds-vendor cyclonedds]
name: realtime
vars:
  speed: "1"
  rate: "1000"
  plant_qos: sample_realtime   # best-effort keep-last 1, 50 ms lifespan; or `lockstep` (reliable)
  fallback_after: "5"          # FS invocations in a row without a command before the fallback
  robot_address: 10.231.0.1    # hosts (docs/multi-host.md): fbsched-launch realtime.yaml --host NAME
  edge_address: 10.231.0.2
  ops_address: 10.231.0.3
  rt_priority: "0"             # SCHED_FIFO priority of the plant's and executor's pacing (0: normal)
  actuation_lead: "0.002"      # virtual s the executor's CPU runs ahead of the clock (docs/realtime.md)
vendor: fastdds
domain: 22
run:                           # passed to every component: --scenario, --policy, --noise, --seed
  scenario: scenarios/paper.yaml
  policy: ffs
  noise: 0.1
  seed: 1
out: results/realtime-${policy}
summary: ${out}/summary.json
timeout: 120
hosts:
  robot: {address: "${robot_address}"}   # plant and executor
  edge: {address: "${edge_address}"}     # the feedback scheduler
  ops: {address: "${ops_address}"}       # the logger
processes:
  - name: logger
    host: ops
    component: logger
    args: [--out, "${out}"]
  - name: plant
    host: robot
    component: plant
    args: [--mode, realtime, --rate, "${rate}", --qos, "${plant_qos}", --rt-priority, "${rt_priority}"]
  - name: scheduler
    host: edge
    component: scheduler
    until: stop
    # The executor falls back while it is gone: restart it, and never end the run for it.
    restart: on-failure
    restart_limit: 3
    restart_backoff: 0.5
    required: false
  - name: executor
    host: robot
    component: executor
    args: [--mode, realtime, --plant, dds, --plant-qos, "${plant_qos}", --speed, "${speed}", --step, "0.001",
           --fallback-after, "${fallback_after}", --rt-priority, "${rt_priority}",
           --actuation-lead, "${actuation_lead}", --out, "${out}/executor"]
