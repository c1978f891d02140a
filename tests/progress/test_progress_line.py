#!/usr/bin/python3
"""`hpsim run` shows a progress line on a terminal, and nothing of it elsewhere.

Under a pseudo-terminal the run's stderr gets lines "\\r\\033[Khpsim: t = T / T_END s (P %)"
with the real-time factor and the time left, and the last one is cleared before the
summary; with -q, or when stderr is a pipe, there is none.

Usage: tests/progress/test_progress_line.py HPSIM SOURCE_DIR
"""
import os
import re
import subprocess
import sys
import tempfile

from terminal import under_terminal

PROGRESS = re.compile(r"\r\x1b\[Khpsim: t = [0-9.e+-]+ / 20 s \(\d+ %\)")


def main():
    hpsim, source = sys.argv[1], sys.argv[2]
    model = os.path.join(source, "models", "truck", "passive_proposed_hpd.yaml")
    failures = []
    with tempfile.TemporaryDirectory() as folder:
        result = os.path.join(folder, "truck.csv")
        status, text = under_terminal([hpsim, "run", model, "-o", result])
        lines = PROGRESS.findall(text)
        if status != 0 or not lines:
            failures.append(f"on a terminal: exit {status}, no progress line in {text[:300]!r}")
        if "real time" not in text or " s left" not in text:
            failures.append(f"on a terminal: no real-time factor or time left in {text[:300]!r}")
        summary = text.find("truck_passive_proposed_hpd: t = 0 .. 20 s")
        if summary < 0 or not text[:summary].endswith("\r\x1b[K"):
            failures.append("on a terminal: the progress line is not cleared before the summary")
        status, text = under_terminal([hpsim, "run", model, "-o", result, "-q"])
        if status != 0 or "hpsim: t =" in text:
            failures.append(f"with -q: exit {status}, progress shown: {text[:200]!r}")
        piped = subprocess.run([hpsim, "run", model, "-o", result], capture_output=True, text=True)
        if piped.returncode != 0 or "hpsim: t =" in piped.stderr:
            failures.append(f"stderr a pipe: exit {piped.returncode}, stderr {piped.stderr[:200]!r}")
    for failure in failures:
        print(failure)
    print("progress line: " + ("FAILED" if failures else "shown on a terminal only, cleared"))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
