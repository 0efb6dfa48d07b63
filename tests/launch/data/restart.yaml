# A server that fails three times: restarted twice (restart_limit 2), then the run fails.
name: restart
timeout: 20
processes:
  - name: worker
    component: test-child
    args: [pidfile, "${out}/worker.pid", sleep, "10"]
  - name: flaky
    component: test-child
    until: stop
    restart: on-failure
    restart_limit: 2
    restart_backoff: 0.2
    args: [pidfile, "${out}/flaky.pid", status, ready, "0", "-", sleep, "0.3", exit, "5"]
