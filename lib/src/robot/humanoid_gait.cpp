#include "tubempc/robot/humanoid_gait.hpp"

#include <sstream>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "tubempc/common/errors.hpp"
#include "tubempc/common/number_text.hpp"
#include "tubempc/gait/support_polygon.hpp"
#include "tubempc/model/lti_system.hpp"

namespace tubempc {

bool HumanoidWalkOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(com_height > 0.3 && com_height < 1.2)) return fail("com_height = " + number_text(com_height) + " must lie in (0.3, 1.2) m");
  if (!(swing_height >= 0 && swing_height < 0.3)) return fail("swing_height = " + number_text(swing_height) + " must lie in [0, 0.3) m");
  if (!(settle >= 0)) return fail("settle must be >= 0");
  if (!(zmp_admittance_gain >= 0 && zmp_admittance_gain <= 1000))
    return fail("zmp_admittance_gain = " + number_text(zmp_admittance_gain) + " must lie in [0, 1000] 1/s^2");
  if (!(zmp_admittance_bandwidth > 0 && zmp_admittance_bandwidth <= 50))
    return fail("zmp_admittance_bandwidth = " + number_text(zmp_admittance_bandwidth) + " must lie in (0, 50] rad/s");
  if (!(command_correction >= 0 && command_correction <= 1))
    return fail("command_correction = " + number_text(command_correction) + " must lie in [0, 1]");
  if (!(fall_pelvis_height > 0)) return fail("fall_pelvis_height must be > 0");
  if (!(film_period > 0)) return fail("film_period = " + number_text(film_period) + " must be > 0");
  for (size_t i = 0; i < pushes.size(); ++i) {
    const PelvisPush& p = pushes[i];
    const std::string n = "pushes[" + std::to_string(i) + "]";
    if (!(p.t_start >= 0) || !std::isfinite(p.t_start)) return fail(n + ".t_start = " + number_text(p.t_start) + " must be >= 0");
    if (!(p.duration > 0 && p.duration <= 10)) return fail(n + ".duration = " + number_text(p.duration) + " must lie in (0, 10] s");
    if (!p.impulse.allFinite()) return fail(n + ".impulse must be finite");
  }
  return true;
}

Eigen::Vector2d pelvis_push_force(const std::vector<PelvisPush>& pushes, long tick, double dt) {
  Eigen::Vector2d force = Eigen::Vector2d::Zero();
  const double n = double(tick);
  for (const PelvisPush& p : pushes) {
    // The window in units of ticks, its edges snapped to a boundary within 1e-7 of one.
    auto snapped = [](double v) { return std::abs(v - std::round(v)) < 1e-7 ? std::round(v) : v; };
    const double begin = snapped(p.t_start / dt), end = snapped((p.t_start + p.duration) / dt);
    const double overlap = std::min(n + 1, end) - std::max(n, begin);  // ticks of [n, n+1) in the window
    if (!(overlap > 0)) continue;
    if (begin == std::round(begin) && end == std::round(end)) {
      force += p.impulse / p.duration * overlap;  // on the ticks: I / T per tick
    } else {
      // The overlaps telescope to end - begin: dividing by it (not by T / dt, which the edges'
      // cancellation misses by 1e-13 ticks) makes the delivered sum the impulse to rounding.
      force += p.impulse / dt * (overlap / (end - begin));
    }
  }
  return force;
}

