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
// problem (normal approximation). This header is Ceres-free.
#pragma once

#include <Eigen/Core>
#include <string>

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
  bool IsValid(std::string* why) const;
};

struct LipFitResult {
  enum class Status { kNotRun, kConverged, kNoConvergence, kFailed };
  Status status = Status::kNotRun;
  std::string method;
  double omega = 0.0, omega_sigma = 0.0, omega_lower = 0.0, omega_upper = 0.0;
  double com_height = 0.0, com_height_lower = 0.0, com_height_upper = 0.0;
  double confidence = 0.0;
  double omega_relative_error = 0.0;         // (omega_upper - omega_lower) / (2 omega)
  Eigen::Vector2d zmp_offset = Eigen::Vector2d::Zero();
  // Residuals of the fitted model per axis (position residuals in m; with velocity also m/s),
  // and the equivalent continuous disturbance on xdot_c (D = [0; 1; 0], DESIGN §5) that would
  // explain them: residual / the matching entry of D_d = int_0^dt e^{A tau} dtau D.
  Eigen::Vector2d residual_max = Eigen::Vector2d::Zero(), residual_quantile = Eigen::Vector2d::Zero();
  Eigen::Vector2d w_max = Eigen::Vector2d::Zero(), w_quantile = Eigen::Vector2d::Zero();
  double residual_scale = 0.0;  // the robust scale of the first pass (the normalisation)
  int residuals = 0, iterations = 0, gaps = 0;
  double seconds = 0.0;
  std::string ceres_report;     // Ceres' BriefReport of the final pass
  std::string message;          // why the status is not kConverged
  std::string BriefReport() const;
  // The fragment a gait scenario includes (`include: bounds.yaml`): model.com_height, the omega
  // interval as tube.omega_error, and the disturbance bound (the maximum) per axis.
  std::string to_yaml(const std::string& source) const;
};

LipFitResult fit_lip(const GaitLog& log, const LipFitOptions& options = {});

// Two-sided standard-normal quantile z with P(|Z| <= z) = confidence.
double normal_two_sided_quantile(double confidence);

}  // namespace tubempc
