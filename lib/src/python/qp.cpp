// QPs from Python: a problem from arrays or the exchange JSON, the seeded generator, and a solve by
// each solver with its status, multipliers and KKT residuals.
#include <limits>
#include <optional>

#include "bindings.hpp"
#include "tubempc/exact/qp_oracle.hpp"
#include "tubempc/io/qp_json.hpp"
#include "tubempc/qp/dense_qp_solver.hpp"
#include "tubempc/qp/proximal_qp_solver.hpp"
#include "tubempc/qp/random_qp.hpp"
#include "tubempc/qp/tridiagonal_qp.hpp"

namespace tubempc::python {

namespace {

KktResiduals not_computed() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return KktResiduals{nan, nan, nan, nan};
}

// What every solver answers, in one shape.
struct QpSolution {
  std::string solver;
  QpStatus status = QpStatus::kNotRun;
  Eigen::VectorXd x, y, z;  // primal, equality multipliers, inequality multipliers
  Eigen::VectorXd unbounded_direction;  // UNBOUNDED (dense): the certified ray
  double objective = 0.0;
  std::string objective_exact;  // the exact oracle only: "p/q"
  int iterations = 0;
  double primal_residual = 0.0, dual_residual = 0.0;
  KktResiduals kkt = not_computed();  // recomputed from (x, y, z) for every solver (the oracle: from x alone)
  double solve_time = 0.0;
  std::string message;
};

// The fields every active-set result reports under the same names (QpResult, TridiagonalQpResult).
template <typename Result>
QpSolution reported(const char* solver, const Result& r) {
  QpSolution out;
  out.solver = solver;
  out.status = r.status;
  out.objective = r.objective;
  out.iterations = r.iterations;
  out.primal_residual = r.primal_residual;
  out.dual_residual = r.dual_residual;
  out.solve_time = r.solve_time;
  out.message = r.message;
  return out;
}

Eigen::MatrixXd rows_or_empty(const std::optional<Eigen::MatrixXd>& M, Eigen::Index n) {
  return M ? *M : Eigen::MatrixXd(0, n);
}

QpSolution solve_dense(const QpProblem& qp) {
  const QpResult r = solve_dense_qp(qp);
  QpSolution out = reported("dense", r);
  out.x = r.x;
  out.y = r.y_equality;
  out.z = r.z_inequality;
  out.unbounded_direction = r.unbounded_direction;
  if (r.x.size() == qp.num_variables() && r.y_equality.size() == qp.num_equalities() && r.z_inequality.size() == qp.num_inequalities())
    out.kkt = kkt_residuals(qp, r.x, r.y_equality, r.z_inequality);
  return out;
}

QpSolution solve_exact(const QpProblem& qp, double max_work) {
  ExactQpOptions o;
  o.max_work = max_work;
  const ExactQpSolution r = solve_qp_exact(qp, o);
  QpSolution out;
  out.solver = "exact";
  out.status = r.status;
  out.x = r.x;
  out.objective = r.objective;
  out.objective_exact = r.objective_exact;
  out.message = r.message;
  if (r.status == QpStatus::kOptimal) {
    // The oracle reports no multipliers: the primal residual only.
    out.kkt = kkt_residuals(qp, r.x, Eigen::VectorXd::Zero(qp.num_equalities()), Eigen::VectorXd::Zero(qp.num_inequalities()));
    out.primal_residual = out.kkt.primal;
    out.kkt.stationarity = out.kkt.dual_sign = out.kkt.complementarity = std::numeric_limits<double>::quiet_NaN();
  }
  return out;
}

QpSolution solve_tridiagonal(const TridiagonalQp& qp) {
  TridiagonalQpSolver s;
  const TridiagonalQpResult& r = s.solve(qp);
  QpSolution out = reported("tridiagonal", r);
  out.x = r.z;
  if (r.status == QpStatus::kOptimal) {
    // As the dense form sees it: equality row a (if any) with multiplier mu, then z's bounds as rows.
    const QpProblem dense = qp.to_dense();
    out.y = qp.has_equality ? Eigen::VectorXd::Constant(1, r.equality_multiplier) : Eigen::VectorXd(0);
    out.z = r.bound_multipliers;
    if (out.y.size() == dense.num_equalities() && out.z.size() == dense.num_inequalities()) out.kkt = kkt_residuals(dense, out.x, out.y, out.z);
  }
  return out;
}

}  // namespace

