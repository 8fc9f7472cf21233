#include "tubempc/qp/qp_problem.hpp"

#include <cmath>
#include <sstream>

#include "tubempc/common/errors.hpp"

namespace tubempc {

namespace {
bool fail(std::string* why, const std::string& s) {
  if (why) *why = s;
  return false;
}
std::string sz(const char* name, const Eigen::MatrixXd& m) {
  std::ostringstream os;
  os << name << " (" << m.rows() << "x" << m.cols() << ")";
  return os.str();
}
}  // namespace

bool QpProblem::IsValid(std::string* why) const {
  const Eigen::Index n = H.rows();
  if (H.cols() != n) return fail(why, sz("H", H) + " must be square");
  if (n == 0) return fail(why, "H (0x0): a QP needs at least one variable");
  if (f.size() != n) return fail(why, sz("f", f) + " must have " + std::to_string(n) + " rows");
  if (E.rows() > 0 && E.cols() != n) return fail(why, sz("E", E) + " must have " + std::to_string(n) + " columns");
  if (e.size() != E.rows()) return fail(why, sz("e", e) + " must have as many rows as " + sz("E", E));
  if (A.rows() > 0 && A.cols() != n) return fail(why, sz("A", A) + " must have " + std::to_string(n) + " columns");
  if (l.size() != A.rows() || u.size() != A.rows())
    return fail(why, sz("l", l) + " and " + sz("u", u) + " must have as many rows as " + sz("A", A));
  if (!H.allFinite()) return fail(why, "H has a non-finite entry");
  if (!f.allFinite()) return fail(why, "f has a non-finite entry");
  if (E.size() && !E.allFinite()) return fail(why, "E has a non-finite entry");
  if (e.size() && !e.allFinite()) return fail(why, "e has a non-finite entry");
  if (A.size() && !A.allFinite()) return fail(why, "A has a non-finite entry");
  for (Eigen::Index i = 0; i < l.size(); ++i) {
    if (std::isnan(l(i)) || std::isnan(u(i)) || l(i) == INFINITY || u(i) == -INFINITY) {
      std::ostringstream os;
      os << "row " << i << ": bounds l = " << l(i) << ", u = " << u(i) << " (NaN, or l = +inf, or u = -inf)";
      return fail(why, os.str());
    }
    if (l(i) > u(i)) {
      std::ostringstream os;
      os << "row " << i << ": inverted bounds l = " << l(i) << " > u = " << u(i);
      return fail(why, os.str());
    }
  }
  if ((H - H.transpose()).cwiseAbs().maxCoeff() > 1e-12 * std::max(1.0, H.cwiseAbs().maxCoeff()))
    return fail(why, "H is not symmetric");
  return true;
}

void QpProblem::Validate() const {
  std::string why;
  if (IsValid(&why)) return;
  if (why.find("must") != std::string::npos) throw DimensionError("QpProblem: " + why);
  throw InvalidValueError("QpProblem: " + why);
}

double QpProblem::objective(const Eigen::VectorXd& x) const { return 0.5 * x.dot(H * x) + f.dot(x); }

const char* to_string(QpStatus s) {
  switch (s) {
    case QpStatus::kNotRun: return "NOT_RUN";
    case QpStatus::kOptimal: return "OPTIMAL";
    case QpStatus::kInfeasible: return "INFEASIBLE";
    case QpStatus::kMaxIterations: return "MAX_ITERATIONS";
    case QpStatus::kNotConvex: return "NOT_CONVEX";
    case QpStatus::kInaccurate: return "INACCURATE";
    case QpStatus::kIllConditioned: return "ILL_CONDITIONED";
    case QpStatus::kUnbounded: return "UNBOUNDED";
    case QpStatus::kSingularHessian: return "SINGULAR_HESSIAN";
  }
  return "?";
}

std::string QpResult::BriefReport() const {
  std::ostringstream os;
  os << "QP " << to_string(status) << ": objective " << objective << ", " << iterations
     << " iterations, primal residual " << primal_residual << ", dual residual " << dual_residual
     << ", " << active_set.size() << " active, setup " << setup_time * 1e6 << " us, solve "
     << solve_time * 1e6 << " us";
  if (!message.empty()) os << " (" << message << ")";
  return os.str();
}

double KktResiduals::max() const { return std::max({primal, stationarity, dual_sign, complementarity}); }

KktResiduals kkt_residuals(const QpProblem& qp, const Eigen::VectorXd& x, const Eigen::VectorXd& y,
                           const Eigen::VectorXd& z) {
  KktResiduals r;
  Eigen::VectorXd g = qp.H * x + qp.f;
  if (qp.E.rows()) g += qp.E.transpose() * y;
  if (qp.A.rows()) g += qp.A.transpose() * z;
  const double gscale = std::max({1.0, qp.f.cwiseAbs().maxCoeff(), (qp.H * x).cwiseAbs().maxCoeff()});
  r.stationarity = g.cwiseAbs().maxCoeff() / gscale;
  for (Eigen::Index i = 0; i < qp.E.rows(); ++i) {
    r.primal = std::max(r.primal, std::abs(qp.E.row(i).dot(x) - qp.e(i)) / std::max(1.0, std::abs(qp.e(i))));
  }
  const double zscale = std::max(1.0, z.size() ? z.cwiseAbs().maxCoeff() : 0.0);
  for (Eigen::Index i = 0; i < qp.A.rows(); ++i) {
    const double ax = qp.A.row(i).dot(x);
    if (std::isfinite(qp.l(i))) r.primal = std::max(r.primal, (qp.l(i) - ax) / std::max(1.0, std::abs(qp.l(i))));
    if (std::isfinite(qp.u(i))) r.primal = std::max(r.primal, (ax - qp.u(i)) / std::max(1.0, std::abs(qp.u(i))));
    // z < 0 only at the lower bound, z > 0 only at the upper bound.
    if (z(i) < 0) {
      if (!std::isfinite(qp.l(i))) r.dual_sign = std::max(r.dual_sign, -z(i) / zscale);
      else r.complementarity = std::max(r.complementarity, -z(i) * (ax - qp.l(i)) / (zscale * std::max(1.0, std::abs(qp.l(i)))));
    } else if (z(i) > 0) {
      if (!std::isfinite(qp.u(i))) r.dual_sign = std::max(r.dual_sign, z(i) / zscale);
      else r.complementarity = std::max(r.complementarity, z(i) * (qp.u(i) - ax) / (zscale * std::max(1.0, std::abs(qp.u(i)))));
    }
  }
  r.primal = std::max(0.0, r.primal);
  return r;
}

}  // namespace tubempc
