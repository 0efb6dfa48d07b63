# A server that ignores SIGTERM: the launcher must SIGKILL it after the grace period.
name: stubborn
timeout: 20
processes:
  - name: server
    component: test-child
    until: stop
    args: [ignore-term, pidfile, "${out}/server.pid", wait]
  - name: worker
    component: test-child
    args: [sleep, "0.2", exit, "0"]
