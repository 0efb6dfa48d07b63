name: crash
timeout: 20
processes:
  - name: server
    component: test-child
    until: stop
    args: [pidfile, "${out}/server.pid", status, ready, "0", "-", wait]
  - name: worker
    component: test-child
    args: [sleep, "0.2", crash]
