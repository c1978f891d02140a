"""What the Python tests share: the build's CLI, the source tree and the test plugin, as
tests/CMakeLists.txt passes them (HPSIM_CLI, HPSIM_SOURCE_DIR, HPSIM_GAIN_PLUGIN)."""

import csv
import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ["HPSIM_SOURCE_DIR"])
CLI = os.environ["HPSIM_CLI"]
GAIN_PLUGIN = os.environ["HPSIM_GAIN_PLUGIN"]
QUARTER_CAR = SOURCE / "models" / "quarter_car" / "proposed_hpd.yaml"


def run_cli(*arguments, cwd=None, check=True):
    """`hpsim ARGUMENTS...`: its completed process (stdout and stderr as text)."""
    completed = subprocess.run(
        [CLI, *map(str, arguments)], cwd=cwd, capture_output=True, text=True
    )
    if check and completed.returncode != 0:
        raise AssertionError("hpsim {} failed:\n{}".format(" ".join(map(str, arguments)), completed.stderr))
    return completed


def read_csv_columns(path):
    """A CSV the CLI wrote, as {column: [float, ...]}: its numbers are the shortest text
    that reads back as the same double, so float() recovers every bit."""
    with open(path, newline="") as file:
        rows = list(csv.reader(file))
    header, body = rows[0], rows[1:]
    return {name: [float(row[j]) for row in body] for j, name in enumerate(header)}


@pytest.fixture
def cli_run(tmp_path):
    """Runs `hpsim run MODEL -o tmp/NAME.csv ARGS...` and returns its columns."""

    def run(model, *arguments, name="cli"):
        output = tmp_path / (name + ".csv")
        run_cli("run", model, "-o", output, "-q", *arguments)
        return read_csv_columns(output)

    return run
