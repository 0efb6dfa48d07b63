# The case study of Xia et al. (2008), "Fuzzy feedback scheduling of
# resource-constrained embedded control systems", §4-§5. Units: seconds.
# See docs/results.md for the PID settings and their justification.
name: step
duration: 4.0
seed: 1
scheduling: fixed-priority
# Or {policy: fixed-priority | edf, set_period: keep-release | retime}: what a
# period change does to the release already scheduled (default keep-release,
# TrueTime 2.0; retime is TrueTime 1.5). See docs/results.md, "Modelling choices".
# r: standard deviation of the utilisation measurement noise delta (variance r^2).
noise: 0.0
# Variance of eps in c = (1 + eps) * c_bar (paper: 0.01).
exec_noise_variance: 0.01

metrics:
  sample_period: 0.001   # tracking-error grid
  window: 0.02           # actual-utilisation window

# G(s) = 1000 / (0.5 s^2 + s), i.e. p'' = -2 p' + 2000 u, for both axes.
plant:
  transfer_function: {num: [1000], den: [0.5, 1, 0]}
loops:
  - name: x
  - name: y

# Half circle, centre (1, 0), radius 1, from (0, 0) at t = 0 to (2, 0) at t = 4 s.
target:
  arc: {centre: [1, 0], radius: 1, start_angle: 180, end_angle: 0, start_time: 0, duration: 4}

# TrueTime's pidcalc form; see docs/results.md, "PID settings". Two more keys,
# here at their defaults: initial: zero (e_old = y_old = 0 at the first job) or
# bumpless; h: assigned (the task's current period, the paper) or measured (the
# interval since the task's previous sample).
pid: {K: 0.96, Ti: 0.7, Td: 0.07, beta: 1.0, N: 10, derivative: error}

# Priorities: smaller is more urgent. FS (0) > tau3 (1) > tau1 (2) > tau2 (3).
tasks:
  - name: tau1
    kind: control
    loop: x
    period: 0.003
    h_max: 0.007
    priority: 2
    exec_time: {times: [0, 1, 2, 3], mean: [0.0006, 0.0012, 0.0012, 0.0012]}
  - name: tau2
    kind: control
    loop: y
    period: 0.004
    h_max: 0.007
    priority: 3
    exec_time: {times: [0, 1, 2, 3], mean: [0.0004, 0.0004, 0.0012, 0.0012]}
  - name: tau3
    kind: other
    period: 0.005
    priority: 1
    exec_time: {times: [0, 1, 2, 3], mean: [0.0010, 0.0020, 0.0020, 0.0015]}

scheduler:
  policy: ffs          # open | ideal | ffs | ffs-online | fcu | elastic | fbff
  u_ref: 0.85
  period: 0.020        # T_FS
  exec_time: 0.0001
  priority: 0
  # first_ec: zero (ec(0) = 0, the default) or error (ec(0) = e(0)); ffs, ffs-online.
  table: paper         # the shipped Table 2, or a path to a generated table
  design: ../../data/fuzzy/paper.fll
  gains: {ge: 20, gec: 20, grf: 0.07142857142857142}
  # The classic policies (docs/policies.md), here at their defaults: fcu's PI
  # gains, elastic's coefficient per control task, and the forgetting factor of
  # the execution-time estimate that fcu, elastic and fbff share.
  fcu: {kp: 0.0, ki: 0.75}
  elastic: {coefficients: [1, 1]}
  exec_lambda: 0.5

# The load (docs/results.md, "Load profiles"), here at its default: the tasks'
# tables as written. profile: paper | step | ramp150 | bursty; exec_scale
# multiplies every execution time (a different processor). step.yaml,
# ramp150.yaml, bursty.yaml and slow-cpu.yaml are this file with another load.
# Load profile (docs/results.md, "Load profiles"): a step up and down: Table 3's 0-1 s load (50 %), its peak (110 %) over 1-3 s, 50 % again over 3-4 s.
# This file is paper.yaml with this block and the name changed, nothing else (tested).
load: {profile: step, exec_scale: 1.0}

sweep:
  policies: [open, ideal, ffs]
  noise: [0, 0.05, 0.1, 0.2]
  seeds: 10
