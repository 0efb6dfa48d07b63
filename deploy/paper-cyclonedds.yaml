# The paper's case study as a multi-process DDS deployment, in lockstep.
# Every process on cyclonedds.
# Run: fbsched-launch deploy/paper-cyclonedds.yaml [--set policy=ideal] [--set noise=0]
# The logger's outputs equal `fbsched simulate` byte for byte (docs/deploy.md).
name: paper-cyclonedds
vendor: cyclonedds
domain: 20
# The run, named once: the launcher checks the scenario before it starts
# anything and passes --scenario, --policy, --noise and --seed to every component.
run:
  scenario: scenarios/paper.yaml
  policy: ffs
  noise: 0.1
  seed: 1
out: results/paper-cyclonedds-${policy}
summary: ${out}/summary.json
timeout: 120
# Where each process runs on real machines (docs/multi-host.md): on each host run
# `fbsched-launch THIS_FILE --host NAME`; without --host everything runs here, on loopback.
# The addresses are variables: --set robot_address=192.168.1.10 etc.
vars:
  robot_address: 10.231.0.1
  edge_address: 10.231.0.2
  ops_address: 10.231.0.3
  # The executor's wait for each command, and whether it keeps waiting while the
  # scheduler is known to be gone (wait: a network partition is ridden out exactly).
  scheduler_timeout: "1"
  on_scheduler_loss: fallback
  # How long the executor waits for its peers (plant, scheduler, logger) to be
  # discovered before it fails naming the missing one.
  peer_timeout: "15"
  # Lockstep pace: 0 as fast as the peers answer; 1 paces virtual time at real time.
  executor_speed: "0"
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
    args: [--scheduler-timeout, "${scheduler_timeout}", --on-scheduler-loss, "${on_scheduler_loss}",
           --peer-timeout, "${peer_timeout}",
           --speed, "${executor_speed}"]
