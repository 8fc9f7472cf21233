"""The Python module returns the command-line program's numbers for the same scenario, bit for bit:
both are the same C++ library. Every float compared here is compared with ==, never a tolerance
(the CLI's CSV and JSON print doubles with 17 significant digits, which round-trip)."""
import pathlib

import numpy as np
import pytest

from conftest import SCENARIOS, SOURCE, TIMING_COLUMNS, cli, read_csv_columns, read_json


def assert_columns_equal(python_columns, cli_columns):
    assert list(python_columns) == list(cli_columns)
    for name, values in cli_columns.items():
        if name in TIMING_COLUMNS:
            continue
        a = np.asarray(python_columns[name])
        b = np.asarray(values)
        assert a.shape == b.shape, name
        # Bit-for-bit: equal as bytes (so -0.0 != 0.0 and NaN == NaN would both be caught).
        assert a.tobytes() == b.tobytes(), f"column {name} differs at {np.flatnonzero(a != b)[:5]}"


def assert_json_equal(python_value, cli_value):
    if isinstance(cli_value, dict):
        assert list(python_value) == list(cli_value)
        for k in cli_value:
            if k not in TIMING_COLUMNS:
                assert_json_equal(python_value[k], cli_value[k])
    elif isinstance(cli_value, list):
        assert len(python_value) == len(cli_value)
        for a, b in zip(python_value, cli_value):
            assert_json_equal(a, b)
    else:
        assert type(python_value) is type(cli_value) and python_value == cli_value, (python_value, cli_value)


@pytest.mark.parametrize("scenario,formulation", [
    ("section3_lqr_tube.yaml", None),
    ("section3_lqr_tube.yaml", "nominal-mpc"),
    ("section4_is_mpc.yaml", None),
    ("section4_is_mpc.yaml", "restricted-tracking-is-mpc"),
    ("section3_omega.yaml", None),
])
def test_run_equals_cli_run(tubempc, tmp_path, scenario, formulation):
    s = tubempc.load_scenario(SCENARIOS / scenario)
    args = ["run", SCENARIOS / scenario, "-o", tmp_path / "cli"]
    if formulation:
        s.formulation = formulation
        args += ["--formulation", formulation]
    r = tubempc.run(s)
    cli(*args)
    assert_columns_equal(r.trajectory, read_csv_columns(tmp_path / "cli" / "trajectory.csv"))
    assert_json_equal(r.summary, read_json(tmp_path / "cli" / "summary.json"))
    # The arrays are the same numbers as the table's columns.
    t = r.trajectory
    assert r.t.tobytes() == t["t"].tobytes()
    assert r.state[:, 1, 2].tobytes() == t["zmp_y"].tobytes()
    assert r.input[:, 0].tobytes() == t["u_x"].tobytes()
    assert r.balanced == read_json(tmp_path / "cli" / "summary.json")["balanced"]


def test_a_scenario_built_from_dicts_runs_as_its_file_does(tubempc, tmp_path):
    d = {"name": "from-python", "kind": "gait", "model": {"com_height": 0.78, "gravity": 9.81},
         "sampling": {"delta": 0.01, "horizon": 60}, "plan": {"standard": "side_step_8"}, "formulation": "lqr-tube",
         "lqr": {"state_weight": 1, "input_weight": 0.01, "psi": 10},
         "disturbance": {"D": [0, 0.01, 0], "time": "discrete",
                         "x": {"lower": -0.1234567890123457, "upper": 0.1, "generator": "random", "seed": 7},
                         "y": {"lower": -0.1, "upper": 0.1, "generator": "random", "seed": 8}}}
    path = tmp_path / "from_python.yaml"
    path.write_text(tubempc.scenario_to_yaml(d))
    cli("run", path, "-o", tmp_path / "cli")
    s = tubempc.scenario_from_dict(d)
    assert s.disturbance(0)["lower"] == -0.1234567890123457 and s.horizon == 60 and s.plan.name == "side_step_8"
    r = tubempc.run(s)
    assert_columns_equal(r.trajectory, read_csv_columns(tmp_path / "cli" / "trajectory.csv"))
    assert r.state.shape == (r.summary["steps"], 2, 3)


def test_restricted_bounds_equal_cli_sets(tubempc):
    for scenario, sample in [("section3_lqr_tube.yaml", 0), ("section4_is_mpc.yaml", 250)]:
        s = tubempc.load_scenario(SCENARIOS / scenario)
        out = cli("sets", SCENARIOS / scenario, "--sample", sample).stdout
        assert_columns_equal(tubempc.restricted_bounds(s, sample), read_csv_columns(out, is_text=True))


