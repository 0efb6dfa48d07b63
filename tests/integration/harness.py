# SPDX-License-Identifier: Apache-2.0
"""Process handling for fbsched's multi-process tests.

Every process is started in its own session (process group) and is killed by
its group id and reaped when the test ends, whatever the outcome. Nothing is
ever killed by name.
"""
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time


class Proc:
    """A child with its stdout collected line by line on a thread."""

    def __init__(self, name, argv, env=None):
        self.name = name
        self.lines = []
        self._cv = threading.Condition()
        self.p = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                  env=env, start_new_session=True, text=True, bufsize=1)
        self._t = threading.Thread(target=self._read, daemon=True)
        self._t.start()

    def _read(self):
        for line in self.p.stdout:
            with self._cv:
                self.lines.append(line.rstrip("\n"))
                self._cv.notify_all()
        with self._cv:
            self._cv.notify_all()

    def wait_line(self, pred, timeout):
        """The first line (old or new) for which pred(line) holds, or None after timeout."""
        deadline = time.monotonic() + timeout
        i = 0
        with self._cv:
            while True:
                while i < len(self.lines):
                    if pred(self.lines[i]):
                        return self.lines[i]
                    i += 1
                left = deadline - time.monotonic()
                if left <= 0 or (self.p.poll() is not None and i >= len(self.lines)):
                    return None
                self._cv.wait(min(left, 0.05))

    def kill(self, sig=signal.SIGKILL):
        try:
            os.killpg(self.p.pid, sig)
        except ProcessLookupError:
            pass

    def wait(self, timeout):
        try:
            return self.p.wait(timeout)
        except subprocess.TimeoutExpired:
            return None

    def output(self):
        with self._cv:
            return "\n".join(self.lines)


class Group:
    """Owns every process a test starts; stops and reaps them all on exit."""

    def __init__(self):
        self.procs = []
        self.tmp = tempfile.mkdtemp(prefix="fbsched-it-")

    def start(self, name, argv, env=None):
        p = Proc(name, argv, env)
        self.procs.append(p)
        return p

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        for p in self.procs:
            if p.p.poll() is None:
                p.kill(signal.SIGTERM)
        deadline = time.monotonic() + 3
        for p in self.procs:
            if p.wait(max(0.0, deadline - time.monotonic())) is None:
                p.kill(signal.SIGKILL)
                p.wait(5)
        for p in self.procs:
            p.kill(signal.SIGKILL)  # the rest of each group, if any
        if exc[0] is not None:
            for p in self.procs:
                print(f"---- {p.name} (exit {p.p.returncode}) ----\n{p.output()[-4000:]}", file=sys.stderr)
            print_hang_stacks(self.tmp)
        return False


def print_hang_stacks(root, limit=8000):
    """The gdb stacks fbsched-launch wrote for a process that did not stop (FBSCHED_LAUNCH_HANG_STACKS)."""
    for dirpath, _, files in os.walk(root):
        for f in sorted(files):
            if not f.endswith(".log"):
                continue
            path = os.path.join(dirpath, f)
            try:
                text = open(path, errors="replace").read()
            except OSError:
                continue
            at = text.find("fbsched-launch: did not stop within")
            if at >= 0:
                print(f"---- {path}: where it hung ----\n{text[at:at + limit]}", file=sys.stderr)


def status_time(line, state="running"):
    """Virtual time of a `@status STATE t` line, or None."""
    parts = line.split()
    if len(parts) >= 3 and parts[0] == "@status" and parts[1] == state:
        try:
            return float(parts[2])
        except ValueError:
            return None
    return None


def read_csv(path):
    import csv
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def check(cond, message):
    if not cond:
        raise AssertionError(message)
    print("ok  ", message)
