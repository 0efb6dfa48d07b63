# Three processes that run until they are stopped; the tests kill them one by one.
name: three
timeout: 20
processes:
  - name: plant
    component: test-child
    args: [pidfile, "${out}/plant.pid", status, running, "0", "-", wait]
  - name: executor
    component: test-child
    args: [pidfile, "${out}/executor.pid", status, running, "0", "-", wait]
  - name: scheduler
    component: test-child
    until: stop
    args: [pidfile, "${out}/scheduler.pid", status, ready, "0", "-", wait]
