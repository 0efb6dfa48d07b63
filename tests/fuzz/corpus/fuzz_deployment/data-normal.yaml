# A server that runs until stopped and a worker whose exit ends the run.
name: normal
vendor: cyclonedds
domain: 7
summary: ${out}/summary.json
timeout: 20
processes:
  - name: server
    component: test-child
    until: stop
    args: [pidfile, "${out}/server.pid", status, ready, "0", "-", wait]
  - name: worker
    component: test-child
    vendor: fastdds
    args: [pidfile, "${out}/worker.pid", status, running, "0.5", half way, sleep, "0.3",
           copy, "${deployment_dir}/summary.json", "${out}/summary.json", status, stopped, "1.0", "-", exit, "0"]
