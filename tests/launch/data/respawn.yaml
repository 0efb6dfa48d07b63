# The scheduler is restarted when it is killed, and is not required: the run goes on.
name: respawn
timeout: 20
processes:
  - name: executor
    component: test-child
    args: [pidfile, "${out}/executor.pid", status, running, "0", "-", wait]
  - name: scheduler
    component: test-child
    until: stop
    restart: on-failure
    restart_limit: 1
    restart_backoff: 0.1
    required: false
    args: [pidfile, "${out}/scheduler.pid", status, ready, "0", "-", wait]
