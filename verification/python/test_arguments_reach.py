"""Python passes what it is given (issue 34 item 10): for the bindings that take values, one
argument changed at a time changes the result (so it reaches the library), and where the CLI has
the same option, the Python call and the CLI call with that option agree, defaults included.
Before, `simulate_log(s, outliers=f)` drew its outliers at 0.05 m and `tubempc simulate-log
--outliers f` at 0.1 m (two defaults); the one default now lives in the library (LogNoise)."""
import numpy as np
import pytest

from conftest import SCENARIOS, cli, read_csv_columns

SECTION3 = SCENARIOS / "section3_lqr_tube.yaml"


def log_arrays(log):
    return np.hstack([np.asarray(log.t)[:, None], np.asarray(log.com), np.asarray(log.zmp)])


@pytest.fixture(scope="module")
def scenario(tubempc):
    return tubempc.load_scenario(SECTION3)


# simulate_log: every noise argument, one at a time, against the defaults (outlier_size against
# the same outlier fraction, since without outliers it has nothing to act on).
@pytest.mark.parametrize("base_kwargs,kwargs", [
    (dict(), dict(position_sigma=0.003)),
    (dict(), dict(velocity_sigma=0.05)),
    (dict(), dict(outliers=0.1)),
    (dict(outliers=0.1), dict(outliers=0.1, outlier_size=0.3)),
    (dict(), dict(seed=2)),
])
def test_each_simulate_log_argument_changes_the_log(tubempc, scenario, base_kwargs, kwargs):
    base = tubempc.simulate_log(scenario, **base_kwargs)
    changed = tubempc.simulate_log(scenario, **kwargs)
    if "velocity_sigma" in kwargs:
        assert not np.array_equal(np.asarray(base.com_velocity), np.asarray(changed.com_velocity))
    else:
        assert not np.array_equal(log_arrays(base), log_arrays(changed)), kwargs


def test_simulate_log_velocity_false_drops_the_velocity(tubempc, scenario):
    assert tubempc.simulate_log(scenario).has_velocity
    assert not tubempc.simulate_log(scenario, velocity=False).has_velocity


@pytest.mark.parametrize("kwargs,flags", [
    (dict(), []),
    (dict(outliers=0.05), ["--outliers", "0.05"]),  # the outlier size from each side's default
    (dict(outliers=0.05, outlier_size=0.2, seed=3), ["--outliers", "0.05", "--outlier-size", "0.2", "--seed", "3"]),
    (dict(position_sigma=0.002, velocity_sigma=0.03), ["--noise", "0.002", "--velocity-noise", "0.03"]),
    (dict(velocity=False), ["--no-velocity"]),
])
def test_simulate_log_equals_the_cli_option_for_option(tubempc, scenario, tmp_path, kwargs, flags):
    out = tmp_path / "log.csv"
    cli("simulate-log", SECTION3, "-o", out, *flags)
    c = read_csv_columns(out)
    log = tubempc.simulate_log(scenario, **kwargs)
    np.testing.assert_array_equal(np.asarray(log.t), c["t"])
    for axis, name in enumerate("xy"):
        np.testing.assert_array_equal(np.asarray(log.com)[:, axis], c["com_" + name])
        np.testing.assert_array_equal(np.asarray(log.zmp)[:, axis], c["zmp_" + name])
    assert log.has_velocity == ("com_vx" in c)


@pytest.fixture(scope="module")
def noisy_log(tubempc, scenario):
    return tubempc.simulate_log(scenario, position_sigma=0.002, outliers=0.02, seed=5)


@pytest.mark.parametrize("kwargs,field", [(dict(loss="huber"), "omega"), (dict(loss="none"), "omega"),
                                          (dict(confidence=0.99), "omega_upper"), (dict(push_window=4), "w_max")])
def test_each_fit_argument_changes_the_fit(tubempc, noisy_log, kwargs, field):
    base, changed = tubempc.fit(noisy_log), tubempc.fit(noisy_log, **kwargs)
    a, b = np.asarray(getattr(base, field)), np.asarray(getattr(changed, field))
    assert not np.array_equal(a, b), (kwargs, field, a, b)


def test_the_fit_window_reaches_a_position_only_fit(tubempc, scenario):
    log = tubempc.simulate_log(scenario, velocity=False, position_sigma=0.002, seed=2)
    assert tubempc.fit(log).omega != tubempc.fit(log, window=10).omega


@pytest.mark.parametrize("kwargs,flags", [(dict(), []), (dict(confidence=0.99, push_window=3, loss="huber"),
                                                         ["--confidence", "0.99", "--push-window", "3", "--loss", "huber"])])
def test_fit_equals_the_cli_option_for_option(tubempc, noisy_log, tmp_path, kwargs, flags):
    log_file = tmp_path / "log.csv"
    log_file.write_text(noisy_log.to_csv())
    cli("fit", log_file, "-o", tmp_path / "bounds.yaml", *flags)
    r = tubempc.fit(tubempc.load_gait_log(log_file), **kwargs)
    assert r.to_yaml(str(log_file)) == (tmp_path / "bounds.yaml").read_text()


# with_push: each argument changes the closed loop (the CoM path: eq18 and eq19 draw the same w).
@pytest.mark.parametrize("args", [("eq18", "random", 0.12, 1), ("eq19", "flip", 0.12, 1), ("eq19", "random", 0.3, 1),
                                  ("eq19", "random", 0.12, 9)])
def test_each_with_push_argument_changes_the_run(tubempc, scenario, args):
    base = tubempc.run(scenario.with_push("eq19", "random", 0.12, 1))
    got = tubempc.run(scenario.with_push(*args))
    assert not np.array_equal(np.asarray(base.state), np.asarray(got.state)), args


def test_set_generator_equals_the_cli_run_disturbance_and_its_seed_reaches_the_run(tubempc, tmp_path):
    # `run --disturbance random` keeps the scenario's seeds, as set_generator(kind) without a seed does.
    cli("run", SECTION3, "-o", tmp_path / "r", "--disturbance", "random")
    c = read_csv_columns(tmp_path / "r" / "trajectory.csv")
    s = tubempc.load_scenario(SECTION3)
    s.set_generator("random")
    np.testing.assert_array_equal(np.asarray(tubempc.run(s).disturbance)[:, 0], c["w_x"])
    s.set_generator("random", 7)
    assert not np.array_equal(np.asarray(tubempc.run(s).disturbance)[:, 0], c["w_x"])


def test_set_disturbance_reaches_the_tube(tubempc):
    s = tubempc.load_scenario(SECTION3)
    before = repr(tubempc.build(s).tube_disturbance(0))
    s.set_disturbance(0, -0.2, 0.2)
    after = repr(tubempc.build(s).tube_disturbance(0))
    assert before != after, before


@pytest.mark.parametrize("kwargs", [dict(seed=2), dict(min_variables=9, max_variables=9), dict(infeasible_probability=1.0)])
def test_each_random_qp_argument_changes_the_problem(tubempc, kwargs):
    a = tubempc.random_qp(1)
    b = tubempc.random_qp(**{"seed": 1, **kwargs})
    assert (a[0].to_json(), a[1]) != (b[0].to_json(), b[1]), kwargs


def test_margin_cell_precision_and_seeds_reach_the_search_and_threads_do_not_change_it(tubempc, scenario):
    def cell(**k):
        return tubempc.margin_cell(scenario, "lqr-tube", "eq19", "random", **k)["margin"]
    base = cell(precision=0.05, seeds=2)
    assert cell(precision=0.005, seeds=2) != base
    assert cell(precision=0.05, seeds=2, threads=1) == base