namespace {

// The measured ZMP outside the hull of the loaded soles' corners, where physics puts it, by at
// most 1.4e-7 m over the 25 HRP-4 plans (numerical: the contact points against the corners
// computed from the mesh's vertices); beyond 1e-6 m it counts as outside.
constexpr double kTruePolygonTolerance = 1e-6;

FootPose contact_pose(const Contact& c) { return FootPose{Eigen::Vector3d(c.x, c.y, 0.0), c.yaw}; }

double smooth(double s) { return s * s * s * (10 - 15 * s + 6 * s * s); }  // zero velocity and acceleration at 0, 1

double angle_between(double a, double b, double s) {
  double d = std::remainder(b - a, 2 * M_PI);
  return a + s * d;
}

// The feet's yaw anchored to the simulated robot (HumanoidWalkOptions::stance_yaw_from_measurement):
// a foot on the floor is held at the yaw it measures (at the sample's measurement: the creep is
// slow, about 4e-4 rad per 10 ms), and a swing starts from the yaw its foot
// lifted off with, blending into the plan's (the plan's yaw plus the lift-off offset times the
// lift-off weight 1 - h(s)), so that it lands at the plan's yaw.
void anchor_foot_yaw(const double measured_yaw[2], const double lift_off_weight[2], HumanoidTargets* tg, double yaw_offset[2]) {
  FootPose* target[2] = {&tg->left, &tg->right};
  for (int f = 0; f < 2; ++f) {
    const bool on_floor = lift_off_weight[f] < 0;
    if (on_floor) yaw_offset[f] = std::remainder(measured_yaw[f] - target[f]->yaw, 2 * M_PI);
    target[f]->yaw += (on_floor ? 1.0 : lift_off_weight[f]) * yaw_offset[f];
  }
}

// The swing's goal corrected by where the stance foot is (HumanoidWalkOptions::landing_from_stance).
// The joint servo reproduces the reference configuration's joint angles, so the real swing foot
// lands where the reference's does relative to the real stance foot: p_swing = p_stance +
// (r_goal - r_stance). Each foot's reference is the plan's plus an offset o_f held while the foot
// is on the floor; a swing of foot f over stance foot s moves o_f from its lift-off value towards
// o_s - e_s (e_s = measured - planned stance position) with the swing's blend h(s), so that the
// reference's goal is goal + o_s - e_s and the real foot lands at goal: a stance foot's error no
// longer carries into the next landing.
void anchor_swing_goal(const Eigen::Vector3d measured[2], const double lift_off_weight[2], HumanoidTargets* tg,
                       Eigen::Vector2d offset[2], Eigen::Vector2d lift_off_offset[2]) {
  FootPose* target[2] = {&tg->left, &tg->right};
  for (int f = 0; f < 2; ++f) {
    const int s = 1 - f;
    if (lift_off_weight[f] < 0) {
      lift_off_offset[f] = offset[f];
    } else if (lift_off_weight[s] < 0) {
      const Eigen::Vector2d stance_error = measured[s].head<2>() - target[s]->position.head<2>();
      const double lw = lift_off_weight[f];
      offset[f] = lw * lift_off_offset[f] + (1.0 - lw) * (offset[s] - stance_error);
    }
  }
  for (int f = 0; f < 2; ++f) target[f]->position.head<2>() += offset[f];
}

}  // namespace

void plan_feet_at(const PlanePlan& plan, double t, double swing_height, FootPose* left, FootPose* right) {
  plan_feet_at(plan, plan.phases(), t, swing_height, left, right);
}

void plan_feet_at(const PlanePlan& plan, const std::vector<PlanePhase>& phases, double t, double swing_height, FootPose* left,
                  FootPose* right, double* lift_off_weight) {
  if (lift_off_weight) lift_off_weight[0] = lift_off_weight[1] = -1.0;
  // The initial stance: contacts 0 and 1; each landing replaces that foot's pose.
  FootPose pose[2];
  bool seen[2] = {false, false};
  for (int i = 0; i < 2 && i < int(plan.contacts.size()); ++i) {
    const int f = plan.contacts[size_t(i)].foot == Foot::kLeft ? 0 : 1;
    pose[f] = contact_pose(plan.contacts[size_t(i)]);
    seen[f] = true;
  }
  if (!seen[0] || !seen[1]) throw InvalidValueError("plan_feet_at: the plan's first two contacts are not one left and one right foot");
  for (const PlanePhase& ph : phases) {
    if (ph.kind != PlanePhase::Kind::kSingleSupport || ph.swing_to < 0) continue;
    const Contact& to = plan.contacts[size_t(ph.swing_to)];
    const int f = to.foot == Foot::kLeft ? 0 : 1;
    if (t >= ph.t_start + ph.duration) {
      pose[f] = contact_pose(to);
      continue;
    }
    if (t > ph.t_start) {
      const double s = (t - ph.t_start) / ph.duration;
      const FootPose from = pose[f], goal = contact_pose(to);
      const double h = smooth(s);
      pose[f].position = from.position + h * (goal.position - from.position);
      pose[f].position.z() = swing_height * 16.0 * s * s * (1 - s) * (1 - s);
      pose[f].yaw = angle_between(from.yaw, goal.yaw, h);
      if (lift_off_weight) lift_off_weight[f] = 1.0 - h;
    }
    break;
  }
  *left = pose[0];
  *right = pose[1];
}

