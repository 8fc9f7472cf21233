// Linear time-invariant systems  x+ = A x + B u + D w,  y = C x  (DESIGN §1), their exact
// zero-order-hold discretisation, and the linear inverted pendulum with dynamic extension (§3).
#pragma once

#include <Eigen/Core>

namespace tubempc {

enum class TimeDomain { kContinuous, kDiscrete };

// Immutable system description. Sizes: A n x n, B n x m, C q x n, D n x p.
class LtiSystem {
 public:
  // Throws DimensionError on mismatched sizes, InvalidValueError on NaN/Inf or a
  // non-positive sample time for a discrete system.
  LtiSystem(Eigen::MatrixXd A, Eigen::MatrixXd B, Eigen::MatrixXd C, Eigen::MatrixXd D,
            TimeDomain domain, double sample_time = 0.0);

  const Eigen::MatrixXd& A() const { return A_; }
  const Eigen::MatrixXd& B() const { return B_; }
  const Eigen::MatrixXd& C() const { return C_; }
  const Eigen::MatrixXd& D() const { return D_; }
  TimeDomain domain() const { return domain_; }
  // Sample time of a discrete system; 0 for a continuous one or when not meaningful.
  double sample_time() const { return sample_time_; }

  Eigen::Index state_dim() const { return A_.rows(); }
  Eigen::Index input_dim() const { return B_.cols(); }
  Eigen::Index output_dim() const { return C_.rows(); }
  Eigen::Index disturbance_dim() const { return D_.cols(); }

 private:
  Eigen::MatrixXd A_, B_, C_, D_;
  TimeDomain domain_;
  double sample_time_;
};

// Exact ZOH over dt: exp([[A B D];[0 0 0]] dt) = [[Ad Bd Dd];[0 I 0]], so that u and w are
// held constant over each sample. Throws InvalidValueError for dt <= 0 or a discrete input.
LtiSystem discretize_zoh(const LtiSystem& continuous, double dt);

// omega = sqrt(g / h_com); throws InvalidValueError unless g > 0 and h_com > 0.
double lip_omega(double gravity, double com_height);

// Continuous LIP with dynamic extension, state (x_c, xdot_c, x_z), input xdot_z, output the
// ZMP x_z; D is the given continuous-time disturbance input (3 x p).
LtiSystem lip_continuous(double omega, const Eigen::MatrixXd& D);

// The closed-form exact discretisation of DESIGN §3 (ch = cosh(omega dt), sh = sinh(omega dt)).
// `D_discrete` is used as is (a disturbance "in discrete domain", paper eq. 19).
LtiSystem lip_discrete_closed_form(double omega, double dt, const Eigen::MatrixXd& D_discrete);
// D_d = int_0^dt e^{A tau} dtau D for the LIP with omega (DESIGN §3), D continuous (3 x 1): the
// exact zero-order hold of a disturbance held over the sample.
Eigen::Vector3d discretize_lip_disturbance(double omega, double dt, const Eigen::Vector3d& D_continuous);

}  // namespace tubempc
