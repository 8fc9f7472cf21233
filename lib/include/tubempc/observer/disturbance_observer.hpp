// A disturbance observer for one axis of the LIP with dynamic extension (DESIGN §9):
//   z = (x_c, xdot_c, x_z, d),   z+ = A_a z + B_a u + G r,   y = C_m z + v,
//   A_a = [A D; 0 a],  B_a = [B; 0],  G = e_4,   a = exp(-delta / tau_d)  (a = 1: tau_d infinite),
// the disturbance d a constant (a = 1) or a first-order decay with time constant tau_d
// (`decay_time`), driven by its rate r (d_{k+1} = a d_k + r_k), entering through the model's
// discrete D, and y the measured CoM position, CoM velocity (optional) and ZMP. The gain is
// the steady-state Kalman filter's, from the project's DARE on the dual pair (A_a', C_m'):
//   P = A_a P A_a' - A_a P C_m' (C_m P C_m' + V)^{-1} C_m P A_a' + Q,   K = P C_m' (C_m P C_m' + V)^{-1},
// Q = diag(q_c^2, q_v^2, q_z^2, sigma_r^2), V = diag of the measurement variances. One sample:
//   predict  z- = A_a z^_{k-1} + B_a u_{k-1},   correct  z^_k = z- + K (y_k - C_m z-).
// The error eps = z - z^ obeys eps_k = M eps_{k-1} + (I - K C_m) G r_{k-1} - K v_k, M = (I - K C_m) A_a.
// For |r| <= rbar and v = 0 its disturbance part is bounded, for every k, by
//   |d_k - d^_k| <= |e_4' M^k eps_0| + rbar sum_{n<k} |e_4' M^n (I - K C_m) G|
// and after the transient by ebar(rbar) = rbar sum_{n>=0} |e_4' M^n (I - K C_m) G|.
// The model is immutable; the observer's step uses fixed-size storage and does not allocate.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

namespace tubempc {

struct ObserverOptions {
  // Standard deviations of the Kalman design (not of any plant): the disturbance's rate per
  // sample in the units of w, the state's own process noise, and the measurement noise.
  double disturbance_rate_std = 0.05;
  double position_process_std = 1e-4, velocity_process_std = 1e-3, zmp_process_std = 1e-4;
  double position_std = 1e-3;  // m, the measured CoM position
  double velocity_std = 1e-2;  // m/s, the measured CoM velocity
  double zmp_std = 1e-3;       // m, the measured ZMP
  bool measure_velocity = true;
  // What the observer measures on a plant that gives both (the robot): false, the state the MPC
  // steps on (the plant's estimate, its ZMP the commanded one); true, the plant's measurement (the
  // measured CoM, CoM velocity and ZMP). On the LIP the two are the same. `observer.measure:
  // controller | plant`.
  bool measure_plant = false;
  double initial_estimate = 0.0;  // d^_0 in the units of w
  // The bound on |w_{k+1} - w_k| the derived tube W~ assumes (units of w per sample); negative:
  // none stated, the width of W is used (a disturbance that may jump across W in one sample).
  double rate_bound = -1.0;
  // tau_d [s]: the disturbance model's decay, d_{k+1} = exp(-delta / tau_d) d_k between the
  // observer's samples and over the compensated prediction (DESIGN §9's first-order option);
  // infinity (the default): the disturbance is held constant.
  double decay_time = std::numeric_limits<double>::infinity();
  bool IsValid(std::string* why) const;
};

class DisturbanceObserverModel {
 public:
  // A (3 x 3), B (3 x 1), D (3 x 1) the discrete LIP of one axis. Throws InvalidValueError for bad
  // options, NotStabilizableError when (A_a, C_m) is not detectable (D = 0), and
  // InvalidValueError when the error dynamics M are not Schur.
  DisturbanceObserverModel(const Eigen::Matrix3d& A, const Eigen::Vector3d& B, const Eigen::Vector3d& D,
                           double sample_time, const ObserverOptions& options);

