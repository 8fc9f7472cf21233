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
import math as _math
import re as _re

from ._tubempc import *  # noqa: F401,F403
from ._tubempc import __version__, parse_plan, parse_scenario

# A plain (unquoted) YAML scalar that reads back as the same string: names, keys, paths.
_PLAIN = _re.compile(r"^[A-Za-z_./][A-Za-z0-9_./+-]*$")
_NOT_PLAIN = {"true", "false", "yes", "no", "on", "off", "null", "y", "n"}


def _yaml(value):
    """Python values as YAML flow text, which the scenario parser reads exactly as a file: strings
    plain where YAML keeps them strings (the parser expects names unquoted), numbers with repr
    (17 significant digits round-trip)."""
    if isinstance(value, dict):
        return "{" + ", ".join(f"{_yaml(str(k))}: {_yaml(v)}" for k, v in value.items()) + "}"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_yaml(v) for v in value) + "]"
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if _math.isnan(value):
            return ".nan"
        if _math.isinf(value):
            return ".inf" if value > 0 else "-.inf"
        return repr(value)
    if hasattr(value, "tolist"):  # NumPy scalars and arrays
        return _yaml(value.tolist())
    text = str(value)
    if _PLAIN.match(text) and text.lower() not in _NOT_PLAIN:
        return text
    return _json.dumps(text)


def scenario_from_dict(scenario, base_dir="."):
    """A gait scenario from Python dicts and lists: the keys of a scenario file (datasets/README.md),
    e.g. {"kind": "gait", "plan": {"standard": "straight_10"}, "formulation": "lqr-tube", ...}.
    It is read by the same parser as a file, so a bad key raises the same ScenarioError naming the
    key's path; base_dir resolves relative files. scenario_to_yaml gives the text it parses."""
    return parse_scenario(scenario_to_yaml(scenario), str(base_dir))


def plan_from_dict(plan):
    """A footstep plan from Python dicts and lists: the keys of a plan file (datasets/README.md),
    e.g. {"name": "mine", "com_height": 0.8, "sole": {...}, "timing": {...}, "num_steps": 2,
    "footsteps": [{"index": 0, "foot": "right", "x": 0, "y": -0.09, "z": 0, "yaw": 0}, ...]}, read
    by the plan file's parser (ScenarioError names the contact and the field)."""
    if not isinstance(plan, dict):
        raise TypeError(f"plan: expected a dict, got {type(plan).__name__}")
    return parse_plan(_yaml(plan) + "\n")


def scenario_to_yaml(scenario):
    """The YAML text of a scenario dict (write it to a file and `tubempc run FILE` reads the same scenario)."""
    if not isinstance(scenario, dict):
        raise TypeError(f"scenario: expected a dict, got {type(scenario).__name__}")
    return _yaml(scenario) + "\n"