void bind_qp(py::module_& m) {
  py::class_<QpProblem>(m, "QpProblem", R"(A strictly convex QP
  min 1/2 x'Hx + f'x   s.t.   E x = e,   l <= A x <= u   (rows may be one-sided: +-inf).)")
      .def(py::init([](const Eigen::MatrixXd& H, const Eigen::VectorXd& f, std::optional<Eigen::MatrixXd> E, std::optional<Eigen::VectorXd> e,
                       std::optional<Eigen::MatrixXd> A, std::optional<Eigen::VectorXd> l, std::optional<Eigen::VectorXd> u) {
             QpProblem qp;
             qp.H = H;
             qp.f = f;
             qp.E = rows_or_empty(E, H.cols());
             qp.e = e ? *e : Eigen::VectorXd(0);
             qp.A = rows_or_empty(A, H.cols());
             qp.l = l ? *l : Eigen::VectorXd::Constant(qp.A.rows(), -std::numeric_limits<double>::infinity());
             qp.u = u ? *u : Eigen::VectorXd::Constant(qp.A.rows(), std::numeric_limits<double>::infinity());
             qp.Validate();
             return qp;
           }),
           py::arg("H"), py::arg("f"), py::arg("E") = py::none(), py::arg("e") = py::none(), py::arg("A") = py::none(),
           py::arg("l") = py::none(), py::arg("u") = py::none(),
           "DimensionError / InvalidValueError for sizes that do not fit, NaN, l > u or H not symmetric.")
      .def_readonly("H", &QpProblem::H)
      .def_readonly("f", &QpProblem::f)
      .def_readonly("E", &QpProblem::E)
      .def_readonly("e", &QpProblem::e)
      .def_readonly("A", &QpProblem::A)
      .def_readonly("l", &QpProblem::l)
      .def_readonly("u", &QpProblem::u)
      .def_property_readonly("num_variables", &QpProblem::num_variables)
      .def("objective", &QpProblem::objective, py::arg("x"))
      .def("to_json", &qp_to_json, "The exchange format (`tubempc qp-solve`, `run --dump-qp`).");
  m.def("qp_from_json", &qp_from_json, py::arg("text"), "A QP from the exchange JSON; ScenarioError names the field.");
  m.def(
      "random_qp",
      [](std::uint32_t seed, int min_variables, int max_variables, double infeasible_probability) {
        RandomQpOptions o;
        o.min_variables = min_variables;
        o.max_variables = max_variables;
        o.infeasible_probability = infeasible_probability;
        std::string why;
        if (!o.IsValid(&why)) throw InvalidValueError("random_qp: " + why);
        const RandomQp r = random_qp(seed, o);
        return py::make_tuple(r.problem, r.constructed_infeasible, r.description);
      },
      py::arg("seed"), py::arg("min_variables") = 1, py::arg("max_variables") = 10, py::arg("infeasible_probability") = 0.15,
      "A seeded random QP (a pure function of the arguments): (problem, constructed_infeasible, description).");

  py::class_<TridiagonalQp>(m, "TridiagonalQp", R"(The structured QP of the gait's LQR tube:
  min 1/2 z'Hz + f'z  s.t.  a'z = b (optional),  lower <= z <= upper,  H tridiagonal.)")
      .def(py::init([](const Eigen::VectorXd& diagonal, const Eigen::VectorXd& off_diagonal, const Eigen::VectorXd& f,
                       const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, std::optional<Eigen::VectorXd> a, double b) {
             TridiagonalQp q;
             q.diagonal = diagonal;
             q.off_diagonal = off_diagonal;
             q.f = f;
             q.lower = lower;
             q.upper = upper;
             q.has_equality = a.has_value();
             if (a) q.equality_row = *a;
             q.equality_rhs = b;
             std::string why;
             if (!q.IsValid(&why)) throw InvalidValueError("TridiagonalQp: " + why);
             return q;
           }),
           py::arg("diagonal"), py::arg("off_diagonal"), py::arg("f"), py::arg("lower"), py::arg("upper"), py::arg("a") = py::none(),
           py::arg("b") = 0.0)
      .def("to_dense", &TridiagonalQp::to_dense, "The same problem as a QpProblem (for the dense solver and the oracle).");

  py::class_<QpSolution>(m, "QpSolution", R"(A solver's answer: status (OPTIMAL only after the KKT conditions
Hx + f + E'y + A'z = 0, primal feasibility, sign and complementarity of z were checked), x, the
multipliers y (equalities) and z (rows: < 0 at the lower, > 0 at the upper bound), the residuals
and the KKT residuals recomputed here from (x, y, z).)")
      .def_readonly("solver", &QpSolution::solver)
      .def_property_readonly("status", [](const QpSolution& s) { return std::string(to_string(s.status)); })
      .def_readonly("x", &QpSolution::x)
      .def_readonly("y", &QpSolution::y)
      .def_readonly("z", &QpSolution::z)
      .def_readonly("objective", &QpSolution::objective)
      .def_readonly("objective_exact", &QpSolution::objective_exact)
      .def_readonly("iterations", &QpSolution::iterations)
      .def_readonly("primal_residual", &QpSolution::primal_residual)
      .def_readonly("dual_residual", &QpSolution::dual_residual)
      .def_property_readonly("kkt",
                             [](const QpSolution& s) {
                               py::dict d;
                               d["primal"] = s.kkt.primal;
                               d["stationarity"] = s.kkt.stationarity;
                               d["dual_sign"] = s.kkt.dual_sign;
                               d["complementarity"] = s.kkt.complementarity;
                               return d;
                             })
      .def_readonly("solve_time", &QpSolution::solve_time, "[s]")
      .def_readonly("message", &QpSolution::message)
      .def_readonly("unbounded_direction", &QpSolution::unbounded_direction)
      .def("__repr__", [](const QpSolution& s) { return "<tubempc.QpSolution " + s.solver + ": " + to_string(s.status) + ">"; });

  m.def("qp_solvers", []() { return std::vector<std::string>{"dense", "exact", "tridiagonal"}; },
        "The solvers solve_qp takes: dense (active set, any QpProblem), exact (CGAL rationals), tridiagonal (TridiagonalQp).");
  m.def(
      "solve_qp",
      [](const QpProblem& qp, const std::string& solver, double max_work) {
        py::gil_scoped_release release;
        if (solver == "dense") return solve_dense(qp);
        if (solver == "exact") return solve_exact(qp, max_work);
        throw InvalidValueError("solver: '" + solver + "' is not one of dense, exact (a TridiagonalQp also takes tridiagonal)");
      },
      py::arg("problem"), py::arg("solver") = "dense", py::arg("max_work") = 30000.0,
      "Solves the QP; an infeasible QP is a status (INFEASIBLE), not an exception. max_work: the exact oracle's budget.");
  m.def(
      "solve_qp",
      [](const TridiagonalQp& qp, const std::string& solver, double max_work) {
        py::gil_scoped_release release;
        if (solver == "tridiagonal") return solve_tridiagonal(qp);
        if (solver == "dense") return solve_dense(qp.to_dense());
        if (solver == "exact") return solve_exact(qp.to_dense(), max_work);
        throw InvalidValueError("solver: '" + solver + "' is not one of tridiagonal, dense, exact");
      },
      py::arg("problem"), py::arg("solver") = "tridiagonal", py::arg("max_work") = 30000.0);
}

}  // namespace tubempc::python
