# The worker fails with status 5 after a line on stderr (3 and 4 mean a degraded or
# diverged result, which the launcher does not treat as a failure).
name: fail
timeout: 20
processes:
  - name: server
    component: test-child
    until: stop
    args: [pidfile, "${out}/server.pid", wait]
  - name: worker
    component: test-child
    args: [pidfile, "${out}/worker.pid", say, "first line", sleep, "0.2", err, "boom: the plant diverged", exit, "5"]
