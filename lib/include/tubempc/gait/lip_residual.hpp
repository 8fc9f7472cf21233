// The disturbance the LIP sees in a closed loop's log: the one-step residual of the logged
// (measured) state against the exact discrete LIP with ZMP-velocity input,
//   r_k = x_{k+1} - (A x_k + B u_k),  x = (x_c, xdot_c, x_z),  A, B of (omega, delta),
// per axis. On the LIP plant r_k = D w_k exactly; on the robot it is what eqs. 17-19 model
// (the swing leg, the upper body, the servo's tracking error, the CoM height's error). The
// velocity residual divided by delta is a push in m/s^2 (eq. 17's w, continuous time).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "tubempc/gait/gait_loop.hpp"
#include "tubempc/gait/plane_plan.hpp"
#include "tubempc/io/files.hpp"

namespace tubempc {

struct LipResidualStats {
  int samples = 0;
  // Per component (x_c, xdot_c, x_z): the largest |r|, its 99th and 90th percentile and median.
  Eigen::Vector3d max_abs = Eigen::Vector3d::Zero(), p99 = Eigen::Vector3d::Zero(), p90 = Eigen::Vector3d::Zero(),
                  median = Eigen::Vector3d::Zero();
  Eigen::Vector3d lower = Eigen::Vector3d::Zero(), upper = Eigen::Vector3d::Zero();  // min and max of r
};

struct LipResiduals {
  std::vector<Eigen::Vector3d> r[2];  // per axis, samples 0 .. steps - 2
  LipResidualStats stats[2];
  double omega = 0.0, delta = 0.0;
  CsvTable to_csv() const;   // k, t, r_c, r_v, r_z per axis
  std::string to_json() const;
};

// Throws InvalidValueError for omega <= 0 or delta <= 0.
LipResiduals lip_residuals(const GaitRunResult& run, double omega, double delta);

// The statistics of the residuals per gait phase of the plan's state machine: r_k belongs to the
// phase at t_k = k delta; stats[0] double support (the initial and final ones included), stats[1]
// single support, each per axis.
struct LipResidualPhases {
  LipResidualStats stats[2][2];  // [phase: 0 double, 1 single][axis]
  std::string to_json() const;
};
LipResidualPhases lip_residuals_by_phase(const LipResiduals& residuals, const PlanePlan& plan);

}  // namespace tubempc
