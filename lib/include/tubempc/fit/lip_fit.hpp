// Identification of the LIP from a walking log (DESIGN §6) by nonlinear least squares on the
// exact discrete model (Ceres, in lib/src/fit/lip_fit.cpp only), per interval of the log with
// the ZMP linear between samples (the dynamic extension's zero-order hold on u = xdot_z):
//  - velocity logged: one-step prediction of (x_c, xdot_c) from the logged state;
//  - position only: multiple shooting over windows (each window's initial CoM position and
//    velocity are parameters), never finite differences.
// Parameters: omega and, per axis, a ZMP offset (the force sensors' bias). Two passes, each on
// residuals normalised by their robust scale (1.4826 MAD, first at the starting point, then at
// the first pass's solution) with the robust loss (Cauchy at 2.385 or Huber at 1.345 scales, the
// 95 %-efficiency constants). The interval comes from ceres::Covariance on the normalised
// problem (normal approximation). Its level is higher than `confidence` states: the covariance
// assumes independent residuals, while the one-step residuals are differenced measurement noise
// (lag-1 correlation -0.5), so sigma overstates the estimate's spread over seeded logs by 5.0x
// with velocity logged and 2.3x without (test_fit: TheOmegaSigmaOverstatesTheSpreadByTheStatedFactor;
// the stated 95 % interval covers ~100 %). The estimate is biased low by errors in the
// regressors, -0.06 % of omega at 0.5 mm position noise and -0.9 % at 2 mm. This header is Ceres-free.
//
// The push bound: a ZMP offset b and a constant push w on xdot_c are one and the same in the
// LIP, xddot = omega^2 (x - (z - b)) = omega^2 (x - z) + omega^2 b, so one log cannot tell them
// apart; every push estimate therefore includes omega^2 b (the fragment's bound covers a steady
// push and a sensor bias alike). The push over a window of L intervals is estimated from the
// window's start state (velocity logged) or with the start velocity fitted too (position only,
// L >= 2). A window averages the push over its length, so a push that changes faster than the
// window is seen smaller, while measurement noise enters in proportion to 1 / L (velocity) or
// 1 / L^2 (position). The fragment's default is therefore the safe one, the shortest window
// (1 interval with velocity, 2 without), which covers any push the log can show, noise
// included; a longer push_window trades that for a tighter bound valid for pushes steady over
// the window (BriefReport lists the bound at every length). Without velocity, a push that flips
// sign every sample is invisible at every length (a finding of the coverage test).
//
// A fit is REFUSED, and no fragment should be written, when the logged velocity disagrees with
// the logged positions (the slope s of (x_{k+1} - x_k) / dt against the mean logged velocity is
// not 1 +- max_velocity_slope_error: velocity in other units, swapped columns), omega sits on its search bound, the
// CoM height or its interval leaves [min_com_height, max_com_height], the interval is wider than
// +-max_omega_relative_error, or the one-step residuals are one systematic misfit (lag-1
// correlation above max_residual_correlation: swapped columns, wrong units).
//
// omega given (known_omega > 0, `fit --omega`): omega is held at that value (the robot's own
// sqrt(g / h*) where its description is trusted), and the fit identifies only the ZMP offsets and
// the push bounds (and W~). Its interval is that one value (relative error 0). The rules that
// judge an omega estimate (its search bound, its interval, the lag-1 rule: a slow misfit biases
// omega-hat) do not apply and are not checked; the lag-1 correlation is still reported
// (residual_lag1), and a high one says the bound covers a slow part the LIP does not explain,
// which is exactly what an observer can take out (DESIGN §9). The velocity-slope rule still
// refuses (it checks the log's units, not omega).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "tubempc/fit/gait_log.hpp"

