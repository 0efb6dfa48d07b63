name: timeout
timeout: 0.5
processes:
  - name: worker
    component: test-child
    args: [pidfile, "${out}/worker.pid", status, running, "0", "-", wait]
