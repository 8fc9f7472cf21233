"""Library errors arrive in Python as exceptions of the matching type (tubempc.Error and its
subclasses, ValueError / OSError where the kind of error is that), with the library's message, the
same text the CLI prints after "tubempc: error: "."""
import numpy as np
import pytest

from conftest import SCENARIOS, SOURCE, cli


def cli_error(*args):
    p = cli(*args, check=False)
    assert p.returncode != 0
    prefix = "tubempc: error: "
    assert p.stderr.startswith(prefix), p.stderr
    return p.returncode, p.stderr[len(prefix):].rstrip("\n")


def test_the_hierarchy(tubempc):
    assert issubclass(tubempc.Error, RuntimeError)
    for name in ["DimensionError", "InvalidValueError", "ScenarioError"]:
        assert issubclass(getattr(tubempc, name), tubempc.Error) and issubclass(getattr(tubempc, name), ValueError)
    for name in ["NotStabilizableError", "NotSchurError", "DegenerateSetError", "IllConditionedError", "ConvergenceError",
                 "ResourceLimitError"]:
        assert issubclass(getattr(tubempc, name), tubempc.Error)
    assert issubclass(tubempc.IoError, OSError) and issubclass(tubempc.InputFileError, OSError)


def test_a_bad_scenario_key_is_a_scenario_error_with_the_cli_message(tubempc, tmp_path):
    path = tmp_path / "bad.yaml"
    text = (SCENARIOS / "section3_lqr_tube.yaml").read_text().replace("horizon: 100", "horizon: -3")
    path.write_text(text)
    code, message = cli_error("run", path, "-o", tmp_path / "out")
    with pytest.raises(tubempc.ScenarioError) as e:
        tubempc.load_scenario(path)
    assert str(e.value) == message and code == 2
    with pytest.raises(tubempc.ScenarioError, match="sampling.horizon"):
        tubempc.scenario_from_dict({"kind": "gait", "plan": {"standard": "straight_10"}, "sampling": {"horizon": -3}})


def test_an_unknown_formulation_is_a_scenario_error_naming_the_keys(tubempc, tmp_path):
    code, message = cli_error("run", SCENARIOS / "section3_lqr_tube.yaml", "-o", tmp_path / "o", "--formulation", "nope")
    with pytest.raises(tubempc.ScenarioError) as e:
        tubempc.formulation("nope")
    assert "'nope' is not one of nominal-mpc, lqr-tube" in str(e.value)
    assert message.split(": ", 1)[1] == str(e.value).split(": ", 1)[1]  # the field's name differs: --formulation / key
    s = tubempc.load_scenario(SCENARIOS / "section3_lqr_tube.yaml")
    s.formulation = "nope"
    with pytest.raises(tubempc.ScenarioError, match="formulation: 'nope'"):
        tubempc.run(s)


def test_an_empty_restriction_is_a_degenerate_set_error_with_the_cli_message(tubempc, tmp_path):
    s = tubempc.load_scenario(SCENARIOS / "section3_lqr_tube.yaml").with_push("eq19", "constant+", 5.0)
    path = tmp_path / "big.yaml"
    path.write_text((SCENARIOS / "section3_lqr_tube.yaml").read_text().replace("0.12", "5.0"))
    code, message = cli_error("run", path, "-o", tmp_path / "o")
    with pytest.raises(tubempc.DegenerateSetError) as e:
        tubempc.build(s)
    assert "restricted ZMP bounds are empty" in str(e.value)
    with pytest.raises(tubempc.DegenerateSetError) as e2:
        tubempc.run(tubempc.load_scenario(path))
    assert str(e2.value) == message and code == 2


def test_value_and_dimension_errors(tubempc):
    with pytest.raises(tubempc.DimensionError, match=r"f \(3x1\) must have 2 rows"):
        tubempc.QpProblem(np.eye(2), np.zeros(3))
    with pytest.raises(tubempc.InvalidValueError, match="non-finite"):
        tubempc.QpProblem(np.eye(2), np.array([np.nan, 0.0]))
    with pytest.raises(tubempc.InvalidValueError, match="generator: 'sideways'"):
        tubempc.load_scenario(SCENARIOS / "section3_lqr_tube.yaml").with_push("eq19", "sideways", 0.1)
    with pytest.raises(tubempc.InvalidValueError, match="solver: 'osqp'"):
        tubempc.solve_qp(tubempc.random_qp(1)[0], "osqp")
    with pytest.raises(tubempc.DimensionError, match="zmp: 4 x 2, expected 5 x 2"):
        tubempc.gait_log(np.arange(5.0), np.zeros((5, 2)), np.zeros((4, 2)))
    with pytest.raises(tubempc.InvalidValueError, match="has run"):
        e = tubempc.build(tubempc.load_scenario(SCENARIOS / "section3_lqr_tube.yaml"))
        e.run()
        e.run()
    # A pybind11 argument of the wrong type is Python's TypeError, before the library sees it.
    with pytest.raises(TypeError):
        tubempc.run("section3_lqr_tube.yaml")


def test_set_and_resource_errors(tubempc):
    with pytest.raises(tubempc.NotSchurError, match="spectral radius 2 >= 1"):
        tubempc.minimal_rpi(2 * np.eye(2), np.eye(2), -np.ones(2), np.ones(2))
    qp = tubempc.random_qp(3, min_variables=10, max_variables=10, infeasible_probability=0.0)[0]
    with pytest.raises(tubempc.ResourceLimitError, match="max_work"):
        tubempc.solve_qp(qp, "exact", max_work=1)


def test_files_that_cannot_be_read_or_written(tubempc, tmp_path):
    code, message = cli_error("fit", tmp_path / "missing.csv", "-o", tmp_path / "b.yaml")
    with pytest.raises(tubempc.ScenarioError) as e:
        tubempc.load_gait_log(tmp_path / "missing.csv")
    assert str(e.value) == message
    (tmp_path / "a_file").write_text("x")
    grid = SOURCE / "reports" / "sweep" / "example_grid.yaml"
    code, message = cli_error("sweep", grid, "-o", tmp_path / "a_file" / "sub")
    with pytest.raises(tubempc.IoError) as e:
        tubempc.run_sweep(tubempc.load_sweep_grid(grid), tmp_path / "a_file" / "sub")
    assert str(e.value) == message and code == 1
    assert isinstance(e.value, OSError)


def test_an_infeasible_qp_is_a_status(tubempc):
    qp = tubempc.QpProblem(np.eye(1), np.zeros(1), A=np.array([[1.0], [1.0]]), l=np.array([1.0, -np.inf]),
                           u=np.array([np.inf, 0.0]))
    for solver in ["dense", "exact"]:
        r = tubempc.solve_qp(qp, solver)
        assert r.status == "INFEASIBLE", solver