namespace tubempc {

struct LipFitOptions {
  enum class Loss { kNone, kHuber, kCauchy };
  double gravity = 9.81;
  double confidence = 0.95;          // of the omega interval (normal approximation)
  Loss loss = Loss::kCauchy;         // Cauchy: outliers in the logged states are leverage points
  int window = 25;                   // multiple-shooting window (samples)
  double initial_com_height = 0.8;   // the search starts at omega = sqrt(g / this)
  bool fit_offsets = true;           // a ZMP offset per axis
  double residual_quantile = 0.99;   // the high quantile reported beside the maximum
  int max_iterations = 100;
  int push_window = 0;               // intervals per push estimate in the fragment; 0: the shortest (1 or 2)
  double min_com_height = 0.1, max_com_height = 5.0;  // m, the physical range of a result
  double max_omega_relative_error = 0.5;
  double max_residual_correlation = 0.9;
  double max_velocity_slope_error = 0.1;  // the velocity-consistency check (velocity logged)
  double known_omega = 0.0;          // 1/s; > 0: omega given, not fitted (the header's last paragraph)
  bool IsValid(std::string* why) const;
};

struct LipFitResult {
  enum class Status { kNotRun, kConverged, kNoConvergence, kFailed, kRefused };
  Status status = Status::kNotRun;
  std::string method;
  bool omega_given = false;  // LipFitOptions::known_omega: omega held, not fitted
  double omega = 0.0, omega_sigma = 0.0, omega_lower = 0.0, omega_upper = 0.0;
  double com_height = 0.0, com_height_lower = 0.0, com_height_upper = 0.0;
  double confidence = 0.0;
  double omega_relative_error = 0.0;         // (omega_upper - omega_lower) / (2 omega)
  Eigen::Vector2d zmp_offset = Eigen::Vector2d::Zero();
  // Residuals of the fitted model per axis (position residuals in m; with velocity also m/s),
  // and the equivalent continuous disturbance on xdot_c (D = [0; 1; 0], DESIGN §5) that would
  // explain them: residual / the matching entry of D_d = int_0^dt e^{A tau} dtau D.
  Eigen::Vector2d residual_max = Eigen::Vector2d::Zero(), residual_quantile = Eigen::Vector2d::Zero();
  // The bound in the fragment: windows of push_window intervals, offsets included.
  Eigen::Vector2d w_max = Eigen::Vector2d::Zero(), w_quantile = Eigen::Vector2d::Zero();
  int push_window = 0;
  Eigen::Vector2d offset_push = Eigen::Vector2d::Zero();  // omega^2 b per axis
  struct PushEstimate {
    int intervals = 0, windows = 0;
    Eigen::Vector2d max = Eigen::Vector2d::Zero(), quantile = Eigen::Vector2d::Zero();
  };
  std::vector<PushEstimate> push_estimates;  // by window length (1 or 2, 4, 8, ..., window - 1)
  double residual_lag1 = 0.0;
  Eigen::Vector2d velocity_slope = Eigen::Vector2d::Ones();  // s of (x_{k+1} - x_k) / dt = s v-bar
  double residual_scale = 0.0;  // the robust scale of the first pass (the normalisation)
  int residuals = 0, iterations = 0, gaps = 0;
  double seconds = 0.0;
  std::string ceres_report;     // Ceres' BriefReport of the final pass
  std::string message;          // why the status is not kConverged
  // `fit --deviation` (DESIGN §9): W~, the extremes of the held-estimate deviation per axis, for
  // the compensated formulations' tube (tube.deviation in the fragment), beside the extremes of
  // the residual disturbance w itself from the same residuals; horizon 0: not computed.
  int deviation_horizon = 0;
  Eigen::Vector2d deviation_lower = Eigen::Vector2d::Zero(), deviation_upper = Eigen::Vector2d::Zero();
  Eigen::Vector2d residual_w_lower = Eigen::Vector2d::Zero(), residual_w_upper = Eigen::Vector2d::Zero();
  std::string BriefReport() const;
  // The fragment a gait scenario includes (`include: bounds.yaml`): model.com_height, the omega
  // interval as tube.omega_error, and the disturbance bound (the maximum) per axis.
  std::string to_yaml(const std::string& source) const;
};

LipFitResult fit_lip(const GaitLog& log, const LipFitOptions& options = {});

// Two-sided standard-normal quantile z with P(|Z| <= z) = confidence.
double normal_two_sided_quantile(double confidence);

}  // namespace tubempc
