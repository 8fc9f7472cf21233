"""The two examples of examples/python run to completion as a reader runs them, and write their
figures (PNG and PDF) and data."""
import csv
import os
import pathlib
import subprocess
import sys

from conftest import SCENARIOS, SOURCE

EXAMPLES = SOURCE / "examples" / "python"


def run_example(name, *args):
    env = dict(os.environ, MPLBACKEND="Agg")
    p = subprocess.run([sys.executable, str(EXAMPLES / name), *map(str, args)], capture_output=True, text=True, env=env)
    assert p.returncode == 0, p.stderr
    return p.stdout


def assert_png(path):
    data = pathlib.Path(path).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20000, path


def test_figure5_example(tmp_path):
    out = run_example("figure5_zmp.py", "-o", tmp_path)
    assert "the two runs are identical" in out  # the finding of Section 3: the restriction never binds at |w| = 0.12
    assert_png(tmp_path / "figure5.png")
    assert (tmp_path / "figure5.pdf").read_bytes()[:4] == b"%PDF"
    out = run_example("figure5_zmp.py", "-o", tmp_path / "s4", "--scenario", SCENARIOS / "section4_is_mpc.yaml", "--push", "eq18",
                      "--generator", "adversarial", "--wbar", "0.1")
    assert "restricted IS-MPC: min polygon margin" in out and "nominal IS-MPC" in out and "NOT balanced" in out
    assert_png(tmp_path / "s4" / "figure5.png")


def test_margin_sweep_example(tubempc, tmp_path):
    out = run_example("margin_sweep.py", "-o", tmp_path, "--points", 3, "--threads", 2)
    keys = [f.key for f in tubempc.formulations()]
    assert f"{3 * len(keys)} closed loops" in out
    assert_png(tmp_path / "margin_sweep.png")
    rows = list(csv.DictReader(open(tmp_path / "margin_sweep.csv")))
    assert sorted({r["formulation"] for r in rows}) == sorted(keys) and len(rows) == 3 * len(keys)
    # A row is the same closed loop tubempc.run gives.
    r = rows[4]
    s = tubempc.load_scenario(SCENARIOS / "section4_is_mpc.yaml").with_push("eq18", "adversarial", float(r["wbar"]))
    s.formulation = r["formulation"]
    if r["built"] == "1":
        assert float(r["min_polygon_margin"]) == tubempc.run(s).summary["min_polygon_margin"]
