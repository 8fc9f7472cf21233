// A plant the gait closed loop runs (gait/gait_loop.hpp, run_gait_loop), one interface for the
// LIP (gait/lip_walking_plant.hpp) and the multibody robot (robot/humanoid_gait.hpp). The loop,
// written once, does per sample k:
//   plant.measure(k)            the measured state x_a = (c, cdot, p) per axis (logged, judged), the
//                               state the controllers step on (the plant's estimate), the ZMP's
//                               margin to the TRUE support polygon, the plant's own fall verdict,
//                               or that the simulation diverged (the loop stops before logging k);
//   u_a = controller_a.step(k, seen_a),  w_a = plant.disturbance(k, a, x_a, u_a)  (0: none drawn);
//   the judgement: DCM error |x_u - x_u,ref| with the plant's omega*, the polygon margin, the
//   summary (gait_loop.hpp: account_gait_sample), the log;
//   plant.record(k, log)        the plant's extras (the robot's landings, joints, film);
//   fallen: the DCM error beyond fall_distance, or the plant's verdict: stop;
//   plant.advance(k, u, w)      one control sample;
// and after the last sample plant.finish(samples, &summary): the plant's own facts of the run
// (the robot's stand after its last step, its CoM at rest or not).
// A plant that can fall (can_fall(): the robot) is judged by what it does (gait/balance.hpp: no
// fall, the stand, at rest), the DCM error, the QPs and the ZMP margin reported beside; one that
// cannot (the LIP) by the DCM clause of DESIGN §7.
#pragma once

#include <Eigen/Core>
#include <string>

#include "tubempc/gait/axis_controller.hpp"

namespace tubempc {

struct GaitStepLog;  // gait/gait_loop.hpp
struct GaitSummary;

struct WalkingPlantSample {
  Eigen::Vector3d x[2];             // measured, per axis: logged and judged
  Eigen::Vector3d seen[2];          // what the axis controllers step on
  double polygon_margin = 0.0;      // signed distance of the ZMP to the true support polygon
  bool fallen = false;              // the plant's own fall verdict (besides the DCM's)
  std::string fall_cause;           // when fallen: what happened ("pelvis at 0.41 m, below 0.5 m")
  double com_polygon_margin = 0.0;  // signed distance of the CoM's ground point to the true polygon
  std::string divergence;           // not empty: the simulation diverged (why, with the time)
};

class WalkingPlant {
 public:
  virtual ~WalkingPlant() = default;
  virtual double omega() const = 0;                 // omega*, of the judged divergent component
  virtual double dcm_limit(int axis) const = 0;     // 0: no check on that axis
  virtual double fall_distance() const = 0;         // 0: never stop on the DCM
  virtual double outside_tolerance() const = 0;     // a margin below -this is outside the polygon
  virtual bool can_fall() const { return false; }    // true: balance is the plant's fall verdict
  // At the start, before sample 0 (the controllers' references are those of the plan).
  virtual void reset(GaitAxisController& ax, GaitAxisController& ay) = 0;
  virtual void measure(int k, WalkingPlantSample* sample) = 0;
  // The disturbance the plant draws on axis a at sample k (after the controller's input u).
  virtual double disturbance(int k, int axis, const Eigen::Vector3d& x, double u, const GaitAxisController& ctl) = 0;
  virtual void record(int k, const GaitStepLog& log) = 0;
  virtual void advance(int k, const double u[2], const double w[2]) = 0;
  // After the last sample: `samples` were logged; the plant adds its facts to the summary.
  virtual void finish(int samples, GaitSummary* summary) = 0;
};

}  // namespace tubempc
