# A small valid scenario for the launcher tests: the launcher checks it before
# it starts anything (tests/launch/run_test.cpp).
name: launch-test
duration: 1.0
plant:
  transfer_function: {num: [1000], den: [0.5, 1, 0]}
loops:
  - name: x
target:
  waypoints: [{t: 0, p: [0]}, {t: 1, p: [1]}]
tasks:
  - name: c
    kind: control
    loop: x
    period: 0.003
    h_max: 0.007
    exec_time: {mean: [0.001]}
scheduler:
  u_ref: 0.85
