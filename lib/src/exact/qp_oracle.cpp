#include "tubempc/exact/qp_oracle.hpp"

#include "tubempc/common/errors.hpp"

#include <CGAL/Gmpq.h>
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <vector>

#include "tubempc/io/files.hpp"

namespace tubempc {

namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();
}  // namespace

using ET = CGAL::Gmpq;

bool is_positive_semidefinite_exact(const Eigen::MatrixXd& H, std::string* why) {
  const Eigen::Index n = H.rows();
  std::vector<ET> M(size_t(n * n));
  auto at = [&](Eigen::Index i, Eigen::Index j) -> ET& { return M[size_t(i * n + j)]; };
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) at(i, j) = ET(H(i, j));
  std::vector<Eigen::Index> perm(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) perm[size_t(i)] = i;
  const ET zero(0);
  for (Eigen::Index k = 0; k < n; ++k) {
    // A negative diagonal of the Schur complement disproves PSD; otherwise pivot on a positive one.
    Eigen::Index p = -1;
    for (Eigen::Index i = k; i < n; ++i) {
      if (at(i, i) < zero) {
        if (why) {
          std::ostringstream os;
          os << "H is not positive semidefinite: pivot " << k << " (variable " << perm[size_t(i)]
             << ") of its exact LDL' factorisation is " << CGAL::to_double(at(i, i));
          *why = os.str();
        }
        return false;
      }
      if (p < 0 && at(i, i) > zero) p = i;
    }
    if (p < 0) {
      // All remaining diagonal entries are 0: PSD only if the remaining block is 0.
      for (Eigen::Index i = k; i < n; ++i)
        for (Eigen::Index j = k; j < n; ++j)
          if (at(i, j) != zero) {
            if (why) {
              std::ostringstream os;
              os << "H is not positive semidefinite: a zero diagonal entry (variable " << perm[size_t(i)]
                 << ") with a non-zero coupling in its exact LDL' factorisation";
              *why = os.str();
            }
            return false;
          }
      return true;
    }
    if (p != k) {
      for (Eigen::Index j = 0; j < n; ++j) std::swap(at(p, j), at(k, j));
      for (Eigen::Index i = 0; i < n; ++i) std::swap(at(i, p), at(i, k));
      std::swap(perm[size_t(p)], perm[size_t(k)]);
    }
    const ET pivot = at(k, k);
    for (Eigen::Index i = k + 1; i < n; ++i) {
      if (at(i, k) == zero) continue;
      const ET factor = at(i, k) / pivot;
      for (Eigen::Index j = k + 1; j < n; ++j) {
        if (at(k, j) != zero) at(i, j) -= factor * at(k, j);
      }
      at(i, k) = zero;
    }
    for (Eigen::Index j = k + 1; j < n; ++j) at(k, j) = zero;
  }
  return true;
}

double exact_qp_work(const QpProblem& qp) {
  double sides = double(qp.num_equalities());
  for (Eigen::Index k = 0; k < qp.num_inequalities(); ++k) {
    sides += std::isfinite(qp.l(k)) ? 1.0 : 0.0;
    sides += std::isfinite(qp.u(k)) ? 1.0 : 0.0;
  }
  return double(qp.num_variables()) * std::max(1.0, sides);
}

double exact_qp_predicted_seconds(double work) { return 7e-8 * work * work; }

ExactQpSolution solve_qp_exact(const QpProblem& qp, const ExactQpOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InvalidValueError("ExactQpOptions: " + why);
  qp.Validate();
  if (const double work = exact_qp_work(qp); work > options.max_work) {
    std::ostringstream os;
    os << "solve_qp_exact: " << qp.num_variables() << " variables x " << work / double(std::max<Eigen::Index>(1, qp.num_variables()))
       << " constraint rows = work " << work << " > ExactQpOptions::max_work = " << options.max_work
       << " (predicted about " << std::setprecision(2) << exact_qp_predicted_seconds(work)
       << " s of exact arithmetic); raise it (tubempc qp-solve --exact-max-work) to run it anyway";
    throw ResourceLimitError(os.str());
  }
  ExactQpSolution out;
  if (!is_positive_semidefinite_exact(qp.H, &out.message)) {
    out.status = QpStatus::kNotConvex;
    return out;
  }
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
  // An all-zero row reads 0 in [l, u]: decided here, with its margin, instead of by CGAL.
  auto zero_row_fails = [&](const char* name, Eigen::Index k, double lo, double hi) {
    auto tol = [&](double b) { return options.zero_row_tolerance * std::max(1.0, std::abs(b)); };
    const double margin = std::min(-lo, hi);  // < 0: 0 is outside [lo, hi]
    // An infinite side holds for 0 (and 0 * inf would make its tolerance NaN).
    const bool ok = (lo == -kInfinity || lo <= tol(lo)) && (hi == kInfinity || hi >= -tol(hi));
    if (ok) {
      ++out.dropped_zero_rows;
      return false;
    }
    std::ostringstream os;
    os << "row " << k << " of " << name << " is all zero and 0 is outside [" << format_double(lo) << ", "
       << format_double(hi) << "] (margin " << format_double(margin) << ")";
    out.message = os.str();
    out.status = QpStatus::kInfeasible;
    return true;
  };
  int row = 0;
  auto add_row = [&](const Eigen::RowVectorXd& a, double b, CGAL::Comparison_result rel) {
    for (int j = 0; j < n; ++j) {
      if (a(j) != 0.0) program.set_a(j, row, ET(a(j)));
    }
    program.set_b(row, ET(b));
    program.set_r(row, rel);
    ++row;
  };
  for (Eigen::Index k = 0; k < qp.num_equalities(); ++k) {
    if ((qp.E.row(k).array() == 0.0).all()) {
      if (zero_row_fails("E", k, qp.e(k), qp.e(k))) return out;
      continue;
    }
    add_row(qp.E.row(k), qp.e(k), CGAL::EQUAL);
  }
  for (Eigen::Index k = 0; k < qp.num_inequalities(); ++k) {
    if ((qp.A.row(k).array() == 0.0).all()) {
      if (zero_row_fails("A", k, qp.l(k), qp.u(k))) return out;
      continue;
    }
    if (std::isfinite(qp.l(k))) add_row(qp.A.row(k), qp.l(k), CGAL::LARGER);
    if (std::isfinite(qp.u(k))) add_row(qp.A.row(k), qp.u(k), CGAL::SMALLER);
  }
  const auto sol = CGAL::solve_quadratic_program(program, ET());
  if (sol.is_infeasible()) {
    out.status = QpStatus::kInfeasible;
    out.message = "CGAL: the constraints have no common point (exact)";
    return out;
  }
  if (sol.is_unbounded()) {
    out.status = QpStatus::kUnbounded;
    out.message = "CGAL: the objective is unbounded below (H is only semidefinite)";
    return out;
  }
  if (!sol.is_optimal()) {
    out.status = QpStatus::kNotConvex;
    out.message = "CGAL returned neither optimal, infeasible nor unbounded";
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
  if (out.dropped_zero_rows > 0) out.message = std::to_string(out.dropped_zero_rows) + " all-zero rows removed";
  return out;
}

}  // namespace tubempc
