# A server (until: stop) that fails on its own ends the run too.
name: server_fails
timeout: 20
processes:
  - name: scheduler
    component: test-child
    until: stop
    args: [sleep, "0.2", err, "lost the executor", exit, "5"]
  - name: executor
    component: test-child
    args: [pidfile, "${out}/executor.pid", wait]
