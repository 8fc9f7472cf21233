"""tubempc: robust model predictive control by constraint restriction ("tube MPC") for humanoid
gait, from Python.

The module is the C++ library (pybind11), not a second implementation: a scenario loaded here and
run with ``tubempc.run`` gives the numbers ``tubempc run`` writes, bit for bit.

    import tubempc
    s = tubempc.load_scenario("datasets/scenarios/section3_lqr_tube.yaml")
    r = tubempc.run(s)                 # the closed loop on the LIP (or the robot: plant.kind mujoco)
    r.state[:, 1, 2]                   # the lateral ZMP x_z of every sample
    r.summary["min_polygon_margin"], r.balanced
    [f.key for f in tubempc.formulations()]

Errors are Python exceptions of the library's types (tubempc.ScenarioError, ...), with its messages.
"""
import json as _json

from ._tubempc import *  # noqa: F401,F403
from ._tubempc import __version__, parse_scenario


def scenario_from_dict(scenario, base_dir="."):
    """A gait scenario from Python dicts and lists: the keys of a scenario file (datasets/README.md),
    e.g. {"kind": "gait", "plan": {"standard": "straight_10"}, "formulation": "lqr-tube", ...}.
    It is read by the same parser as a file (JSON is YAML), so a bad key raises the same
    ScenarioError naming the key's path; base_dir resolves relative files."""
    return parse_scenario(_json.dumps(scenario), str(base_dir))
