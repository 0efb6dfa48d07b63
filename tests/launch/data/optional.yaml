# A server that is not required fails; the run goes on and succeeds.
name: optional
timeout: 20
processes:
  - name: worker
    component: test-child
    args: [pidfile, "${out}/worker.pid", sleep, "1.5"]
  - name: helper
    component: test-child
    until: stop
    required: false
    args: [pidfile, "${out}/helper.pid", sleep, "0.2", exit, "5"]
