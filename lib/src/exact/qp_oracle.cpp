#include "tubempc/exact/qp_oracle.hpp"

#include <CGAL/Gmpq.h>
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>

#include <cmath>
#include <sstream>

namespace tubempc {

ExactQpSolution solve_qp_exact(const QpProblem& qp) {
  qp.Validate();
  using ET = CGAL::Gmpq;
  using Program = CGAL::Quadratic_program<ET>;
  const int n = static_cast<int>(qp.num_variables());
  Program program(CGAL::SMALLER, false, 0, false, 0);  // x free
  // CGAL minimises x'Dx + c'x and takes 2D: 2D = H for 1/2 x'Hx.
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j <= i; ++j) {
      if (qp.H(i, j) != 0.0) program.set_d(i, j, ET(qp.H(i, j)));
    }
    if (qp.f(i) != 0.0) program.set_c(i, ET(qp.f(i)));
  }
  int row = 0;
  auto add_row = [&](const Eigen::RowVectorXd& a, double b, CGAL::Comparison_result rel) {
    for (int j = 0; j < n; ++j) {
      if (a(j) != 0.0) program.set_a(j, row, ET(a(j)));
    }
    program.set_b(row, ET(b));
    program.set_r(row, rel);
    ++row;
  };
  for (Eigen::Index k = 0; k < qp.num_equalities(); ++k) add_row(qp.E.row(k), qp.e(k), CGAL::EQUAL);
  for (Eigen::Index k = 0; k < qp.num_inequalities(); ++k) {
    if (std::isfinite(qp.l(k))) add_row(qp.A.row(k), qp.l(k), CGAL::LARGER);
    if (std::isfinite(qp.u(k))) add_row(qp.A.row(k), qp.u(k), CGAL::SMALLER);
  }
  const auto sol = CGAL::solve_quadratic_program(program, ET());
  ExactQpSolution out;
  if (sol.is_infeasible()) {
    out.status = QpStatus::kInfeasible;
    return out;
  }
  // Strictly convex: never unbounded; report anything else as not convex (H not PD).
  if (!sol.is_optimal()) {
    out.status = QpStatus::kNotConvex;
    return out;
  }
  out.status = QpStatus::kOptimal;
  const auto obj = sol.objective_value();
  const ET value = obj.numerator() / obj.denominator();
  out.objective = value.to_double();
  std::ostringstream os;
  os << value;
  out.objective_exact = os.str();
  out.x.resize(n);
  int j = 0;
  for (auto it = sol.variable_values_begin(); it != sol.variable_values_end(); ++it, ++j) {
    out.x(j) = (it->numerator() / it->denominator()).to_double();
  }
  return out;
}

}  // namespace tubempc
