// The tube's sets from Python: the restricted bounds of a gait scenario along the horizon, and for
// an LTI scenario (Section 2) Y (-) C R_n, U (-) F R_n and the outer approximation of R_inf.
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "tubempc/io/scenario.hpp"
#include "tubempc/report/lti_sets.hpp"
#include "tubempc/sets/reachable_sets.hpp"

namespace tubempc::python {

namespace {

py::dict rinf_dict(const RinfApproximation& F) {
  py::dict d;
  d["s"] = F.s;
  d["alpha"] = F.alpha;
  d["epsilon"] = F.epsilon;
  d["eta"] = F.eta;
  d["center"] = F.set.center();
  d["generators"] = F.set.generators();
  return d;
}

Box box_of(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) { return Box(lower, upper); }

}  // namespace

void bind_sets(py::module_& m) {
  m.def(
      "restricted_bounds",
      [](const GaitScenario& s, int sample) {
        CsvTable t;
        {
          py::gil_scoped_release release;
          t = horizon_bounds_of(build_gait_experiment(s), sample);
        }
        return columns(t);
      },
      py::arg("scenario"), py::arg("sample") = 0,
      R"(The ZMP bounds of prediction steps j = 1..N at sample k on both axes, before and after the
formulation's restriction (the CSV of `tubempc sets`): x_restricted_upper_j = x_upper_j - h_{R_j}(a),
the support of the reachable set R_j of the error under the tube's W in the ZMP row a.
DegenerateSetError where the restriction is empty.)");

  py::class_<Scenario>(m, "LtiScenario", R"(An LTI scenario (Section 2; YAML, datasets/README.md): x+ = A x + B u + D w,
y = C x, the bounds Y and U, the disturbance box W, the LQR weights and the MPC's horizon.)")
      .def_readonly("name", &Scenario::name)
      .def_property_readonly("horizon", [](const Scenario& s) { return s.mpc.horizon; })
      .def_property_readonly("A", [](const Scenario& s) { return Eigen::MatrixXd(s.system.A()); })
      .def_property_readonly("B", [](const Scenario& s) { return Eigen::MatrixXd(s.system.B()); })
      .def_property_readonly("C", [](const Scenario& s) { return Eigen::MatrixXd(s.system.C()); })
      .def_property_readonly("D", [](const Scenario& s) { return Eigen::MatrixXd(s.system.D()); })
      .def_property_readonly("w_lower", [](const Scenario& s) { return Eigen::VectorXd(s.disturbance.lower()); })
      .def_property_readonly("w_upper", [](const Scenario& s) { return Eigen::VectorXd(s.disturbance.upper()); });
  m.def("load_lti_scenario", [](const std::filesystem::path& p) { return load_scenario(p); }, py::arg("path"));
  m.def("parse_lti_scenario", [](const std::string& text) { return parse_scenario(text); }, py::arg("text"));
  m.def(
      "lti_sets",
      [](const Scenario& s) {
        LtiSets r;
        {
          py::gil_scoped_release release;
          r = lti_sets(s);
        }
        py::dict d;
        d["output_lower"] = r.output.lower;
        d["output_upper"] = r.output.upper;
        d["input_lower"] = r.input.lower;
        d["input_upper"] = r.input.upper;
        d["table"] = columns(r.table());
        d["F"] = r.lqr.F;
        d["Phi"] = r.lqr.Phi;
        d["spectral_radius"] = r.lqr.spectral_radius;
        d["rinf"] = rinf_dict(r.rinf);
        d["output_limits"] = r.output_limits;
        d["input_limits"] = r.input_limits;
        return d;
      },
      py::arg("scenario"),
      R"(`tubempc sets` of an LTI scenario: the restricted bounds Y (-) C R_n and U (-) F R_n, n = 0..N
((N+1) x rows), with R_0 = {0}, R_{n+1} = Phi R_n (+) D W, Phi = A + B F; the RKKM outer
approximation F_inf of R_inf (s, alpha, epsilon, eta, centre and generators of the zonotope) and
the limits Y (-) C F_inf, U (-) F F_inf per row (lower > upper: empty).)");
  m.def(
      "minimal_rpi",
      [](const Eigen::MatrixXd& Phi, const Eigen::MatrixXd& D, const Eigen::VectorXd& w_lower, const Eigen::VectorXd& w_upper,
         double epsilon) {
        RinfOptions o;
        o.epsilon = epsilon;
        RinfApproximation F;
        {
          py::gil_scoped_release release;
          F = approximate_minimal_rpi(Phi, D, box_of(w_lower, w_upper), o);
        }
        return rinf_dict(F);
      },
      py::arg("Phi"), py::arg("D"), py::arg("w_lower"), py::arg("w_upper"), py::arg("epsilon") = 1e-6,
      R"(The epsilon outer approximation of R_inf for x+ = Phi x + D w, w in [w_lower, w_upper]
(Rakovic, Kerrigan, Kouramas, Mayne 2005): F(alpha, s) = c + (1 - alpha)^{-1} (+)_{n<s} Phi^n D W0,
with R_inf in F in R_inf (+) epsilon B_inf. NotSchurError when Phi is not Schur.)");
  m.def(
      "reachable_bounds",
      [](const Eigen::MatrixXd& Phi, const Eigen::MatrixXd& D, const Eigen::VectorXd& w_lower, const Eigen::VectorXd& w_upper,
         const Eigen::MatrixXd& M, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, int N) {
        RestrictedBounds b;
        {
          py::gil_scoped_release release;
          const ReachableSetSequence reach(Phi, D, box_of(w_lower, w_upper));
          b = restricted_bounds(reach, M, lower, upper, N);
        }
        return py::make_tuple(b.lower, b.upper);
      },
      py::arg("Phi"), py::arg("D"), py::arg("w_lower"), py::arg("w_upper"), py::arg("M"), py::arg("lower"), py::arg("upper"),
      py::arg("N"),
      R"((lower_n, upper_n), n = 0..N ((N+1) x rows): lower + h_{R_n}(-M_i'), upper - h_{R_n}(M_i'), with
R_0 = {0}, R_{n+1} = Phi R_n (+) D W (DESIGN §1, paper eqs. 10 and 25).)");
}

}  // namespace tubempc::python