CsvTable HumanoidJointLog::joints_csv() const {
  CsvTable c;
  c.header.push_back("t");
  for (const char* prefix : {"q_", "qdot_", "tau_"})
    for (const std::string& j : joints) c.header.push_back(prefix + j);
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    std::vector<double> row{t(k)};
    for (const Rows* m : {&q, &qdot, &tau})
      for (Eigen::Index j = 0; j < m->cols(); ++j) row.push_back((*m)(k, j));
    c.rows.push_back(std::move(row));
  }
  return c;
}

CsvTable HumanoidJointLog::contact_forces_csv() const {
  CsvTable c;
  c.header = {"t", "left_fx", "left_fy", "left_fz", "right_fx", "right_fy", "right_fz"};
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    std::vector<double> row{t(k)};
    for (Eigen::Index j = 0; j < 6; ++j) row.push_back(contact_force(k, j));
    c.rows.push_back(std::move(row));
  }
  return c;
}

namespace {

// The robot as a walking plant (gait/walking_plant.hpp); humanoid_gait.hpp has what it does.
class HumanoidWalkingPlant final : public WalkingPlant {
 public:
  HumanoidWalkingPlant(const PlanePlan& plan, const SampledPlan& sp, double model_omega, Humanoid& robot,
                       const HumanoidWalkOptions& o, std::vector<FootLanding>* landings, std::vector<HumanoidFrame>* film,
                       HumanoidWalkStats* stats, HumanoidJointLog* joints)
      : plan_(plan), sp_(sp), robot_(robot), o_(o), landings_(landings), film_(film), stats_(stats), joints_(joints) {
    std::string why;
    if (!o.IsValid(&why)) throw InvalidValueError("HumanoidWalkOptions: " + why);
    dt_ = robot.timestep();
    ticks_ = robot.steps_per_sample();
    if (std::abs(ticks_ * dt_ - sp.dt) > 1e-9)
      throw InvalidValueError("simulate_gait_on_humanoid: sampling.delta = " + number_text(sp.dt) + " s is not the robot's control sample, " +
                              std::to_string(ticks_) + " steps (steps_per_sample) of " + number_text(dt_) + " s");
    const LtiSystem lip = lip_discrete_closed_form(model_omega, dt_, Eigen::Vector3d::Zero());
    A_ = lip.A();
    B_ = lip.B();
    om_ = std::sqrt(robot.gravity() / o.com_height);  // the robot's own omega*
  }

  double omega() const override { return om_; }
  double dcm_limit(int axis) const override { return o_.dcm_limit[axis]; }
  double fall_distance() const override { return 0.0; }  // it falls by itself: never stopped on the DCM
  double outside_tolerance() const override { return kTruePolygonTolerance; }
  bool can_fall() const override { return true; }

  void reset(GaitAxisController& ax, GaitAxisController& ay) override {
    axes_[0] = &ax;
    axes_[1] = &ay;
    FootPose left, right;
    plan_feet_at(plan_, 0.0, o_.swing_height, &left, &right);
    const Eigen::Vector3d start(ax.reference_states()(0, 0), ay.reference_states()(0, 0), o_.com_height);
    robot_.reset(left, right, start, o_.settle);
    for (int a = 0; a < 2; ++a) admittance_c_[a] = admittance_v_[a] = 0.0;
    for (int f = 0; f < 2; ++f) foot_offset_[f] = lift_off_foot_offset_[f] = Eigen::Vector2d::Zero();
    phases_ = plan_.phases();  // once: the physics ticks read them
    for (const PlanePhase& ph : phases_)
      if (ph.kind == PlanePhase::Kind::kSingleSupport && ph.swing_to >= 0) landing_times_.push_back({ph.t_start + ph.duration, ph.swing_to});
    if (landings_) landings_->clear();
    if (film_) film_->clear();
    st_.min_planned_polygon_margin = INFINITY;
    corners_.reserve(8);
    hull_.vertices.reserve(16);
    if (joints_) {
      const int nj = robot_.num_actuators();
      joints_->joints = robot_.actuator_joint_names();
      joints_->t.resize(sp_.samples);
      joints_->q.resize(sp_.samples, nj);
      joints_->qdot.resize(sp_.samples, nj);
      joints_->tau.resize(sp_.samples, nj);
      joints_->contact_force.resize(sp_.samples, 6);
      joints_->floor_contacts.setConstant(sp_.samples, 4 * HumanoidMeasurement::kMaxFloorContacts, NAN);
      joints_->polygon_feet.setZero(sp_.samples);
    }
  }