def test_lti_sets_equal_cli_sets(tubempc):
    s = tubempc.load_lti_scenario(SCENARIOS / "section2_3.yaml")
    out = cli("sets", SCENARIOS / "section2_3.yaml").stdout
    py = tubempc.lti_sets(s)
    assert_columns_equal(py["table"], read_csv_columns(out, is_text=True))
    rinf = [line for line in out.splitlines() if line.startswith("# rinf:")][0]
    assert f"s = {py['rinf']['s']}," in rinf
    assert f"alpha = {py['rinf']['alpha']!r}" in rinf or float(rinf.split("alpha = ")[1].split(",")[0]) == py["rinf"]["alpha"]
    limits = [line for line in out.splitlines() if line.startswith("# limit y0")][0]
    lo, hi = (float(v) for v in limits.split("[")[1].rstrip("]").split(", "))
    assert (lo, hi) == py["output_limits"][0]
    # The (N+1) x rows arrays are the table's columns.
    assert py["output_lower"][:, 0].tobytes() == py["table"]["y0_lower"].tobytes()


def test_qp_solve_equals_cli_qp_solve(tubempc, tmp_path):
    s = tubempc.load_scenario(SCENARIOS / "section4_is_mpc.yaml")
    e = tubempc.build(s)
    qp = e.condensed_qp(1, 120, e.reference_states(1)[120])
    path = tmp_path / "qp.json"
    path.write_text(qp.to_json())
    for solver in ["dense", "exact"]:
        out = cli("qp-solve", path, "--solver", solver).stdout
        fields = dict(line.split(": ", 1) for line in out.splitlines())
        py = tubempc.solve_qp(tubempc.qp_from_json(path.read_text()), solver)
        assert py.status == fields["status"] == "OPTIMAL"
        assert py.objective == float(fields["objective"])
        cli_x = [float(v) for v in fields["x"].strip("[]").split(", ")]
        assert py.x.tolist() == cli_x
        if solver == "dense":
            assert py.iterations == int(fields["iterations"])
            assert py.primal_residual == float(fields["primal_residual"])
            assert py.dual_residual == float(fields["dual_residual"])
        else:
            assert py.objective_exact == fields["objective_exact"]


def test_margin_cells_equal_cli_margins(tubempc, tmp_path):
    path = SCENARIOS / "section3_lqr_tube.yaml"
    cli("margins", path, "-o", tmp_path / "m", "--seeds", 1, "--precision", 0.2, "--threads", 2)
    table = {(c["formulation"], c["direction"], c["generator"]): c for c in read_json(tmp_path / "m" / "margins.json")["cells"]}
    s = tubempc.load_scenario(path)
    for key in [("lqr-tube", "eq19", "constant+"), ("restricted-is-mpc", "eq18", "adversarial"),
                ("nominal-mpc", "eq17", "random"), ("tracking-is-mpc", "omega-", "zero")]:
        py = tubempc.margin_cell(s, *key, precision=0.2, seeds=1, threads=1)
        assert_json_equal(py, table[key])


def test_compare_equals_cli_compare(tubempc, tmp_path):
    path = SCENARIOS / "section3_lqr_tube.yaml"
    cli("compare", path, "-o", tmp_path / "c", "--no-figures")
    py = tubempc.compare(tubempc.load_scenario(path))
    assert_columns_equal(read_csv_columns(py["csv"], is_text=True), read_csv_columns(tmp_path / "c" / "compare.csv"))
    assert [r["formulation"] for r in py["rows"]] == [f.key for f in tubempc.formulations()]


def test_sweep_cells_equal_cli_sweep(tubempc, tmp_path):
    grid_path = SOURCE / "reports" / "sweep" / "example_grid.yaml"
    cli("sweep", grid_path, "-o", tmp_path / "s", "--threads", 1)
    lines = (tmp_path / "s" / "sweep.csv").read_text().splitlines()
    grid = tubempc.load_sweep_grid(grid_path)
    assert grid.header == lines[0] and len(grid) == len(lines) - 1 == 24
    for i in [0, 5, 17, 23]:
        assert grid.cell_row(i) == lines[i + 1] + "\n"
    cell = grid.cell(5)
    assert cell["index"] == 5.0 and cell["formulation"] == lines[6].split(",")[2]
    # The whole grid run from Python writes the same table.
    run = tubempc.run_sweep(grid, tmp_path / "py", threads=2)
    assert run["cells_run"] == 24
    assert (tmp_path / "py" / "sweep.csv").read_text() == (tmp_path / "s" / "sweep.csv").read_text()


