#include "tubempc/qp/random_qp.hpp"

#include "tubempc/common/errors.hpp"

#include <cmath>
#include <random>
#include <sstream>

namespace tubempc {

RandomQp random_qp(std::uint32_t seed, const RandomQpOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InvalidValueError("RandomQpOptions: " + why);
  // Refused before any allocation: the dense solver's limit (QpSettings::max_variables).
  if (o.max_variables > 1500)
    throw ResourceLimitError("RandomQpOptions: max_variables = " + std::to_string(o.max_variables) +
                             " is above 1500, the dense solver's limit (QpSettings::max_variables)");
  std::mt19937 rng(seed);
  auto uni = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  auto q64 = [&](double lo, double hi) { return std::round(uni(lo, hi) * 64.0) / 64.0; };
  auto coin = [&](double p) { return uni(0, 1) < p; };
  auto irange = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };

  RandomQp out;
  std::ostringstream desc;
  const int n = irange(o.min_variables, o.max_variables);
  QpProblem& qp = out.problem;
  if (coin(o.diagonal_H_probability)) {
    qp.H = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i) qp.H(i, i) = q64(0.1, 4.0) + 1.0 / 64;
    desc << "diagonal H; ";
  } else {
    Eigen::MatrixXd M(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) M(i, j) = q64(-1, 1);
    qp.H = M * M.transpose() + 0.25 * Eigen::MatrixXd::Identity(n, n);  // exact: sums of 1/4096
  }
  qp.f.resize(n);
  for (int i = 0; i < n; ++i) qp.f(i) = q64(-3, 3);
  Eigen::VectorXd x0(n);
  for (int i = 0; i < n; ++i) x0(i) = q64(-1, 1);

  const int me = o.allow_equalities ? irange(0, std::max(0, n / 2)) : 0;
  qp.E.resize(me, n);
  qp.e.resize(me);
  for (int k = 0; k < me; ++k) {
    for (int j = 0; j < n; ++j) qp.E(k, j) = q64(-1, 1);
    qp.e(k) = qp.E.row(k).dot(x0);  // exact: products of 1/64 grid values
  }
  if (o.allow_degenerate_rows && me >= 2 && coin(0.3)) {
    // Redundant equality: the sum of the first two (consistent).
    Eigen::MatrixXd E2(me + 1, n);
    Eigen::VectorXd e2(me + 1);
    E2 << qp.E, qp.E.row(0) + qp.E.row(1);
    e2 << qp.e, qp.e(0) + qp.e(1);
    qp.E = E2;
    qp.e = e2;
    desc << "redundant equality; ";
  }
  const int mi = irange(0, 3 * n);
  qp.A.resize(mi, n);
  qp.l.resize(mi);
  qp.u.resize(mi);
  for (int k = 0; k < mi; ++k) {
    for (int j = 0; j < n; ++j) qp.A(k, j) = q64(-1, 1);
    const double ax = qp.A.row(k).dot(x0);
    const int kind = irange(0, 3);
    const double below = q64(0, 0.5), above = q64(0, 0.5);
    qp.l(k) = kind == 2 ? -INFINITY : ax - below;
    qp.u(k) = kind == 1 ? INFINITY : ax + above;
  }
  if (o.allow_degenerate_rows && mi >= 2 && coin(0.4)) {
    qp.A.row(mi - 1) = qp.A.row(0);  // duplicate row, same bounds
    qp.l(mi - 1) = qp.l(0);
    qp.u(mi - 1) = qp.u(0);
    desc << "duplicate row; ";
  }
  if (o.allow_degenerate_rows && mi >= 3 && coin(0.4)) {
    qp.l(1) = qp.u(1) = qp.A.row(1).dot(x0);  // l = u row through x0
    desc << "l = u row; ";
  }
  if (mi >= 3 && coin(o.infeasible_probability)) {
    // Row mi-2 parallel to row 0 (scaled by 2) but with bounds beyond row 0's upper bound.
    const double u0 = std::isfinite(qp.u(0)) ? qp.u(0) : qp.A.row(0).dot(x0) + 0.5;
    qp.A.row(mi - 2) = 2.0 * qp.A.row(0);
    qp.u(0) = u0;
    qp.l(mi - 2) = 2.0 * u0 + 0.25;
    qp.u(mi - 2) = INFINITY;
    out.constructed_infeasible = qp.A.row(0).squaredNorm() > 0;
    desc << "planted infeasibility; ";
  }
  desc << "n=" << n << " me=" << qp.E.rows() << " mi=" << mi;
  out.description = desc.str();
  return out;
}

}  // namespace tubempc
