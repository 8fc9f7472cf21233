// The gait closed loop on the multibody humanoid (robot/humanoid.hpp) instead of the LIP:
//   every sample k (the MPC's delta): measure the robot (CoM position and velocity of the whole
//   body, ZMP from the contact forces); the controller's state estimate is the commanded LIP
//   x_cmd = (c, cdot, p) corrected towards the measured CoM and velocity,
//     x_cmd <- x_cmd + kappa (x_meas - x_cmd) on (c, cdot),  kappa = command_correction,
//   the axis controllers step on that estimate and return the ZMP velocity u_a (with
//   ramp_correction the CoM target takes the correction over the sample, below);
//   within the sample, at the model's 1 ms step: x_cmd+ = A(omega_model, 1 ms) x_cmd + B u, the
//   CoM target is (c_x, c_y, com_height), the feet follow the plan (swing: lift-off, apex
//   `swing_height`, touch-down with zero velocity), and the whole-body controller tracks them;
//   with the stabiliser on (zmp_admittance_gain K > 0) the CoM target is c_cmd + dc,
//     dc'' = K (p_meas - p_cmd) - 2 w dc' - w^2 dc  (per axis, at 1 ms),
//   p_meas the contact forces' ZMP, p_cmd the commanded LIP's.
//   The feet's yaw is anchored to the robot (HumanoidWalkOptions::stance_yaw_from_measurement).
// Measured on JVRC-1 (straight_10, the Section 3 scenario, no injected disturbance): with the
// LQR MPCs and the tracking IS-MPC the robot walks the whole plan for kappa <= 0.02; the LQR
// tube falls for kappa >= 0.05 (the joint servo's lag turns the measurement feedback into a
// destabilising loop), and fed the raw measurement (kMeasured) or re-anchored every sample
// (kappa = 1) it falls within 2 s. The IS-MPC with the paper's cost falls, as on the LIP
// (docs/ROBOT.md has the tables).
// The log and summary are those of the LIP loop (gait_loop.hpp), of the MEASURED state: the ZMP
// margin is the contact forces' ZMP against the TRUE support polygon (the convex hull of the
// soles of the feet in contact, at their measured poses, tilt included: a foot that lands 1 cm
// off its plan moves the polygon with it; HumanoidWalkStats has the margin against the plan's
// polygon too; the ZMP counts as outside beyond 1e-6 m, the contact geometry's numerical
// noise), the DCM error uses the robot's
// omega* = sqrt(g / com_height). The robot can fall (WalkingPlant::can_fall): the run stops when
// it has fallen, the pelvis below `fall_pelvis_height` (the description's) or a body but the feet
// touching the floor, and balance is what it did (gait/balance.hpp: no fall through the plan and
// the stand after it, at rest above its feet at the end); the DCM error is reported, never a fall.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "tubempc/gait/gait_loop.hpp"
#include "tubempc/io/files.hpp"
#include "tubempc/gait/plane_plan.hpp"
#include "tubempc/gait/push_timing.hpp"
#include "tubempc/robot/humanoid.hpp"

