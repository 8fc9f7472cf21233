"""Fixtures of the Python module's tests (CTest `python_module`, label ci): the command-line
program and the source tree come from the environment CTest sets (TUBEMPC_CLI,
TUBEMPC_SOURCE_DIR), the module from PYTHONPATH (build/<preset>/python)."""
import csv
import json
import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ.get("TUBEMPC_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
CLI = os.environ.get("TUBEMPC_CLI", str(SOURCE / "build" / "release" / "tubempc"))
SCENARIOS = SOURCE / "datasets" / "scenarios"
# The timing fields: the only numbers that differ between two runs of the same closed loop.
TIMING_COLUMNS = {"solve_us_x", "solve_us_y", "solve_median_us", "solve_p90_us", "loop_ms", "seconds"}


def cli(*args, check=True):
    """Runs the command-line program with an argument vector (never a shell)."""
    p = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"tubempc {' '.join(map(str, args))} exited {p.returncode}: {p.stderr}")
    return p


def read_csv_columns(path_or_text, is_text=False):
    """A numeric CSV as {column: [float, ...]} (float() of %.17g text is the double bit for bit)."""
    text = path_or_text if is_text else pathlib.Path(path_or_text).read_text()
    rows = list(csv.reader(line for line in text.splitlines() if line and not line.startswith("#")))
    header, body = rows[0], rows[1:]
    return {h: [float(r[i]) for r in body] for i, h in enumerate(header)}


def read_json(path):
    return json.loads(pathlib.Path(path).read_text())


@pytest.fixture(scope="session")
def tubempc():
    import tubempc as module
    return module
