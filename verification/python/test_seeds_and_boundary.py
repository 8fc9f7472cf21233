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
    s = tubempc.load_scenario(SCENARIOS / "jvrc1_stabilised.yaml")
    with pytest.raises(tubempc.InvalidValueError, match="set_generator: not for plant.kind: mujoco: the robot's disturbance"):
        s.set_generator("random", 5)


# Arrays and values that enter the library from Python are checked before use and refused with
# the documented error type (issue 35 item 7); each case runs in a child process, since before
# the fix one of them (minimal_rpi on empty arrays) crashed the interpreter with SIGSEGV.
BOUNDARY_CASES = [
    ("minimal_rpi(np.zeros((0, 0)), np.zeros((0, 0)), np.zeros(0), np.zeros(0))", "DimensionError",
     "a system needs at least one state"),
    ("reachable_bounds(np.zeros((0, 0)), np.zeros((0, 0)), np.zeros(0), np.zeros(0), np.zeros((0, 0)), np.zeros(0), "
     "np.zeros(0), 3)", "DimensionError", "a system needs at least one state"),
    ("reachable_bounds(0.5 * np.eye(2), np.eye(2), -np.ones(2), np.ones(2), np.full((1, 2), np.nan), -np.ones(1), "
     "np.ones(1), 3)", "InvalidValueError", "is not finite"),
    ("reachable_bounds(0.5 * np.eye(2), np.eye(2), -np.ones(2), np.ones(2), np.ones((1, 2)), np.array([np.nan]), "
     "np.ones(1), 3)", "InvalidValueError", "NaN bound"),
    ("reachable_bounds(0.5 * np.eye(2), np.eye(2), -np.ones(2), np.ones(2), np.ones((1, 2)), -np.ones(1), np.ones(1), "
     "10**9)", "ResourceLimitError", "restricted_bounds with N = 1000000000"),
    ("random_qp(1, 1, 10**8)", "ResourceLimitError", "max_variables = 100000000 is above 1500"),
    ("load_scenario(SCENARIO).with_push('eq19', 'random', float('nan'))", "InvalidValueError", "wbar: the push amplitude"),
    ("load_scenario(SCENARIO).with_push('eq19', 'random', -1.0)", "InvalidValueError", "wbar: the push amplitude"),
]


@pytest.mark.parametrize("call,error,text", BOUNDARY_CASES)
def test_bad_arrays_and_values_are_refused_with_the_documented_error(tubempc, call, error, text):
    import subprocess
    import sys
    program = (
        "import numpy as np, tubempc\n"
        f"SCENARIO = {str(SCENARIOS / 'section3_lqr_tube.yaml')!r}\n"
        "try:\n"
        f"    tubempc.{call}\n"
        "    print('RETURNED')\n"
        "except tubempc.Error as e:\n"
        "    print(type(e).__name__ + ': ' + str(e))\n")
    p = subprocess.run([sys.executable, "-c", program], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, f"the interpreter died ({p.returncode}): {p.stderr[-500:]}"
    out = p.stdout.strip()
    assert out.startswith(error + ": ") and text in out, out