  const Eigen::Matrix4d& A() const { return A_; }
  const Eigen::Vector4d& B() const { return B_; }
  Eigen::Vector3d D() const { return A_.block<3, 1>(0, 3); }
  // a = exp(-delta / tau_d): the disturbance's decay per sample (1: held).
  double decay() const { return A_(3, 3); }
  // a^i, i < horizon: the share of d^_k that the compensated prediction holds i samples ahead.
  std::vector<double> prediction_factors(int horizon) const;
  // Rows: x_c, (xdot_c,) x_z; columns: z.
  const Eigen::MatrixXd& C() const { return C_; }
  // The measured components of the state (x_c, xdot_c, x_z), C's rows in order.
  int measured_count() const { return measured_count_; }
  int measured_index(int row) const { return measured_[row]; }
  const Eigen::MatrixXd& gain() const { return K_; }      // 4 x m
  const Eigen::MatrixXd& covariance() const { return P_; }  // the prior's steady state
  const Eigen::Matrix4d& error_dynamics() const { return M_; }
  double spectral_radius() const { return rho_; }
  double sample_time() const { return dt_; }
  const ObserverOptions& options() const { return options_; }
  // ebar(rbar): the bound on |d - d^| after the transient for |r| <= rbar (the series summed to
  // its geometric tail bound).
  double steady_error_bound(double rate_bound) const { return rate_bound * rate_gain_; }
  // The time after which a constant disturbance's estimate error stays within `fraction` of the
  // initial error, starting from an exactly known state: the smallest k with
  // |(M^j)_{44}| <= fraction for all j >= k, times the sample time.
  double settling_time(double fraction = 0.05) const;

 private:
  Eigen::Matrix4d A_, M_;
  Eigen::Vector4d B_;
  Eigen::MatrixXd C_, K_, P_;
  double rho_ = 0.0, dt_ = 0.0, rate_gain_ = 0.0;
  int measured_[3] = {0, 1, 2};
  int measured_count_ = 3;
  ObserverOptions options_;
};

// The observer's workspace: one per axis and closed loop.
class DisturbanceObserver {
 public:
  explicit DisturbanceObserver(const DisturbanceObserverModel& model) : model_(&model) {}
  // z^_0 = (x, d0): the state as measured, the disturbance's initial estimate.
  void reset(const Eigen::Vector3d& x, double d0);
  // One sample: the input applied since the last call and the state measured now (only the
  // components C_m selects are read). Returns d^_k.
  double update(double previous_input, const Eigen::Vector3d& measured);
  double disturbance() const { return z_(3); }
  const Eigen::Vector4d& estimate() const { return z_; }

 private:
  const DisturbanceObserverModel* model_;
  Eigen::Vector4d z_ = Eigen::Vector4d::Zero(), prior_ = Eigen::Vector4d::Zero();
  Eigen::Vector3d innovation_ = Eigen::Vector3d::Zero();
};

// W~ identified from a log (DESIGN §9): the disturbance of each one-step residual,
// w_k = D'(x_{k+1} - A x_k - B u_k) / D'D, the observer run along the logged states and inputs,
// and the extremes of the held-estimate deviation w_{k+i} - a^i d^_k (a the model's decay) over
// i < horizon and the samples k >= skip (the observer's transient excluded: `skip` samples, the
// settling time by default).
struct HeldEstimateDeviation {
  double lower = 0.0, upper = 0.0;      // of w_{k+i} - a^i d^_k
  double w_lower = 0.0, w_upper = 0.0;  // of w_k itself (the uncompensated tube's W)
  int samples = 0, skipped = 0;         // residuals used, samples skipped at the start
};
// states[k] (k = 0..K-1) and inputs[k] (k = 0..K-2, the input applied between k and k+1). Throws
// InvalidValueError when there are fewer than skip + horizon + 1 states or the sizes disagree.
HeldEstimateDeviation held_estimate_deviation(const DisturbanceObserverModel& model, const std::vector<Eigen::Vector3d>& states,
                                              const std::vector<double>& inputs, int horizon, int skip = -1);

}  // namespace tubempc