def test_simulated_log_and_fit_equal_cli(tubempc, tmp_path):
    path = SCENARIOS / "section3_omega.yaml"
    cli("simulate-log", path, "-o", tmp_path / "log.csv", "--seed", 3)
    cli_log = (tmp_path / "log.csv").read_text()
    log = tubempc.simulate_log(tubempc.load_scenario(path), seed=3)
    assert log.to_csv() == "".join(cli_log.splitlines(keepends=True)[1:])  # after the "# tubempc simulate-log" line
    cli("fit", tmp_path / "log.csv", "-o", tmp_path / "bounds.yaml")
    fit = tubempc.fit(tubempc.load_gait_log(tmp_path / "log.csv"))
    assert fit.status == "CONVERGED"
    assert fit.to_yaml(str(tmp_path / "log.csv")) == (tmp_path / "bounds.yaml").read_text()
    # A log from arrays is the same log.
    again = tubempc.gait_log(log.t, log.com, log.zmp, log.com_velocity)
    assert again.to_csv() == log.to_csv()


def test_robot_run_equals_cli_run(tubempc, tmp_path):
    if not tubempc.robot_plant_available():
        pytest.skip("this build has no MuJoCo (Debian: libmujoco-dev)")
    path = SCENARIOS / "jvrc1_stabilised.yaml"
    r = tubempc.run(tubempc.load_scenario(path))
    cli("run", path, "-o", tmp_path / "cli")
    assert r.is_robot
    assert_columns_equal(r.trajectory, read_csv_columns(tmp_path / "cli" / "trajectory.csv"))
    assert_json_equal(r.summary, read_json(tmp_path / "cli" / "summary.json"))
    landings = read_csv_columns(tmp_path / "cli" / "landings.csv")
    assert [l["position_error"] for l in r.landings] == landings["position_error"]
    joints = read_csv_columns(tmp_path / "cli" / "joints.csv")
    n = r.summary["steps"]
    assert r.joint_positions.shape == r.joint_torques.shape == (n, len(r.joint_names)) and len(r.joint_names) == 34
    for j, name in enumerate(r.joint_names):
        assert r.joint_positions[:, j].tolist() == joints["q_" + name]
        assert r.joint_velocities[:, j].tolist() == joints["qdot_" + name]
        assert r.joint_torques[:, j].tolist() == joints["tau_" + name]
    forces = read_csv_columns(tmp_path / "cli" / "contact_forces.csv")
    assert r.contact_forces.shape == (n, 2, 3)
    for f, foot in enumerate(["left", "right"]):
        for i, c in enumerate("xyz"):
            assert r.contact_forces[:, f, i].tolist() == forces[f"{foot}_f{c}"]
    res = r.lip_residuals()
    assert_columns_equal(res["table"], read_csv_columns(tmp_path / "cli" / "lip_residuals.csv"))
    assert res["stats"] == read_json(tmp_path / "cli" / "lip_residuals.json")
    assert res["by_phase"] == read_json(tmp_path / "cli" / "lip_residuals_by_phase.json")


def test_a_plan_built_from_dicts_is_the_file_it_mirrors(tubempc):
    # datasets/plans/straight_10.yaml written out as Python values: 10 steps of 0.2 m (x = 0.2 (k - 1),
    # as the generator computed it), the last one closing the stance at 1.8 m.
    steps = [("right", 0, -0.09), ("left", 0, 0.09)] + [
        ("right" if k % 2 == 0 else "left", 0.2 * (k - 1) if k < 11 else 1.8, -0.09 if k % 2 == 0 else 0.09) for k in range(2, 12)]
    d = {"name": "straight_10", "com_height": 0.78, "sole": {"half_length": 0.112, "half_width": 0.065},
         "timing": {"init_dsp_duration": 0.6, "single_support_duration": 0.7, "double_support_duration": 0.1,
                    "final_dsp_duration": 0.6},
         "num_steps": 10, "total_duration": 9.099999999999998,
         "footsteps": [{"index": i, "foot": f, "x": x, "y": y, "z": 0, "yaw": 0} for i, (f, x, y) in enumerate(steps)]}
    from_dict = tubempc.plan_from_dict(d)
    from_file = tubempc.load_plan(SOURCE / "datasets" / "plans" / "straight_10.yaml")
    assert from_dict.contacts.tobytes() == from_file.contacts.tobytes()
    assert from_dict.feet == from_file.feet and from_dict.duration == from_file.duration
    assert from_dict.to_yaml() == from_file.to_yaml()
    with pytest.raises(tubempc.ScenarioError):
        tubempc.plan_from_dict({**d, "footsteps": d["footsteps"][:1]})
