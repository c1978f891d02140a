#!/usr/bin/python3
"""`hpsim optimize` shows its progress on a terminal only.

Under a pseudo-terminal stderr gets "\\r\\033[Khpsim: E/60 evaluations, R/1 runs done, best
feasible ..." lines, cleared before the closing line; with -q, or when stderr is a pipe,
there is none (and no terminal control character).

Usage: tests/progress/test_optimize_progress.py HPSIM SOURCE_DIR
"""
import os
import re
import subprocess
import sys
import tempfile

from terminal import under_terminal

LINE = re.compile(r"\r\x1b\[Khpsim: (\d+)/60 evaluations, 0/1 runs done, best feasible (none yet|[0-9.e+-]+ m)")


def main():
    hpsim, source = sys.argv[1], sys.argv[2]
    study = os.path.join(source, "tests", "optimize", "ise_damping.yaml")
    failures = []
    with tempfile.TemporaryDirectory() as folder:
        status, text = under_terminal([hpsim, "optimize", study, "-o", f"{folder}/tty"])
        lines = LINE.findall(text)
        if status != 0 or not lines:
            failures.append(f"on a terminal: exit {status}, no progress line in {text[:400]!r}")
        closing = text.find("ise_damping: ")
        last_drawn = text.rfind("\r\x1b[Khpsim: ", 0, max(closing, 0))
        if closing < 0 or text.find("\r\x1b[K", last_drawn + 1, closing) < 0:
            failures.append(f"on a terminal: the line is not cleared before the closing line: {text[-400:]!r}")
        status, text = under_terminal([hpsim, "optimize", study, "-q", "-o", f"{folder}/q"])
        if status != 0 or "runs done" in text:
            failures.append(f"with -q: exit {status}, progress shown: {text[:300]!r}")
        piped = subprocess.run([hpsim, "optimize", study, "-o", f"{folder}/pipe"], capture_output=True, text=True)
        if piped.returncode != 0 or "\r" in piped.stderr or "\x1b" in piped.stderr or "runs done" in piped.stderr:
            failures.append(f"stderr a pipe: exit {piped.returncode}, stderr {piped.stderr[:300]!r}")
    for failure in failures:
        print(failure)
    print("optimize progress: " + ("FAILED" if failures else "shown on a terminal only, cleared"))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
