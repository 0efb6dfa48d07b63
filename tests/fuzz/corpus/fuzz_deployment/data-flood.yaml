# Much output, fast, with a last line that has no newline.
name: flood
processes:
  - name: talker
    component: test-child
    args: [flood, "100000", noeol, "no newline at the end"]
  - name: stderr
    component: test-child
    args: [err, "to stderr"]
