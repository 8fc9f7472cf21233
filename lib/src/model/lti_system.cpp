#include "tubempc/model/lti_system.hpp"

#include <cmath>
#include <sstream>
#include <unsupported/Eigen/MatrixFunctions>

#include "tubempc/common/checks.hpp"

namespace tubempc {

LtiSystem::LtiSystem(Eigen::MatrixXd A, Eigen::MatrixXd B, Eigen::MatrixXd C,
                     Eigen::MatrixXd D, TimeDomain domain, double sample_time)
    : A_(std::move(A)), B_(std::move(B)), C_(std::move(C)), D_(std::move(D)),
      domain_(domain), sample_time_(sample_time) {
  require_square("A", A_);
  const Eigen::Index n = A_.rows();
  if (n == 0) throw DimensionError("A (0x0): a system needs at least one state");
  require_size("B", B_, n, -1);
  require_size("C", C_, -1, n);
  require_size("D", D_, n, -1);
  require_finite("A", A_);
  require_finite("B", B_);
  require_finite("C", C_);
  require_finite("D", D_);
  if (domain_ == TimeDomain::kDiscrete && !(sample_time_ >= 0.0 && std::isfinite(sample_time_))) {
    std::ostringstream os;
    os << "sample_time = " << sample_time_ << " must be finite and >= 0";
    throw InvalidValueError(os.str());
  }
}

LtiSystem discretize_zoh(const LtiSystem& sys, double dt) {
  if (sys.domain() != TimeDomain::kContinuous) {
    throw InvalidValueError("discretize_zoh: the system is already discrete");
  }
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    std::ostringstream os;
    os << "discretize_zoh: dt = " << dt << " must be finite and > 0";
    throw InvalidValueError(os.str());
  }
  const Eigen::Index n = sys.state_dim(), m = sys.input_dim(), p = sys.disturbance_dim();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + m + p, n + m + p);
  M.topLeftCorner(n, n) = sys.A();
  M.block(0, n, n, m) = sys.B();
  M.block(0, n + m, n, p) = sys.D();
  const Eigen::MatrixXd E = (M * dt).exp();
  return LtiSystem(E.topLeftCorner(n, n), E.block(0, n, n, m), sys.C(),
                   E.block(0, n + m, n, p), TimeDomain::kDiscrete, dt);
}

double lip_omega(double gravity, double com_height) {
  if (!(gravity > 0.0) || !(com_height > 0.0) || !std::isfinite(gravity) ||
      !std::isfinite(com_height)) {
    std::ostringstream os;
    os << "lip_omega: gravity = " << gravity << " and com_height = " << com_height
       << " must both be finite and > 0";
    throw InvalidValueError(os.str());
  }
  return std::sqrt(gravity / com_height);
}

namespace {
void require_omega(double omega) {
  if (!(omega > 0.0) || !std::isfinite(omega)) {
    std::ostringstream os;
    os << "omega = " << omega << " must be finite and > 0";
    throw InvalidValueError(os.str());
  }
}
}  // namespace

LtiSystem lip_continuous(double omega, const Eigen::MatrixXd& D) {
  require_omega(omega);
  Eigen::Matrix3d A;
  A << 0, 1, 0, omega * omega, 0, -omega * omega, 0, 0, 0;
  Eigen::MatrixXd B = Eigen::Vector3d(0, 0, 1);
  Eigen::MatrixXd C = Eigen::RowVector3d(0, 0, 1);
  return LtiSystem(A, B, C, D, TimeDomain::kContinuous);
}

LtiSystem lip_discrete_closed_form(double omega, double dt, const Eigen::MatrixXd& D_discrete) {
  require_omega(omega);
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    std::ostringstream os;
    os << "dt = " << dt << " must be finite and > 0";
    throw InvalidValueError(os.str());
  }
  const double ch = std::cosh(omega * dt), sh = std::sinh(omega * dt);
  Eigen::Matrix3d A;
  A << ch, sh / omega, 1 - ch, omega * sh, ch, -omega * sh, 0, 0, 1;
  Eigen::MatrixXd B = Eigen::Vector3d(dt - sh / omega, 1 - ch, dt);
  Eigen::MatrixXd C = Eigen::RowVector3d(0, 0, 1);
  return LtiSystem(A, B, C, D_discrete, TimeDomain::kDiscrete, dt);
}

Eigen::Vector3d discretize_lip_disturbance(double omega, double dt, const Eigen::Vector3d& D) {
  // The exact ZOH of the continuous LIP with w held over the sample (DESIGN §3).
  return discretize_zoh(lip_continuous(omega, Eigen::MatrixXd(D)), dt).D().col(0);
}

}  // namespace tubempc
