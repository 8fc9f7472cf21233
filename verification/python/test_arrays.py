"""Arrays have the documented shapes and dtypes, and the binding hands out views, not copies,
wherever the library holds the numbers contiguously."""
import numpy as np
import pytest

from conftest import SCENARIOS


@pytest.fixture(scope="module")
def run(tubempc):
    return tubempc.run(tubempc.load_scenario(SCENARIOS / "section4_is_mpc.yaml"))


def test_run_arrays(run):
    n = run.summary["steps"]
    shapes = {"t": (n,), "state": (n, 2, 3), "reference": (n, 2, 3), "input": (n, 2), "disturbance": (n, 2),
              "zmp": (n, 2), "box_lower": (n, 2), "box_upper": (n, 2), "dcm_error": (n, 2), "polygon_margin": (n,)}
    for name, shape in shapes.items():
        a = getattr(run, name)
        assert a.shape == shape and a.dtype == np.float64, name
        assert not a.flags.writeable, name  # a view of the result: read-only
        assert not a.flags.owndata, name
    # Two accesses are two views of one buffer (no copy per access).
    assert np.shares_memory(run.state, run.state)
    assert np.shares_memory(run.zmp, run.state)
    assert np.array_equal(run.zmp, run.state[:, :, 2])
    # The view keeps its Run alive.
    t = run.t
    assert t.base is not None
    traj = run.trajectory
    assert all(v.shape == (n,) and v.dtype == np.float64 for v in traj.values())
    assert list(traj)[:3] == ["t", "com_x", "com_vx"]
    assert isinstance(run.summary, dict) and isinstance(run.balanced, bool)


def test_a_view_outlives_its_run(tubempc):
    a = tubempc.run(tubempc.load_scenario(SCENARIOS / "section3_lqr_tube.yaml")).state
    import gc
    gc.collect()
    assert a.shape[1:] == (2, 3) and np.isfinite(a).all()


def test_experiment_and_qp_arrays(tubempc):
    e = tubempc.build(tubempc.load_scenario(SCENARIOS / "section3_lqr_tube.yaml"))
    n, N = e.samples, e.horizon
    assert e.box_lower.shape == (n + N + 1, 2) and e.box_lower.dtype == np.float64
    assert np.shares_memory(e.box_lower, e.box_lower)  # a view of the sampled plan
    assert e.reference_states(0).shape[1] == 3
    assert e.polygon(0).shape[1] == 2
    b = e.horizon_bounds(0)
    assert all(v.shape == (N,) for v in b.values())
    qp = e.condensed_qp(0, 10, e.reference_states(0)[10])
    assert qp.H.shape == (qp.num_variables, qp.num_variables) and qp.H.dtype == np.float64
    assert np.shares_memory(qp.H, qp.H) and not qp.H.flags.writeable
    r = tubempc.solve_qp(qp)
    assert r.status == "OPTIMAL"
    assert r.x.shape == (qp.num_variables,) and r.z.shape == (qp.A.shape[0],)
    assert np.shares_memory(r.x, r.x)
    assert max(r.kkt.values()) < 1e-8


def test_the_tridiagonal_solver_agrees_with_the_dense_one(tubempc):
    n = 6
    q = tubempc.TridiagonalQp(np.full(n, 2.0), np.full(n - 1, -0.5), np.linspace(-1, 1, n), np.full(n, -0.2), np.full(n, 0.3),
                              a=np.ones(n), b=0.5)
    tri, dense, exact = (tubempc.solve_qp(q, s) for s in ["tridiagonal", "dense", "exact"])
    assert tri.status == dense.status == exact.status == "OPTIMAL"
    assert np.allclose(tri.x, exact.x, atol=1e-9) and np.allclose(dense.x, exact.x, atol=1e-9)
    assert max(tri.kkt.values()) < 1e-9 and max(dense.kkt.values()) < 1e-9
    assert np.isnan(exact.kkt["stationarity"])  # the oracle reports no multipliers: not checked, not zero


def test_log_and_fit_arrays(tubempc):
    log = tubempc.simulate_log(tubempc.load_scenario(SCENARIOS / "section3_omega.yaml"))
    n = len(log)
    assert log.t.shape == (n,) and log.com.shape == (n, 2) and log.com_velocity.shape == (n, 2)
    assert np.shares_memory(log.com, log.com)
    fit = tubempc.fit(log)
    assert fit.w_max.shape == (2,) and fit.zmp_offset.dtype == np.float64
    no_velocity = tubempc.gait_log(log.t, log.com, log.zmp)
    assert not no_velocity.has_velocity and no_velocity.com_velocity.shape[0] == 0


def test_lti_sets_shapes(tubempc):
    s = tubempc.load_lti_scenario(SCENARIOS / "section2_3.yaml")
    r = tubempc.lti_sets(s)
    assert r["output_lower"].shape == (s.horizon + 1, s.C.shape[0])
    g = r["rinf"]["generators"]
    assert g.shape[0] == s.A.shape[0] and r["rinf"]["center"].shape == (s.A.shape[0],)
    lo, hi = tubempc.reachable_bounds(r["Phi"], s.D, s.w_lower, s.w_upper, s.C, r["output_lower"][0], r["output_upper"][0],
                                      s.horizon)
    assert np.array_equal(lo, r["output_lower"]) and np.array_equal(hi, r["output_upper"])


def test_the_zmp_box_weight_reaches_the_sampled_plan(tubempc):
    """sampling.zmp_box_y_weight from Python: on turning_12 (turned soles) k = 2 widens the
    lateral boxes and narrows the sagittal ones against the largest-area default; 0 is refused."""
    s = tubempc.load_scenario(SCENARIOS / "section3_lqr_tube.yaml")
    turning = [p for p in tubempc.standard_plans() if p.name == "turning_12"][0]
    base = s.on_plan(turning)
    assert base.zmp_box_y_weight == 1.0
    wide = tubempc.GaitScenario(base)
    wide.zmp_box_y_weight = 2.0
    a, b = tubempc.build(base), tubempc.build(wide)
    width_a = np.asarray(a.box_upper) - np.asarray(a.box_lower)
    width_b = np.asarray(b.box_upper) - np.asarray(b.box_lower)
    assert (width_b[:, 1] > width_a[:, 1] + 1e-9).any() and (width_b[:, 0] < width_a[:, 0] - 1e-9).any()
    assert (width_b[:, 1] >= width_a[:, 1] - 1e-12).all()
    with pytest.raises(ValueError, match="zmp_box_y_weight: 0"):
        wide.zmp_box_y_weight = 0.0