namespace tubempc {

// The state the MPC steps on: the estimate above (kEstimated), or the raw measurement (CoM,
// CoM velocity and the contact forces' ZMP: kMeasured).
enum class HumanoidMpcState { kEstimated, kMeasured };

// A push on the pelvis (MuJoCo's applied body force, through its centre of mass): the constant
// force impulse / duration [N] over [t_start, t_start + duration) s of the walk.
struct PelvisPush {
  double t_start = 0.0, duration = 0.1;
  Eigen::Vector2d impulse = Eigen::Vector2d::Zero();  // [N s], x and y
};

// The horizontal force on the pelvis over physics tick n, the interval [n dt, (n+1) dt):
//   F_n = sum_p (I_p / T_p) |[n dt, (n+1) dt) ∩ [t_p, t_p + T_p)| / dt,
// so that the delivered impulse sum_n F_n dt is I_p for any duration, one shorter than a tick or
// one that starts or ends inside a tick included. A window edge within 1e-7 dt of a tick boundary
// is on it, so a push aligned to the ticks gives I_p / T_p on each tick of its window.
Eigen::Vector2d pelvis_push_force(const std::vector<PelvisPush>& pushes, long tick, double dt);

struct HumanoidWalkOptions {
  HumanoidMpcState mpc_state = HumanoidMpcState::kEstimated;
  double com_height = 0.80;        // the CoM height the robot walks at [m]
  double swing_height = 0.05;      // apex of the swing foot [m]
  // Per sample, the commanded CoM and velocity move this fraction of the way to the measured
  // ones (0: the commanded LIP runs open loop; 1: restarted from the measurement every sample).
  double command_correction = 0.005;
  // How the CoM target takes the correction: false, at the sample (the target steps by kappa
  // times the error every sample); true, ramped over the sample's physics steps (an equal share
  // of the rest each step, propagated with the LIP, so that the target reaches the LIP's
  // prediction from the corrected estimate at the sample's end: no step). The MPC sees the
  // corrected estimate at once either way. A step of a few millimetres every 10 ms makes the
  // light G1's feet bounce on its contact spheres (docs/ROBOT.md, G1).
  bool ramp_correction = false;
  double settle = 0.5;             // s of standing before the first sample
  // The stabiliser: a ZMP admittance of the CoM target, per axis at the model's step,
  //   dc'' = K (p_meas - p_cmd) - 2 w dc' - w^2 dc,   CoM target = c_cmd + dc,
  // p_meas the contact forces' ZMP of the last physics step (Humanoid::contact_zmp), p_cmd the
  // commanded LIP's ZMP (the MPC's own, integrated from its inputs). A position-controlled robot
  // realises a ZMP through its CoM acceleration (p = c - c''/omega^2): where the measured ZMP is
  // ahead of the commanded one the target accelerates so as to move it back. K [1/s^2] = 0: off
  // (the default: the commanded CoM is the target); w [rad/s] returns dc to 0 (critically damped).
  double zmp_admittance_gain = 0.0;
  double zmp_admittance_bandwidth = 2.0;
  double fall_pelvis_height = 0.5; // m; build_gait_experiment takes the robot description's
  double dcm_limit[2] = {0.0, 0.0};  // reported beside the verdict (GaitSummary::first_dcm_violation)
  double film_period = 0.5;        // s between the frames of `film` (when one is asked for)
  std::vector<PelvisPush> pushes;
  // The feet's yaw anchored to the robot: a foot on the floor is held at the yaw it measures (not
  // the plan's), and a swing blends from the yaw its foot lifted off with into the plan's. Off,
  // the targets are the plan's alone: a loaded foot's yaw creeps on the soft contacts (up to
  // 0.03 rad per stance on straight_10, toes turning out), the reference's stance foot no longer
  // matches the real one, and the error accumulates in the landings (4.5 cm after 10 steps on straight_10).
  // Anchoring the position as well makes the robot fall (near sample 200 on every plan tried).
  bool stance_yaw_from_measurement = true;
  // The swing's goal corrected by the stance foot's measured position error (the reference's
  // goal is the plan's + o_s - e_s, blended in over the swing; humanoid_gait.cpp, anchor_swing_goal),
  // so that the swing foot lands at the plan's position relative to where the stance foot really
  // is. Off, a stance foot's slip or creep carries into every later landing (on turning_12 the
  // feet drift to 1.2 cm off by the last step). The stance foot's target is never moved to its
  // measurement (the position anchor above, which falls).
  bool landing_from_stance = false;
  bool IsValid(std::string* why) const;
};

// The foot poses of the plan at time t (sole centres; z the swing height).
void plan_feet_at(const PlanePlan& plan, double t, double swing_height, FootPose* left, FootPose* right);
// The same with the plan's phases computed once (plan.phases()): no allocation. `lift_off_weight`
// (optional, two entries, left and right) receives per foot 1 - h(s) in a swing at progress s
// (the weight of the lift-off pose in the swing's blend; 1 at lift-off, 0 at touch-down) and -1
// for a foot on the floor.
void plan_feet_at(const PlanePlan& plan, const std::vector<PlanePhase>& phases, double t, double swing_height, FootPose* left,
                  FootPose* right, double* lift_off_weight = nullptr);

// Where a swing foot landed (measured at the first control sample 50 ms or more after its swing
// ended) against its planned contact.
struct FootLanding {
  int contact = 0;                       // the plan's contact index
  double t = 0.0;                        // the planned touchdown [s]
  double position_error = 0.0;           // |sole centre - planned (x, y)| [m]
  double yaw_error = 0.0;                // [rad]
};

// Snapshots of the walk for a filmstrip: the links, both soles (measured poses) and whether
// each bears load, the CoM and the measured ZMP.
struct HumanoidFrame {
  double t = 0.0;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> links;
  Eigen::Vector3d sole_center[2];
  double sole_yaw[2] = {0.0, 0.0};
  bool loaded[2] = {false, false};
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Vector2d zmp = Eigen::Vector2d::Zero();
};

// What the robot-only judgement adds to the summary: the measured ZMP against the PLAN's
// polygon (where the feet should be), beside the summary's true polygon (where they are).
// The robot's joints and contact forces at each control sample (one row per logged sample):
// `tubempc run` writes them as joints.csv and contact_forces.csv.
struct HumanoidJointLog {
  using Rows = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  std::vector<std::string> joints;  // the actuated joints, in actuator order
  Eigen::VectorXd t;                // [s]
  Rows q, qdot, tau;                // samples x joints: [rad], [rad/s], the servo's torque [N m]
  Rows contact_force;               // samples x 6: the floor's force on the left foot (fx, fy, fz), then the right [N]
  // samples x 4 HumanoidMeasurement::kMaxFloorContacts: per floor contact x, y [m], normal force
  // [N], foot (0 left, 1 right, -1 another body); NaN past the sample's contacts.
  Rows floor_contacts;
  Eigen::VectorXi polygon_feet;     // per sample, bit f: foot f's sole is in the true polygon
  CsvTable joints_csv() const;          // t, q_<joint>..., qdot_<joint>..., tau_<joint>...
  CsvTable contact_forces_csv() const;  // t, left_fx, left_fy, left_fz, right_fx, right_fy, right_fz
};

struct HumanoidWalkStats {
  int planned_polygon_violations = 0;
  double min_planned_polygon_margin = 0.0;
};

// The robot as a plant of the one loop (gait/walking_plant.hpp), what simulate_gait_on_humanoid
// runs; the plans, the robot, the options and the outputs must outlive it.
std::unique_ptr<WalkingPlant> make_humanoid_walking_plant(const PlanePlan& plan, const SampledPlan& sampled, double model_omega,
                                                         Humanoid& robot, const HumanoidWalkOptions& options,
                                                         std::vector<FootLanding>* landings = nullptr,
                                                         std::vector<HumanoidFrame>* film = nullptr, HumanoidWalkStats* stats = nullptr,
                                                         HumanoidJointLog* joints = nullptr);

// Runs the plan on the robot; `sampled` is sample_plan(plan, delta, N) of the controllers.
// `landings` (optional) receives every touchdown the walk reached.
GaitRunResult simulate_gait_on_humanoid(const PlanePlan& plan, const SampledPlan& sampled, GaitAxisController& ax,
                                        GaitAxisController& ay, double model_omega, Humanoid& robot,
                                        const HumanoidWalkOptions& options, std::vector<FootLanding>* landings = nullptr,
                                        std::vector<HumanoidFrame>* film = nullptr, HumanoidWalkStats* stats = nullptr,
                                        HumanoidJointLog* joints = nullptr);

}  // namespace tubempc
