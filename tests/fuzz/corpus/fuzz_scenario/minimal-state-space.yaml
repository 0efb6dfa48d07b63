name: ss
duration: 1
metrics: {sample_period: 0.002, window: 0.05}
loops:
  - name: a
    state_space: {A: [[0, 1], [0, -2]], B: [[0], [2000]], C: [[1, 0]]}
    initial_state: [0.1, 0]
target:
  sine: [{offset: 0, amplitude: 1, frequency: 0.5, phase: 0}]
tasks:
  - {name: c, kind: control, loop: a, period: 0.004, h_max: 0.008, priority: 2,
     exec_time: {times: [0, 0.5], mean: [0.001, 0.002]}, pid: {K: 1, Ti: 0.5, Td: 0.05, initial: bumpless, h: measured}}
  - {name: o, period: 0.01, exec_time: {mean: [0.002]}}
scheduling: {policy: edf, set_period: retime}
scheduler: {policy: ideal, u_ref: 0.8, period: 0.02, exec_time: 0.0001, first_ec: error, gains: {ge: 20, gec: 20, grf: 0.07}}
sweep: {policies: [open, ideal], noise: [0, 0.1], seeds: 2}
