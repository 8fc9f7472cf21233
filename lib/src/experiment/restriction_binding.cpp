#include "tubempc/experiment/restriction_binding.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "tubempc/qp/dense_qp_solver.hpp"

namespace tubempc {

namespace {

constexpr double kTolerance = 1e-7;

double tolerance(double bound) { return kTolerance * std::max(1.0, std::abs(bound)); }

// Why P_r and P_n are not one QP with two sets of bounds ("" when they are).
std::string shape_difference(const QpProblem& r, const QpProblem& n) {
  if (r.num_variables() != n.num_variables()) return "the QPs have " + std::to_string(r.num_variables()) + " and " + std::to_string(n.num_variables()) + " variables";
  if (r.num_inequalities() != n.num_inequalities())
    return "the QPs have " + std::to_string(r.num_inequalities()) + " and " + std::to_string(n.num_inequalities()) + " inequality rows";
  if (!(r.A - n.A).isZero(1e-12 * std::max(1.0, r.A.cwiseAbs().maxCoeff()))) return "the QPs' inequality rows differ";
  return "";
}

bool restricted_row(const QpProblem& r, const QpProblem& n, Eigen::Index i) {
  return r.l(i) > n.l(i) + tolerance(n.l(i)) || r.u(i) < n.u(i) - tolerance(n.u(i));
}

}  // namespace

std::string RestrictionBinding::to_text() const {
  if (!not_comparable.empty()) return "not comparable: " + not_comparable;
  std::ostringstream os;
  os << "binds at " << binding << " of " << samples << " samples (x " << binding_axis[0] << ", y " << binding_axis[1]
     << "; a restricted row active at " << restricted_active << ", the nominal plan across the restricted bound at " << nominal_crosses;
  if (unsolved > 0) os << "; " << unsolved << " QPs not optimal, not counted";
  os << ")";
  return os.str();
}

RestrictionBinding restriction_binding(const GaitExperiment& restricted, const GaitExperiment& nominal, const GaitRunResult& run) {
  RestrictionBinding b;
  DenseQpSolver solver_r, solver_n;
  b.per_sample.assign(run.log.size(), 0);
  for (size_t k = 0; k < run.log.size(); ++k) {
    const GaitStepLog& L = run.log[k];
    bool binds = false, active = false, crosses = false;
    for (int a = 0; a < 2; ++a) {
      // A controller with state (an observer) is brought to sample k as in the run.
      const double previous = k > 0 ? run.log[k - 1].u[a] : 0.0;
      restricted.axis(a).observe(int(k), L.seen[a], previous);
      nominal.axis(a).observe(int(k), L.seen[a], previous);
      const QpProblem pr = restricted.axis(a).condensed_qp(int(k), L.seen[a]);
      const QpProblem pn = nominal.axis(a).condensed_qp(int(k), L.seen[a]);
      if (const std::string why = shape_difference(pr, pn); !why.empty()) {
        b.not_comparable = why + " at sample " + std::to_string(k);
        return b;
      }
      int rows = 0;
      for (Eigen::Index i = 0; i < pr.num_inequalities(); ++i) rows += restricted_row(pr, pn, i);
      if (k == 0 && a == 0) b.restricted_rows = rows;
      if (rows == 0) continue;
      solver_r.setup(pr);
      solver_n.setup(pn);
      const QpResult& zr = solver_r.solve();
      const QpResult& zn = solver_n.solve();
      if (zr.status != QpStatus::kOptimal || zn.status != QpStatus::kOptimal) {
        ++b.unsolved;
        continue;
      }
      const Eigen::VectorXd ar = pr.A * zr.x, an = pr.A * zn.x;
      bool row_active = false, row_crossed = false;
      for (Eigen::Index i = 0; i < pr.num_inequalities(); ++i) {
        if (!restricted_row(pr, pn, i)) continue;
        const double lo = pr.l(i), hi = pr.u(i);
        if ((std::isfinite(lo) && std::abs(ar(i) - lo) <= tolerance(lo)) || (std::isfinite(hi) && std::abs(ar(i) - hi) <= tolerance(hi)))
          row_active = true;
        if ((std::isfinite(lo) && an(i) < lo - tolerance(lo)) || (std::isfinite(hi) && an(i) > hi + tolerance(hi))) row_crossed = true;
      }
      active = active || row_active;
      crosses = crosses || row_crossed;
      if (row_crossed) b.per_sample[k] |= (unsigned char)(1u << (2 + a));
      if (row_active && row_crossed) {
        ++b.binding_axis[a];
        b.per_sample[k] |= (unsigned char)(1u << a);
        binds = true;
      }
    }
    ++b.samples;
    b.binding += binds;
    b.restricted_active += active;
    b.nominal_crosses += crosses;
  }
  return b;
}

}  // namespace tubempc