  void measure(int k, WalkingPlantSample* s) override {
    meas_ = robot_.measure();
    // Diverged: MuJoCo's own verdict (robot.divergence()), or a CoM that is not finite or moves
    // faster than 20 m/s (a falling humanoid reaches some 5 m/s).
    if (!robot_.divergence().empty() || !meas_.com.allFinite() || !meas_.com_velocity.allFinite() ||
        !(meas_.com_velocity.norm() <= 20.0)) {
      std::ostringstream os;
      os << "the simulation diverged at t = " << k * sp_.dt << " s ("
         << (robot_.divergence().empty() ? std::string("the CoM's speed passed 20 m/s") : robot_.divergence()) << ")";
      s->divergence = os.str();
      return;
    }
    for (int a = 0; a < 2; ++a) {
      // Logged and judged: the measured CoM, CoM velocity and ZMP.
      s->x[a] = Eigen::Vector3d(meas_.com(a), meas_.com_velocity(a), meas_.zmp_valid ? meas_.zmp(a) : meas_.com(a));
      // The commanded LIP (the controller's own state, integrated with the MPC's inputs) is
      // corrected towards the measured CoM and velocity by `command_correction` per sample: a
      // state observer. The MPC steps on that estimate (kEstimated) or on the raw measurement.
      // It starts on the reference (the LIP loop's start, e_0 = 0): the robot stands at the
      // reference's CoM, and the estimate learns its true velocity from the measurement.
      // The estimate is cmd + pending: with ramp_correction the correction waits in pending and
      // reaches the CoM target over the sample's physics steps (advance), else at once.
      if (k == 0) cmd_[a] = axes_[a]->reference_states().row(0).transpose();
      Eigen::Vector3d correction = Eigen::Vector3d::Zero();
      if (k > 0) correction.head<2>() = o_.command_correction * (s->x[a].head<2>() - cmd_[a].head<2>());
      (o_.ramp_correction ? pending_[a] : cmd_[a]) += correction;
      s->seen[a] = o_.mpc_state == HumanoidMpcState::kMeasured ? s->x[a] : Eigen::Vector3d(cmd_[a] + pending_[a]);
    }
    // The true polygon: the soles of the feet in contact, where they are.
    corners_.clear();
    polygon_feet_ = 0;
    for (int f = 0; f < 2; ++f) {
      if (!(meas_.foot_force[f] > 0)) continue;
      corners_.insert(corners_.end(), meas_.sole_corners[f], meas_.sole_corners[f] + 4);
      polygon_feet_ |= 1 << f;
    }
    const Eigen::Vector2d zmp(s->x[0](2), s->x[1](2));
    const double planned = sp_.polygon(k).signed_distance(zmp);
    st_.min_planned_polygon_margin = std::min(st_.min_planned_polygon_margin, planned);
    if (planned < -1e-9) ++st_.planned_polygon_violations;
    // No foot on the floor: no polygon and no measured ZMP, so no margin (NaN, counted apart in
    // GaitSummary::no_zmp_samples; it had read -1 m, a number nothing had measured).
    s->polygon_margin = std::numeric_limits<double>::quiet_NaN();
    s->com_polygon_margin = std::numeric_limits<double>::quiet_NaN();
    if (!corners_.empty()) {
      convex_hull_into(&corners_, &hull_);
      if (meas_.zmp_valid) s->polygon_margin = hull_.signed_distance(zmp);
      s->com_polygon_margin = hull_.signed_distance(meas_.com.head<2>());
    }
    // Fallen: the pelvis below its stated height, or a body but the feet on the floor.
    const double pelvis = robot_.pelvis_height();
    s->fallen = pelvis < o_.fall_pelvis_height || meas_.other_floor_contact;
    if (s->fallen) {  // the run stops here: the text is made once
      std::ostringstream os;
      os.precision(3);
      if (pelvis < o_.fall_pelvis_height) os << "pelvis at " << pelvis << " m, below " << o_.fall_pelvis_height << " m";
      if (meas_.other_floor_contact)
        os << (pelvis < o_.fall_pelvis_height ? "; " : "") << "'" << robot_.body_name(meas_.other_floor_body) << "' on the floor";
      s->fall_cause = os.str();
    }
    last_com_speed_ = meas_.com_velocity.head<2>().norm();
    last_com_margin_ = s->com_polygon_margin;
  }

  // The robot draws no disturbance: its own is the swing leg, the upper body, the servo, a push.
  double disturbance(int, int, const Eigen::Vector3d&, double, const GaitAxisController&) override { return 0.0; }

