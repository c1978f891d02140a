#!/usr/bin/python3
"""Runs every shell command of README.md and docs/*.md, so that a documented command that
fails fails the tests.

The commands are the lines of the ```sh and ```bash code blocks (a line ending in a
backslash goes on with the next). They run one by one with bash, in a scratch folder
that holds a copy of models/ and tools/, an empty docs/images/, and links to bench/ and
to the build under test (`build`), so that `build/hpsim ...` and `models/...` mean what the docs say
and nothing in the source tree is written.

A block can be marked by an HTML comment on the line just before it:
  <!-- command-test: skip REASON -->        the block is not run (say why: the CI job
                                             itself, a path the reader supplies, ...)
  <!-- command-test: replace "OLD" "NEW" --> run it with OLD replaced by NEW: a lighter
                                             form of a slow command (several may follow
                                             one another)

Usage: tests/docs/run_documented_commands.py SOURCE_DIR BUILD_DIR [--list]
"""
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import time

BLOCK = re.compile(r"^```(sh|bash)\n(.*?)^```", re.S | re.M)
MARK = re.compile(r"<!--\s*command-test:\s*(.*?)\s*-->")
TIMEOUT = 300  # s per command


def documents(source):
    names = ["README.md"] + sorted(
        os.path.join("docs", name) for name in os.listdir(os.path.join(source, "docs"))
        if name.endswith(".md"))
    return names


def marks_before(text, start):
    """The command-test marks on the lines right above a block, nearest last."""
    marks = []
    lines = text[:start].split("\n")[:-1]
    while lines and MARK.search(lines[-1]):
        marks.insert(0, MARK.search(lines[-1]).group(1))
        lines.pop()
    return marks


def commands(source):
    """(document, line, command, skip reason or None) for every documented command."""
    found = []
    for name in documents(source):
        with open(os.path.join(source, name), encoding="utf-8") as text:
            content = text.read()
        for block in BLOCK.finditer(content):
            first_line = content[:block.start()].count("\n") + 2
            skip, replacements = None, []
            for mark in marks_before(content, block.start()):
                if mark.startswith("skip"):
                    skip = mark[len("skip"):].strip() or "marked skip"
                elif mark.startswith("replace"):
                    old, new = shlex.split(mark[len("replace"):])
                    replacements.append((old, new))
                else:
                    raise SystemExit(f"{name}:{first_line - 1}: unknown command-test mark '{mark}'")
            body = block.group(2)
            for old, new in replacements:
                if old not in body:
                    raise SystemExit(f"{name}:{first_line}: the replace mark's text '{old}' is "
                                     "not in the block")
                body = body.replace(old, new)
            pending, pending_line = "", 0
            for offset, line in enumerate(body.split("\n")):
                if not pending:
                    pending_line = first_line + offset
                if line.rstrip().endswith("\\"):
                    pending += line.rstrip()[:-1] + " "
                    continue
                command = (pending + line).strip()
                pending = ""
                if command and not command.startswith("#"):
                    found.append((name, pending_line, command, skip))
    return found


def scratch_folder(source, build):
    folder = tempfile.mkdtemp(prefix="hpsim-docs-")
    for name in ["models", "tools"]:
        shutil.copytree(os.path.join(source, name), os.path.join(folder, name), symlinks=True)
    # The benchmark scripts build and read the source tree they belong to.
    os.symlink(os.path.abspath(os.path.join(source, "bench")), os.path.join(folder, "bench"))
    os.makedirs(os.path.join(folder, "docs", "images"))
    os.symlink(os.path.abspath(build), os.path.join(folder, "build"))
    return folder


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    source, build = sys.argv[1], sys.argv[2]
    listed = commands(source)
    if "--list" in sys.argv:
        for name, line, command, skip in listed:
            print(f"{name}:{line}: {'(skip: ' + skip + ') ' if skip else ''}{command}")
        return 0
    folder = scratch_folder(source, build)
    failures, ran, skipped = [], 0, 0
    try:
        for name, line, command, skip in listed:
            if skip:
                skipped += 1
                print(f"skip {name}:{line}: {command}\n     ({skip})")
                continue
            started = time.monotonic()
            try:
                result = subprocess.run(["bash", "-c", "set -o pipefail; " + command],
                                        cwd=folder, capture_output=True, text=True,
                                        timeout=TIMEOUT)
                status = result.returncode
                errors = (result.stderr or result.stdout).strip().splitlines()[-5:]
            except subprocess.TimeoutExpired:
                status, errors = "timeout", [f"more than {TIMEOUT} s"]
            ran += 1
            print(f"{'ok  ' if status == 0 else 'FAIL'} {name}:{line}: {command} "
                  f"({time.monotonic() - started:.1f} s)")
            if status != 0:
                failures.append((name, line, command, status, errors))
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    for name, line, command, status, errors in failures:
        print(f"\n{name}:{line}: `{command}` exited {status}:")
        for error in errors:
            print(f"    {error}")
    print(f"\n{ran} documented commands run, {len(failures)} failed, {skipped} skipped")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
