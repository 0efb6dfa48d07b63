#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Docs that run: every shell block of README.md and docs/*.md is run, or marked.

usage:
  docs_test.py run SOURCE_DIR BUILD_DIR FILE.md     run FILE.md's shell blocks
  docs_test.py extract-cpp SOURCE_DIR OUT_DIR FILE.md...
                                                   write the C++ blocks as OUT_DIR/*.cpp
                                                   and OUT_DIR/samples.cmake

A fenced block labelled sh, bash, shell or console is a shell block. It is run
unless the line before its fence (blank lines aside) is

    <!-- not-run: REASON -->

(REASON says why: installs packages, takes minutes, needs a real network...).
The same marker on a cpp/c++ block keeps it out of the compiled samples. An
unlabelled block whose first line looks like a command is an error: label it.

How a file's blocks run: in order, each with bash -e -o pipefail, in one scratch
directory per file that holds a copy of the source tree (so that relative paths
such as deploy/scenarios/paper.yaml and tools/plot.py work and nothing writes
into the real tree), where build/<preset> for every configure preset of
CMakePresets.json is a link to the build under test, and with that build's bin/
first on PATH (so `fbsched ...` runs it). A path under build/ that is not a
preset's does not exist there, and the block fails; such a path anywhere in the
file, prose included, is an error too. console blocks run their
`$ ` lines (a trailing backslash continues a command); the other lines are output
and are not compared. As root, each block runs in a private network namespace
whose only interface is its own lo (unshare --net): the DDS runs of the docs can
then meet no other test's participants whatever their domain ids, and reach no
real interface; a block that needs the network is to be marked not-run anyway.
FBSCHED_DOCS_NETNS=0 turns that off; not root, blocks use the host's loopback. Each block has 180 s; `<!-- run: timeout=SECONDS -->`
before a block changes that.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field

SHELL = {"sh", "bash", "shell", "console"}
CPP = {"cpp", "c++", "cxx"}
NOT_RUN = re.compile(r"^\s*<!--\s*not-run:\s*(.*?)\s*-->\s*$")
RUN_OPTS = re.compile(r"^\s*<!--\s*run:\s*(.*?)\s*-->\s*$")
FENCE = re.compile(r"^(\s*)(`{3,}|~{3,})\s*([^`\s]*)[^`]*$")
# First words of an unlabelled block that make it a shell block in disguise.
COMMANDY = re.compile(
    r"^\s*(\$ |sudo |apt(-get)? |cmake |ctest |bash |sh |cd |export |git |make |ninja |"
    r"fbsched|build/|\./|/usr/bin/|/opt/|tools/|scripts/|python3? |flock |env |pip )")
DEFAULT_TIMEOUT = 180.0


@dataclass
class Block:
    path: str
    line: int  # 1-based line of the opening fence
    lang: str
    text: str
    not_run: str | None = None
    marker_error: str | None = None
    opts: dict = field(default_factory=dict)

    def where(self) -> str:
        return f"{self.path}:{self.line}"


def parse(path: str, rel: str) -> list[Block]:
    """Every fenced block of a Markdown file, with the marker in front of it."""
    with open(path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    blocks: list[Block] = []
    i = 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        indent, fence, lang = m.group(1), m.group(2), m.group(3).lower()
        start = i
        body: list[str] = []
        i += 1
        while i < len(lines):
            close = lines[i].strip()
            if close.startswith(fence[0] * len(fence)) and close.strip(fence[0]) == "":
                break
            body.append(lines[i][len(indent):] if lines[i].startswith(indent) else lines[i].lstrip())
            i += 1
        else:
            raise SystemExit(f"{rel}:{start + 1}: unterminated code block")
        i += 1
        b = Block(rel, start + 1, lang, "\n".join(body) + "\n")
        # The markers: the non-blank lines just above the fence.
        j = start - 1
        while j >= 0 and lines[j].strip() == "":
            j -= 1
        while j >= 0:
            nm, rm = NOT_RUN.match(lines[j]), RUN_OPTS.match(lines[j])
            if nm:
                b.not_run = nm.group(1)
                if not b.not_run:
                    b.marker_error = "<!-- not-run: --> without a reason"
            elif rm:
                for kv in rm.group(1).split():
                    k, _, v = kv.partition("=")
                    b.opts[k] = v
            else:
                break
            j -= 1
        blocks.append(b)
    return blocks


def console_commands(text: str) -> str:
    out: list[str] = []
    cont = False
    for line in text.split("\n"):
        if cont:
            out.append(line)
            cont = line.endswith("\\")
        elif line.startswith("$ "):
            out.append(line[2:])
            cont = line.endswith("\\")
    return "\n".join(out) + "\n"


def presets(source: str) -> list[str]:
    with open(os.path.join(source, "CMakePresets.json"), encoding="utf-8") as f:
        data = json.load(f)
    return [p["name"] for p in data.get("configurePresets", []) if not p.get("hidden")]


def scratch_tree(source: str, build: str, into: str) -> None:
    """A copy of the source tree, with build/<preset> -> the build under test."""
    ignore = shutil.ignore_patterns(".git", "build", "results", "__pycache__", ".cache")
    for name in os.listdir(source):
        src = os.path.join(source, name)
        if name in (".git", "build", "results"):
            continue
        dst = os.path.join(into, name)
        if os.path.isdir(src) and not os.path.islink(src):
            shutil.copytree(src, dst, symlinks=True, ignore=ignore)
        else:
            shutil.copy2(src, dst, follow_symlinks=False)
    os.makedirs(os.path.join(into, "build"))
    for p in presets(source):
        os.symlink(os.path.abspath(build), os.path.join(into, "build", p))


BUILD_PATH = re.compile(r"(?<![\w/.-])build/([a-z][a-z0-9_.-]*)")


def check_build_paths(md: str, rel: str, names: list[str]) -> list[str]:
    """Every build/<name> the file mentions (prose too) is a configure preset's."""
    errors = []
    with open(md, encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            for m in BUILD_PATH.finditer(line):
                if m.group(1) not in names:
                    errors.append(f"{rel}:{n}: build/{m.group(1)} is no preset's build directory "
                                  f"(presets: {', '.join('build/' + p for p in names)})")
    return errors


def check_blocks(blocks: list[Block]) -> list[str]:
    errors = []
    for b in blocks:
        if b.marker_error:
            errors.append(f"{b.where()}: {b.marker_error}")
        if b.lang == "" and b.not_run is None:
            first = next((l for l in b.text.split("\n") if l.strip()), "")
            if COMMANDY.match(first):
                errors.append(
                    f"{b.where()}: unlabelled block that looks like shell ({first.strip()!r}): "
                    "label it ```sh (it then runs), or put <!-- not-run: REASON --> before it")
        for k in b.opts:
            if k != "timeout":
                errors.append(f"{b.where()}: unknown <!-- run: --> option {k!r} (known: timeout)")
    return errors


def stop_group(p: subprocess.Popen) -> None:
    """SIGTERM, then SIGKILL, to a block's process group (what it left running)."""
    for sig, wait in ((signal.SIGTERM, 3.0), (signal.SIGKILL, 1.0)):
        try:
            os.killpg(p.pid, sig)
        except ProcessLookupError:
            return
        deadline = time.monotonic() + wait
        while time.monotonic() < deadline:
            p.poll()  # reaps the leader, which would otherwise keep the group alive
            try:
                os.killpg(p.pid, 0)
            except ProcessLookupError:
                return
            time.sleep(0.05)


def private_network() -> list[str]:
    """The command prefix that runs a block in its own network namespace, or []."""
    if os.environ.get("FBSCHED_DOCS_NETNS", "1") == "0" or os.geteuid() != 0:
        return []
    unshare, ip = shutil.which("unshare"), shutil.which("ip")
    if not unshare or not ip:
        return []
    probe = subprocess.run([unshare, "--net", ip, "link", "set", "lo", "up"], capture_output=True)
    if probe.returncode != 0:
        return []
    return [unshare, "--net", "sh", "-c", f'{ip} link set lo up && exec "$@"', "sh"]


def run_block(script: str, cwd: str, env: dict, timeout: float,
              prefix: list[str]) -> tuple[int | None, str]:
    """Runs one block in its own process group; None on timeout. Nothing outlives it."""
    with tempfile.TemporaryFile(mode="w+") as log:
        p = subprocess.Popen(prefix + ["bash", "-e", "-o", "pipefail", "-c", script], cwd=cwd, env=env,
                             stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT,
                             start_new_session=True)
        try:
            rc: int | None = p.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            rc = None
        stop_group(p)
        p.wait()
        log.seek(0)
        return rc, log.read()


def run(source: str, build: str, md: str) -> int:
    rel = os.path.relpath(md, source)
    blocks = parse(md, rel)
    errors = check_blocks(blocks) + check_build_paths(md, rel, presets(source))
    shell = [b for b in blocks if b.lang in SHELL]
    todo = [b for b in shell if b.not_run is None]
    for b in shell:
        if b.not_run:
            print(f"{b.where()}: not run: {b.not_run}")
    if errors:
        for e in errors:
            print(f"FAIL {e}", file=sys.stderr)
        return 1
    if not todo:
        print(f"{rel}: {len(shell)} shell blocks, none to run")
        return 0
    bindir = os.path.join(os.path.abspath(build), "bin")
    env = dict(os.environ)
    env["PATH"] = bindir + os.pathsep + env.get("PATH", "")
    env["TERM"] = "dumb"
    env.pop("FBSCHED_DATA_DIR", None)
    failed = 0
    with tempfile.TemporaryDirectory(prefix="fbsched-docs.") as tmp:
        root = os.path.join(tmp, "tree")
        os.makedirs(root)
        scratch_tree(source, build, root)
        env["HOME"] = tmp
        env["TMPDIR"] = tmp
        netns = private_network()
        if netns:
            print(f"{rel}: blocks run in a private network namespace (only its own lo)")
        for b in todo:
            script = console_commands(b.text) if b.lang == "console" else b.text
            timeout = float(b.opts.get("timeout", DEFAULT_TIMEOUT))
            t0 = time.monotonic()
            rc, out = run_block(script, root, env, timeout, netns)
            dt = time.monotonic() - t0
            if rc == 0:
                print(f"{b.where()}: ok ({dt:.1f} s)")
                continue
            failed += 1
            why = f"timed out after {timeout:.0f} s" if rc is None else f"exit {rc}"
            print(f"FAIL {b.where()}: {why} ({dt:.1f} s)\n--- block\n{script}--- output (last 40 lines)",
                  file=sys.stderr)
            print("\n".join(out.rstrip("\n").split("\n")[-40:]), file=sys.stderr)
            print("--- fix the block, or mark it: <!-- not-run: REASON --> on the line before its fence",
                  file=sys.stderr)
    print(f"{rel}: {len(todo) - failed}/{len(todo)} shell blocks ran, "
          f"{len(shell) - len(todo)} marked not-run")
    return 1 if failed else 0


def extract_cpp(source: str, out: str, mds: list[str]) -> int:
    os.makedirs(out, exist_ok=True)
    for f in os.listdir(out):
        if f.endswith(".cpp"):
            os.remove(os.path.join(out, f))
    lines = []
    for md in mds:
        rel = os.path.relpath(md, source)
        for b in parse(md, rel):
            if b.lang not in CPP or b.not_run is not None:
                continue
            stem = re.sub(r"[^A-Za-z0-9]+", "_", os.path.splitext(rel)[0].removeprefix("docs/")).strip("_")
            name = f"{stem}_{b.line}"
            path = os.path.join(out, name + ".cpp")
            with open(path, "w", encoding="utf-8") as f:
                # The #line makes compiler errors point into the Markdown file.
                f.write(f'#line {b.line + 1} "{os.path.join(source, rel)}"\n{b.text}')
            has_main = re.search(r"\bint\s+main\s*\(", b.text) is not None
            lines.append(f'fbsched_docs_sample({name} "{path}" {"ON" if has_main else "OFF"} "{rel}:{b.line}")')
    with open(os.path.join(out, "samples.cmake"), "w", encoding="utf-8") as f:
        f.write("# Generated by tests/docs/docs_test.py extract-cpp; do not edit.\n")
        f.write("\n".join(lines) + "\n")
    return 0


def main(argv: list[str]) -> int:
    if len(argv) == 5 and argv[1] == "run":
        return run(argv[2], argv[3], argv[4])
    if len(argv) >= 4 and argv[1] == "extract-cpp":
        return extract_cpp(argv[2], argv[3], argv[4:])
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