  void record(int k, const GaitStepLog& L) override {
    // Each touchdown, at the first sample 50 ms or more after its swing ended: where the foot is
    // against where it was planned (from this sample's measurement: a measurement between samples
    // would call MuJoCo's kinematics mid-sample, which changes the state in its last bits).
    while (landings_ && next_landing_ < landing_times_.size() && L.t >= landing_times_[next_landing_].first + 0.05 - 1e-9) {
      const Contact& c = plan_.contacts[size_t(landing_times_[next_landing_].second)];
      const int f = c.foot == Foot::kLeft ? 0 : 1;
      FootLanding l;
      l.contact = landing_times_[next_landing_].second;
      l.t = landing_times_[next_landing_].first;
      l.position_error = (meas_.foot_position[f].head<2>() - Eigen::Vector2d(c.x, c.y)).norm();
      l.yaw_error = std::abs(std::remainder(meas_.foot_yaw[f] - c.yaw, 2 * M_PI));
      landings_->push_back(l);
      ++next_landing_;
    }
    if (joints_) {
      joints_->t(k) = L.t;
      robot_.joint_state(joints_->q.row(k).data(), joints_->qdot.row(k).data(), joints_->tau.row(k).data());
      for (int f = 0; f < 2; ++f) joints_->contact_force.block<1, 3>(k, 3 * f) = meas_.foot_contact_force[f].transpose();
      const int nc = std::min(meas_.floor_contact_count, HumanoidMeasurement::kMaxFloorContacts);
      for (int c = 0; c < nc; ++c) {
        joints_->floor_contacts.block<1, 3>(k, 4 * c) = meas_.floor_contacts[c].transpose();
        joints_->floor_contacts(k, 4 * c + 3) = meas_.floor_contact_foot[c];
      }
      joints_->polygon_feet(k) = polygon_feet_;
    }
    if (film_ && L.t >= next_frame_ - 1e-9) {
      HumanoidFrame fr;
      fr.t = L.t;
      fr.links = robot_.link_segments();
      for (int f = 0; f < 2; ++f) {
        fr.sole_center[f] = meas_.foot_position[f];
        fr.sole_yaw[f] = meas_.foot_yaw[f];
        fr.loaded[f] = meas_.foot_force[f] > 20.0;
      }
      fr.com = meas_.com;
      fr.zmp = meas_.zmp;
      film_->push_back(fr);
      next_frame_ += o_.film_period;
    }
  }

  // One control sample of the whole-body controller at the model's step.
  void advance(int k, const double u[2], const double[2]) override {
    for (int i = 0; i < ticks_; ++i) {
      const double t_now = k * sp_.dt + (i + 1) * dt_;
      if (!o_.pushes.empty()) {
        Eigen::Vector3d force = Eigen::Vector3d::Zero();
        force.head<2>() = pelvis_push_force(o_.pushes, long(k) * ticks_ + i, dt_);
        robot_.set_pelvis_force(force);
      }
      for (int a = 0; a < 2; ++a) {
        // An equal share of what is left of the correction each step (none without the ramp),
        // propagated with the LIP: cmd + pending follows the LIP from the estimate, pending is 0
        // at the sample's end.
        const Eigen::Vector3d share = pending_[a] / double(ticks_ - i);
        cmd_[a] = A_ * (cmd_[a] + share) + B_ * u[a];
        pending_[a] = A_ * (pending_[a] - share);
      }
      HumanoidTargets tg;
      tg.com = Eigen::Vector3d(cmd_[0](0), cmd_[1](0), o_.com_height);
      if (o_.zmp_admittance_gain > 0) {
        // The stabiliser (HumanoidWalkOptions::zmp_admittance_gain): without a contact the
        // admittance only relaxes.
        Eigen::Vector2d zmp;
        const bool touching = robot_.contact_zmp(&zmp);
        const double w = o_.zmp_admittance_bandwidth;
        for (int a = 0; a < 2; ++a) {
          const double error = touching ? zmp(a) - cmd_[a](2) : 0.0;
          const double acceleration = o_.zmp_admittance_gain * error - 2.0 * w * admittance_v_[a] - w * w * admittance_c_[a];
          admittance_v_[a] += dt_ * acceleration;
          admittance_c_[a] += dt_ * admittance_v_[a];
          tg.com(a) += admittance_c_[a];
        }
      }
      double lift_off_weight[2];
      plan_feet_at(plan_, phases_, t_now, o_.swing_height, &tg.left, &tg.right, lift_off_weight);
      if (o_.stance_yaw_from_measurement) anchor_foot_yaw(meas_.foot_yaw, lift_off_weight, &tg, lift_off_yaw_offset_);
      if (o_.landing_from_stance) anchor_swing_goal(meas_.foot_position, lift_off_weight, &tg, foot_offset_, lift_off_foot_offset_);
      robot_.step(tg);
    }
  }

