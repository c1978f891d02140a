#!/usr/bin/python3
"""`hpsim batch` shows one progress line on a terminal, and a line per case elsewhere.

Under a pseudo-terminal stderr gets "\\r\\033[Khpsim: [###...] K/6 cases done, F failed"
lines (K never more than 6, F never more than K), each failed case on a line of its own
with the bar cleared first, and the bar cleared before the closing summary line; no
"case k/6 done" lines. With -q there is no bar. When stderr is a pipe there is no bar
and no terminal control character, and each case has its line.

Usage: tests/progress/test_batch_progress.py HPSIM SOURCE_DIR
"""
import os
import re
import subprocess
import sys
import tempfile

from terminal import under_terminal

BAR = re.compile(r"\r\x1b\[Khpsim: \[[#.]{30}\] (\d+)/6 cases done, (\d+) failed")


def main():
    hpsim, source = sys.argv[1], sys.argv[2]
    study = os.path.join(source, "tests", "batch", "failing_study.yaml")
    failures = []
    with tempfile.TemporaryDirectory() as folder:
        status, text = under_terminal([hpsim, "batch", study, "-j", "2", "-o", f"{folder}/tty"])
        bars = [(int(done), int(failed)) for done, failed in BAR.findall(text)]
        if status != 1 or not bars:
            failures.append(f"on a terminal: exit {status}, no progress bar in {text[:400]!r}")
        if any(done > 6 or failed > done for done, failed in bars):
            failures.append(f"on a terminal: impossible counts {bars}")
        if "cases done, 0 failed" not in text or not re.search(r"[1-6] failed", text):
            failures.append(f"on a terminal: the failures are not counted: {bars}")
        failed_line = text.find("case bad_parameter__spring.stiffness_100N_m failed:")
        if failed_line < 0 or not text[:failed_line].endswith("\r\x1b[K"):
            failures.append("on a terminal: a failed case's line does not clear the bar first")
        summary = text.find("failing_study: 6 cases, 4 failed")
        last_drawn = text.rfind("\r\x1b[Khpsim: [", 0, max(summary, 0))
        if summary < 0 or text.find("\r\x1b[K", last_drawn + 1, summary) < 0:
            failures.append(f"on a terminal: the bar is not cleared before the summary: {text[-300:]!r}")
        if "done: good" in text:
            failures.append("on a terminal: per-case done lines under the bar")
        status, text = under_terminal([hpsim, "batch", study, "-j", "2", "-q", "-o", f"{folder}/q"])
        if status != 1 or "cases done" in text or "failed:" not in text:
            failures.append(f"with -q: exit {status}, bar shown or failures hidden: {text[:300]!r}")
        piped = subprocess.run([hpsim, "batch", study, "-j", "2", "-o", f"{folder}/pipe"],
                               capture_output=True, text=True)
        done_lines = re.findall(r"^case \d/6 done: good__spring\.stiffness_\d+N_m", piped.stderr, re.M)
        if piped.returncode != 1 or "\r" in piped.stderr or "\x1b" in piped.stderr:
            failures.append(f"stderr a pipe: exit {piped.returncode}, control characters in {piped.stderr[:300]!r}")
        if len(done_lines) != 2:
            failures.append(f"stderr a pipe: {len(done_lines)} done lines for the 2 good cases: {piped.stderr[:400]!r}")
    for failure in failures:
        print(failure)
    print("batch progress: " + ("FAILED" if failures else "a bar on a terminal only, cleared; lines elsewhere"))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
