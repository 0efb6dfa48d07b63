# A server with two grandchildren in its group, one of which ignores SIGTERM.
name: grandchild
timeout: 20
processes:
  - name: server
    component: test-child
    until: stop
    args: [grandchild, "${out}/grandchildren.pid", grandchild-stubborn, "${out}/grandchildren.pid",
           pidfile, "${out}/server.pid", wait]
  - name: worker
    component: test-child
    args: [sleep, "0.3", exit, "0"]