  void finish(int samples, GaitSummary* sum) override {
    if (!o_.pushes.empty()) robot_.set_pelvis_force(Eigen::Vector3d::Zero());
    if (stats_) *stats_ = st_;
    // The stand: from the last planned touchdown to the last sample logged, and how it ended.
    const double last_touchdown = landing_times_.empty() ? 0.0 : landing_times_.back().first;
    sum->stand_time = samples > 0 ? std::max(0.0, (samples - 1) * sp_.dt - last_touchdown) : 0.0;
    sum->final_com_speed = samples > 0 ? last_com_speed_ : -1.0;
    sum->final_com_margin = last_com_margin_;
    if (joints_) {
      const Eigen::Index n = samples;
      joints_->t.conservativeResize(n);
      joints_->q.conservativeResize(n, Eigen::NoChange);
      joints_->qdot.conservativeResize(n, Eigen::NoChange);
      joints_->tau.conservativeResize(n, Eigen::NoChange);
      joints_->contact_force.conservativeResize(n, Eigen::NoChange);
      joints_->floor_contacts.conservativeResize(n, Eigen::NoChange);
      joints_->polygon_feet.conservativeResize(n);
    }
  }

 private:
  const PlanePlan& plan_;
  const SampledPlan& sp_;
  Humanoid& robot_;
  const HumanoidWalkOptions& o_;
  std::vector<FootLanding>* landings_;
  std::vector<HumanoidFrame>* film_;
  HumanoidWalkStats* stats_;
  HumanoidJointLog* joints_;
  int polygon_feet_ = 0;  // the feet whose soles made this sample's true polygon (bit f)
  GaitAxisController* axes_[2] = {nullptr, nullptr};
  double dt_ = 0.0, om_ = 0.0;
  int ticks_ = 0;
  Eigen::Matrix3d A_;
  Eigen::Vector3d B_;
  Eigen::Vector3d cmd_[2];                 // the commanded LIP: the CoM target's state
  Eigen::Vector3d pending_[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};  // the correction not yet in cmd (ramp_correction)
  double admittance_c_[2] = {0.0, 0.0}, admittance_v_[2] = {0.0, 0.0};  // the stabiliser's dc and dc'
  HumanoidMeasurement meas_;
  std::vector<PlanePhase> phases_;
  std::vector<std::pair<double, int>> landing_times_;  // (end of the swing, contact index)
  size_t next_landing_ = 0;
  double lift_off_yaw_offset_[2] = {0.0, 0.0};  // per foot: measured - planned yaw, last seen on the floor
  Eigen::Vector2d foot_offset_[2] = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};  // landing_from_stance: reference - plan
  Eigen::Vector2d lift_off_foot_offset_[2] = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  double next_frame_ = 0.0;
  double last_com_speed_ = -1.0, last_com_margin_ = std::numeric_limits<double>::quiet_NaN();  // at the last measurement
  HumanoidWalkStats st_;
  std::vector<Eigen::Vector2d> corners_;
  ConvexPolygon hull_;
};

}  // namespace

std::unique_ptr<WalkingPlant> make_humanoid_walking_plant(const PlanePlan& plan, const SampledPlan& sp, double model_omega, Humanoid& robot,
                                                         const HumanoidWalkOptions& o, std::vector<FootLanding>* landings,
                                                         std::vector<HumanoidFrame>* film, HumanoidWalkStats* stats,
                                                         HumanoidJointLog* joints) {
  return std::make_unique<HumanoidWalkingPlant>(plan, sp, model_omega, robot, o, landings, film, stats, joints);
}

GaitRunResult simulate_gait_on_humanoid(const PlanePlan& plan, const SampledPlan& sp, GaitAxisController& ax,
                                        GaitAxisController& ay, double model_omega, Humanoid& robot,
                                        const HumanoidWalkOptions& o, std::vector<FootLanding>* landings,
                                        std::vector<HumanoidFrame>* film, HumanoidWalkStats* stats, HumanoidJointLog* joints) {
  const std::unique_ptr<WalkingPlant> plant = make_humanoid_walking_plant(plan, sp, model_omega, robot, o, landings, film, stats, joints);
  return run_gait_loop(sp, ax, ay, *plant);
}

}  // namespace tubempc
