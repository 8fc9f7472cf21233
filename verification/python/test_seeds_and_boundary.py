"""The one seeding rule of the two axes (sim/disturbance_source.hpp, axis_seed) from Python, and
the robot's refusals at the boundary (issue 35 items 3 and 4)."""
import numpy as np
import pytest

from conftest import SCENARIOS


def test_set_generator_seeds_the_axes_apart_and_the_run_draws_them_independently(tubempc):
    s = tubempc.load_scenario(SCENARIOS / "section3_lqr_tube.yaml")
    s.set_generator("random", 5)
    assert s.disturbance(0)["seed"] == 5 and s.disturbance(1)["seed"] == 1005
    r = tubempc.run(s)
    w = np.asarray(r.disturbance)
    assert w.shape[1] == 2 and w.shape[0] > 100
    assert not np.any(w[:, 0] == w[:, 1]), "the two axes drew the same values"
    assert abs(np.corrcoef(w[:, 0], w[:, 1])[0, 1]) < 0.15
    # The same seed through with_push gives the same two streams (one rule).
    p = s.with_push("eq19", "random", 0.12, 5)
    assert p.disturbance(0)["seed"] == 5 and p.disturbance(1)["seed"] == 1005
    # Another seed changes the run.
    t = tubempc.load_scenario(SCENARIOS / "section3_lqr_tube.yaml")
    t.set_generator("random", 6)
    assert not np.array_equal(np.asarray(tubempc.run(t).disturbance), w)


def test_a_scenario_without_seeds_draws_its_axes_from_1_and_1001(tubempc):
    s = tubempc.load_scenario(SCENARIOS / "section3_lqr_tube.yaml")
    assert s.disturbance(0)["seed"] == 1 and s.disturbance(1)["seed"] == 1001


def test_set_generator_is_refused_on_the_robot(tubempc):
    if not tubempc.robot_plant_available():
        pytest.skip("this build has no MuJoCo")
    s = tubempc.load_scenario(SCENARIOS / "jvrc1_straight_10.yaml")
    with pytest.raises(tubempc.InvalidValueError, match="set_generator: not for a scenario on the robot"):
        s.set_generator("random", 5)
