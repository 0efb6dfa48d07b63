# fbsched's named QoS profiles, mapped to both DDS vendors by src/transport.
# This file is compiled into the library as the default; pass --qos-file or set
# FBSCHED_QOS_FILE to use another one (same schema). docs/topics.md explains
# why each topic uses its profile.
#
# Durations: "infinite", or a number with unit ns, us, ms or s ("250ms").
# history.depth is also the number of samples per instance that a
# transient-local writer replays to late joiners (Cyclone: durability_service).
profiles:
  # Scheduler -> executor period commands: never lost, and a late or restarted
  # executor gets the last command for its key at once. Exclusive ownership:
  # the executor takes only the strongest live scheduler's commands (each
  # scheduler writes with its own strength: 100, a hot standby 50), so a
  # standby takes over when the primary's liveliness lease runs out.
  command:
    reliability: reliable
    durability: transient_local
    history: {kind: keep_last, depth: 1}
    liveliness: {kind: automatic, lease: 1s}   # lost scheduler is noticed
    ownership: {kind: exclusive}

  # Same, for real-time mode: a command is due every T_FS, so silence longer
  # than the deadline means the scheduler has stopped deciding.
  command_realtime:
    reliability: reliable
    durability: transient_local
    history: {kind: keep_last, depth: 1}
    deadline: 100ms
    liveliness: {kind: automatic, lease: 1s}
    ownership: {kind: exclusive}

  # Executor -> scheduler reports (and the ideal policy's true execution
  # times): the scheduler must see every report in lockstep; a scheduler that
  # (re)joins gets the pending one.
  report:
    reliability: reliable
    durability: transient_local
    history: {kind: keep_last, depth: 1}
    liveliness: {kind: automatic, lease: 1s}   # silent executor is noticed

  # Lockstep request/response streams (plant requests, plant outputs,
  # actuation): nothing may be dropped or overwritten, so readers keep all.
  # The writers keep the last 64 per instance: the peer of a lockstep exchange
  # has at most one sample in flight per loop, and a third-party reader that
  # falls 64 behind loses its oldest samples instead of blocking the run.
  lockstep:
    reliability: reliable
    durability: volatile
    history: {kind: keep_all}
    writer_depth: 64

  # Run control (the executor's run start, run end or abort, each run's
  # parameters): a few samples per executor and run, none of which may be lost,
  # and a monitor, logger or plant that joins late still gets the run's start
  # and parameters (and its end): transient-local, 4 per executor kept.
  run_control:
    reliability: reliable
    durability: transient_local
    history: {kind: keep_last, depth: 4}

  # Real-time plant samples: only the newest matters, and a retransmitted old
  # sample is worse than none.
  sample_realtime:
    reliability: best_effort
    durability: volatile
    history: {kind: keep_last, depth: 1}
    lifespan: 50ms

  # Component lifecycle state: a late-joining logger or launcher sees every
  # component's latest states. Depth 4, not 1: a Cyclone writer unregisters its
  # instance when it is deleted, and Fast DDS stores that unregister in the
  # reader's keep-last history, where at depth 1 it evicts the last state
  # (`stopped`) before a polling reader took it (a Fast DDS watcher of a Cyclone
  # scheduler never saw it stop).
  status:
    reliability: reliable
    durability: transient_local
    history: {kind: keep_last, depth: 4}

  # Periodic proof of life. Deadline and liveliness let any reader detect a
  # silent or dead component without application timers.
  heartbeat:
    reliability: best_effort
    durability: volatile
    history: {kind: keep_last, depth: 1}
    deadline: 1s
    liveliness: {kind: automatic, lease: 1s}

  # Statistics for the logger: reliable, but a slow logger must never block
  # the executor, so only the newest few are kept.
  telemetry:
    reliability: reliable
    durability: transient_local
    history: {kind: keep_last, depth: 8}

  # A lockstep run's traces for the logger (grid outputs, invocations, windows,
  # the job log): a byte-identical trace needs every sample, in order. The
  # logger takes them on arrival, so the executor is not held back in practice.
  # Writers keep the last 256 per instance and pace a burst (the job log) in
  # windows of 128 acknowledged samples: a stuck third-party reader costs its
  # own samples and at most 500 ms per window, never the run (docs/topics.md).
  trace:
    reliability: reliable
    durability: volatile
    history: {kind: keep_all}
    writer_depth: 256

# The profile each fbsched topic uses by default.
topics:
  fbsched/plant_sample_request: lockstep
  fbsched/plant_output: lockstep
  fbsched/actuator_command: lockstep
  fbsched/utilisation_report: report
  fbsched/period_command: command
  fbsched/true_execution_times: report
  fbsched/job_statistics: trace
  fbsched/plant_trace: trace
  fbsched/invocation_record: trace
  fbsched/job_events: trace
  fbsched/component_status: status
  fbsched/heartbeat: heartbeat
  fbsched/time_control: run_control
