#include "tubempc/robot/humanoid.hpp"

#include <mujoco/mujoco.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "tubempc/common/errors.hpp"
#include "tubempc/common/number_text.hpp"
#include "mujoco_warnings.hpp"

namespace tubempc {

bool HumanoidOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (robot.model.empty()) return fail("robot.model: the MJCF scene path is empty (load_robot_description gives one)");
  if (!(ik_damping > 0)) return fail("ik_damping = " + number_text(ik_damping) + " must be > 0");
  if (!(com_weight > 0) || !(foot_weight > 0) || !(pelvis_weight >= 0) || !(posture_weight >= 0))
    return fail("task weights: com and foot must be > 0, pelvis and posture >= 0");
  return true;
}

namespace {

using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

Eigen::Matrix3d rot_z(double yaw) { return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

// log(R_target R') as a rotation vector (world frame).
Eigen::Vector3d rotation_error(const Eigen::Matrix3d& target, const Eigen::Matrix3d& current) {
  const Eigen::AngleAxisd aa(target * current.transpose());
  return aa.angle() * aa.axis();
}

Eigen::Matrix3d body_rotation(const mjData* d, int b) {
  Eigen::Matrix3d R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = d->xmat[9 * b + 3 * i + j];
  return R;
}

// The ZMP of the floor contacts: the normal-force-weighted mean of their points (flat floor),
// undefined (false) without a contact force. measure() and contact_zmp() both sum through it.
struct ContactZmpSum {
  double fz = 0.0, px = 0.0, py = 0.0;
  void add(double fn, const mjtNum* pos) {
    fz += fn;
    px += fn * pos[0];
    py += fn * pos[1];
  }
  bool zmp(Eigen::Vector2d* out) const {
    if (!(fz > 1e-6)) return false;
    *out = Eigen::Vector2d(px / fz, py / fz);
    return true;
  }
};

}  // namespace

struct Humanoid::Impl {
  HumanoidOptions o;
  mjModel* m = nullptr;
  mjData* d = nullptr;  // the simulated robot
  mjData* r = nullptr;  // the reference configuration (kinematics only)
  std::vector<double> kp, kd, q_half;
  std::vector<int> act_qpos, act_dof;
  std::vector<char> leg_joint;  // per actuator: a hip, knee or ankle joint
  std::vector<int> leg_side;    // per actuator: 0 left leg, 1 right leg, -1 not a leg
  std::vector<double> gain_p;   // the proportional gains in use (legs: the servo's leg_stiffness)
  int pelvis = -1, foot[2] = {-1, -1};  // 0: left, 1: right
  int floor_geom = -1;
  Eigen::Vector2d sole_offset = Eigen::Vector2d::Zero(), sole_half = Eigen::Vector2d::Zero();
  Eigen::Vector2d sole_points[4];  // the sole's corners in the foot frame (x, y), corner order of sole_corners
  double ankle_height = 0.0, half_sitting_com = 0.0, total_mass = 0.0;
  Eigen::Vector3d pelvis_force = Eigen::Vector3d::Zero();
  // The whole body's CoM position and velocity of the simulated robot now (the pelvis subtree's
  // centre of mass and mj_subtreeVel's linear momentum / mass): measure() and com_feedback.
  void measured_com(Eigen::Vector3d* c, Eigen::Vector3d* v) const {
    mj_kinematics(m, d);
    mj_comPos(m, d);
    mj_comVel(m, d);
    mj_subtreeVel(m, d);
    *c = Eigen::Map<const Eigen::Vector3d>(d->subtree_com + 3 * pelvis);
    *v = Eigen::Map<const Eigen::Vector3d>(d->subtree_linvel + 3 * pelvis);
  }
  // The description's com_feedback: the last CoM target (its velocity), valid after the first step.
  Eigen::Vector3d last_com_target = Eigen::Vector3d::Zero();
  bool have_last_com_target = false;
  Eigen::Matrix3d contact_foot_rotation[2];
  Eigen::Vector3d contact_foot_position[2];
  // Workspace (sized once).
  Mat jac_p, jac_r;
  Eigen::MatrixXd normal;
  Eigen::VectorXd rhs, dq;
  Eigen::LDLT<Eigen::MatrixXd> ldlt;
  std::string divergence;  // "" while the simulation is sound

  ~Impl() {
    if (r) mj_deleteData(r);
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }

  const RobotDescription& robot() const { return o.robot; }
  std::string where(const std::string& key) const { return "robot description " + o.robot.file + ": " + key + ": "; }

  int body(const std::string& name, const std::string& key) {
    const int id = mj_name2id(m, mjOBJ_BODY, name.c_str());
    if (id < 0) throw IoError(where(key) + "the model " + o.robot.model + " has no body named '" + name + "'");
    return id;
  }
  int joint(const std::string& name, const std::string& key) {
    const int id = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    if (id < 0) throw IoError(where(key) + "the model " + o.robot.model + " has no joint named '" + name + "'");
    return id;
  }

  // The sole of the left foot in its body frame, from the points that touch the floor:
  // mesh_bottom_face: the vertices of its collision meshes within kSoleFaceTolerance of the lowest
  // one (MuJoCo's mesh-plane contacts are mesh vertices, so the ZMP of the contact forces lies in
  // that face; the mesh's bounding box is larger: JVRC-1's 0.252 m x 0.100 m against the face's
  // 0.199 m x 0.084 m, heel and toe chamfered, and a ZMP bound on it could not be met); the
  // corners are the face's bounding rectangle.
  // contact_spheres: the bottoms of its four colliding spheres (centre z - radius), which are the
  // corners; the rectangle is the largest one centred in their quadrilateral (G1: the heel's
  // 0.05 m width over the full length, the toe being 0.06 m wide).
  void measure_sole() {
    constexpr double kSoleFaceTolerance = 1e-3;  // m
    const int b = foot[0];
    const bool spheres = robot().sole == SoleSource::kContactSpheres;
    std::vector<Eigen::Vector3d> points;
    for (int g = 0; g < m->ngeom; ++g) {
      if (m->geom_bodyid[g] != b || m->geom_contype[g] == 0) continue;
      if (spheres && m->geom_type[g] == mjGEOM_SPHERE) {
        points.emplace_back(m->geom_pos[3 * g], m->geom_pos[3 * g + 1], m->geom_pos[3 * g + 2] - m->geom_size[3 * g]);
        continue;
      }
      if (spheres || m->geom_type[g] != mjGEOM_MESH) continue;
      const int mesh = m->geom_dataid[g];
      double gm[9];
      mju_quat2Mat(gm, m->geom_quat + 4 * g);
      for (int v = 0; v < m->mesh_vertnum[mesh]; ++v) {
        const float* p = m->mesh_vert + 3 * (m->mesh_vertadr[mesh] + v);
        Eigen::Vector3d x;
        for (int k = 0; k < 3; ++k) x(k) = gm[3 * k] * p[0] + gm[3 * k + 1] * p[1] + gm[3 * k + 2] * p[2] + m->geom_pos[3 * g + k];
        points.push_back(x);
      }
    }
    const std::string key = "feet.sole";
    if (spheres && points.size() != 4)
      throw IoError(where(key) + "contact_spheres needs four colliding spheres on body '" + robot().foot_body[0] + "', it has " +
                    std::to_string(points.size()));
    if (points.empty())
      throw IoError(where(key) + "mesh_bottom_face: body '" + robot().foot_body[0] + "' has no colliding mesh (the sole)");
    double bottom = points[0].z();
    for (const Eigen::Vector3d& x : points) bottom = std::min(bottom, x.z());
    Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
    for (const Eigen::Vector3d& x : points) {
      if (!spheres && x.z() > bottom + kSoleFaceTolerance) continue;
      lo = lo.cwiseMin(x.head<2>());
      hi = hi.cwiseMax(x.head<2>());
    }
    sole_offset = 0.5 * (lo + hi);
    sole_half = 0.5 * (hi - lo);
    ankle_height = -bottom;
    for (int c = 0; c < 4; ++c)
      sole_points[c] = sole_offset + Eigen::Vector2d((c == 0 || c == 3 ? 1 : -1) * sole_half.x(), (c < 2 ? 1 : -1) * sole_half.y());
    if (spheres) {
      // Each sphere is the corner of its quadrant; the rectangle's half-width the narrower end's.
      double half_width = sole_half.y();
      for (const Eigen::Vector3d& x : points) {
        const Eigen::Vector2d rel = x.head<2>() - sole_offset;
        const int c = rel.x() >= 0 ? (rel.y() >= 0 ? 0 : 3) : (rel.y() >= 0 ? 1 : 2);
        sole_points[c] = x.head<2>();
        half_width = std::min(half_width, std::abs(rel.y()));
      }
      sole_half.y() = half_width;
    }
  }

  // Contact c's force (MuJoCo's contact frame) into f and its normal force's vertical part [N]
  // (flat floor), or -1 when c is not a contact with the floor.
  double floor_normal_force(int c, mjtNum f[6]) const {
    const mjContact& con = d->contact[c];
    if (con.geom1 != floor_geom && con.geom2 != floor_geom) return -1.0;
    mj_contactForce(m, d, c, f);
    return std::abs(f[0] * con.frame[2]);
  }

  // The sole centre and yaw of foot f of the simulated robot, from its body frame (after mj_kinematics).
  FootPose sole_pose(int f) const {
    const Eigen::Matrix3d R = body_rotation(d, foot[f]);
    FootPose p;
    p.position = Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * foot[f]) +
                 R * Eigen::Vector3d(sole_offset.x(), sole_offset.y(), -ankle_height);
    p.yaw = std::atan2(R(1, 0), R(0, 0));
    return p;
  }

  // Where the ankle body must be for the sole centre at `pose`.
  Eigen::Vector3d ankle_target(const FootPose& pose) const {
    return pose.position + rot_z(pose.yaw) * Eigen::Vector3d(-sole_offset.x(), -sole_offset.y(), ankle_height);
  }

  // One damped least-squares step of every task on the reference configuration.
  void ik_step(const HumanoidTargets& t) {
    mj_kinematics(m, r);
    mj_comPos(m, r);
    normal.setZero();
    rhs.setZero();
    auto add = [&](const Mat& J, const Eigen::Vector3d& e, double w) {
      normal.noalias() += w * J.transpose() * J;
      rhs.noalias() += w * J.transpose() * e;
    };
    mj_jacSubtreeCom(m, r, jac_p.data(), pelvis);
    add(jac_p, t.com - Eigen::Map<const Eigen::Vector3d>(r->subtree_com + 3 * pelvis), o.com_weight);
    const FootPose* poses[2] = {&t.left, &t.right};
    double yaw_sum = 0.0;
    for (int f = 0; f < 2; ++f) {
      const int b = foot[f];
      mj_jacBody(m, r, jac_p.data(), jac_r.data(), b);
      add(jac_p, ankle_target(*poses[f]) - Eigen::Map<const Eigen::Vector3d>(r->xpos + 3 * b), o.foot_weight);
      add(jac_r, rotation_error(rot_z(poses[f]->yaw), body_rotation(r, b)), o.foot_weight);
      yaw_sum += poses[f]->yaw;
    }
    mj_jacBody(m, r, jac_p.data(), jac_r.data(), pelvis);
    add(jac_r, rotation_error(rot_z(0.5 * yaw_sum), body_rotation(r, pelvis)), o.pelvis_weight);
    for (size_t i = 0; i < act_dof.size(); ++i) {
      const int v = act_dof[i];
      // The upper body (waist, neck, arms, hands) holds its posture firmly: its motion would
      // move the CoM with angular momentum; the legs move the CoM.
      const double w = leg_joint[i] ? o.posture_weight : o.upper_body_weight;
      normal(v, v) += w;
      rhs(v) += w * (q_half[size_t(act_qpos[i])] - r->qpos[act_qpos[i]]);
    }
    normal.diagonal().array() += o.ik_damping;
    ldlt.compute(normal);  // the factorisation's storage is the member's (no allocation per step)
    dq = ldlt.solve(rhs);
    mj_integratePos(m, r->qpos, dq.data(), 1.0);
  }

  void pd_and_step() {
    for (size_t i = 0; i < act_qpos.size(); ++i) {
      const int qa = act_qpos[i], va = act_dof[i];
      // The legs' damping is the model's joint damping (integrated implicitly by MuJoCo, stable
      // at gains an explicit -Kd qdot would not be); the other joints use the model's gains.
      d->ctrl[i] = gain_p[i] * (r->qpos[qa] - d->qpos[qa]) - (leg_joint[i] ? 0.0 : kd[i] * d->qvel[va]);
    }
    for (int k = 0; k < 3; ++k) d->xfrc_applied[6 * pelvis + k] = pelvis_force(k);
    const double t = d->time;
    mj_step(m, d);
    keep_contact_feet();
    if (divergence.empty()) check_divergence(t);
  }

  // The simulation diverged: MuJoCo found a bad position, velocity or acceleration (it then resets
  // the state to the model's qpos0, which is no physics either), or a generalised velocity passed
  // 1000 (m/s or rad/s: a walking humanoid moves its joints below 30 rad/s; MuJoCo's own bound is
  // 1e10). Kept once, with the time and MuJoCo's text; reset() clears it.
  void check_divergence(double t) {
    const int kinds[] = {mjWARN_BADQACC, mjWARN_BADQVEL, mjWARN_BADQPOS};
    for (int kind : kinds) {
      if (d->warning[kind].number > 0) {
        std::ostringstream os;
        os << "MuJoCo, at its time " << t << " s: " << mujoco_warnings::last();
        divergence = os.str();
        return;
      }
    }
    for (int i = 0; i < m->nv; ++i) {
      if (!(std::abs(d->qvel[i]) <= 1e3)) {
        std::ostringstream os;
        os << "generalised velocity " << i << " passed 1000 at MuJoCo's time " << t << " s";
        divergence = os.str();
        return;
      }
    }
  }

  // The feet's frames of the state the last collision was computed on (mj_step computes the
  // contacts before it integrates): the sole corners that hold the contacts' points.
  void keep_contact_feet() {
    for (int f = 0; f < 2; ++f) {
      contact_foot_rotation[f] = body_rotation(d, foot[f]);
      contact_foot_position[f] = Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * foot[f]);
    }
  }
};

Humanoid::Humanoid(const HumanoidOptions& options) : impl_(std::make_unique<Impl>()) {
  std::string why;
  if (!options.IsValid(&why)) throw InvalidValueError("HumanoidOptions: " + why);
  Impl& I = *impl_;
  I.o = options;
  const RobotDescription& rd = options.robot;
  char err[1000] = "";
  mujoco_warnings::install();
  I.m = mj_loadXML(rd.model.c_str(), nullptr, err, sizeof err);
  if (!I.m) throw IoError(I.where("model") + rd.model + " does not load: " + err);
  I.d = mj_makeData(I.m);
  I.r = mj_makeData(I.m);
  I.kp.assign(size_t(I.m->nu), rd.servo.kp);
  I.kd.assign(size_t(I.m->nu), rd.servo.kd);
  if (!rd.servo.gains_file.empty()) {
    std::ifstream gains(rd.servo.gains_file);
    if (!gains) throw IoError(I.where("servo.gains_file") + rd.servo.gains_file + " cannot be read");
    for (int i = 0; i < I.m->nu; ++i)
      if (!(gains >> I.kp[size_t(i)] >> I.kd[size_t(i)]))
        throw IoError(I.where("servo.gains_file") + rd.servo.gains_file + ": line " + std::to_string(i + 1) + " of " +
                      std::to_string(I.m->nu) + " (one 'Kp Kd' per actuator) is missing or not two numbers");
  }
  // Which actuated joints are a leg's, and whose.
  std::vector<int> side_of_joint(size_t(I.m->njnt), -1);
  std::vector<char> actuated(size_t(I.m->njnt), 0);
  for (int side = 0; side < 2; ++side)
    for (size_t k = 0; k < rd.leg_joints[side].size(); ++k)
      side_of_joint[size_t(I.joint(rd.leg_joints[side][k], (side == 0 ? "legs.left[" : "legs.right[") + std::to_string(k) + "]"))] = side;
  for (int i = 0; i < I.m->nu; ++i) {
    const int j = I.m->actuator_trnid[2 * i];
    I.act_qpos.push_back(I.m->jnt_qposadr[j]);
    I.act_dof.push_back(I.m->jnt_dofadr[j]);
    I.leg_side.push_back(side_of_joint[size_t(j)]);
    I.leg_joint.push_back(I.leg_side.back() >= 0);
    actuated[size_t(j)] = 1;
  }
  for (int j = 0; j < I.m->njnt; ++j)
    if (side_of_joint[size_t(j)] >= 0 && !actuated[size_t(j)])
      throw IoError(I.where(side_of_joint[size_t(j)] == 0 ? "legs.left" : "legs.right") + "joint '" + mj_id2name(I.m, mjOBJ_JOINT, j) +
                    "' has no actuator");
  I.gain_p = I.kp;
  for (size_t i = 0; i < I.kp.size(); ++i) {
    if (!I.leg_joint[i]) continue;
    I.gain_p[i] = rd.servo.leg_stiffness;
    I.m->dof_damping[I.act_dof[i]] = rd.servo.leg_damping;
  }
  I.pelvis = I.body(rd.base_body, "base_body");
  I.foot[0] = I.body(rd.foot_body[0], "feet.left");
  I.foot[1] = I.body(rd.foot_body[1], "feet.right");
  I.floor_geom = mj_name2id(I.m, mjOBJ_GEOM, rd.floor_geom.c_str());
  if (I.floor_geom < 0) throw IoError(I.where("floor_geom") + "the model " + rd.model + " has no geom named '" + rd.floor_geom + "'");
  for (int b = 0; b < I.m->nbody; ++b) I.total_mass += I.m->body_mass[b];
  I.measure_sole();
  I.q_half.assign(I.m->qpos0, I.m->qpos0 + I.m->nq);
  for (const auto& [name, angle] : rd.half_sitting) I.q_half[size_t(I.m->jnt_qposadr[I.joint(name, "half_sitting." + name)])] = angle;
  const int nv = I.m->nv;
  I.jac_p.resize(3, nv);
  I.jac_r.resize(3, nv);
  I.normal.resize(nv, nv);
  I.rhs.resize(nv);
  I.dq.resize(nv);
  // Factorised once so that every member of the LDLT is set (an assigned, size-constructed LDLT
  // copies its uninitialised ComputationInfo) and its storage is allocated for the steps.
  I.ldlt.compute(Eigen::MatrixXd::Identity(nv, nv));
  // The half-sitting CoM height with the soles on the floor.
  for (int i = 0; i < I.m->nq; ++i) I.r->qpos[i] = I.q_half[size_t(i)];
  mj_kinematics(I.m, I.r);
  mj_comPos(I.m, I.r);
  const double sole_z = I.r->xpos[3 * I.foot[0] + 2] - I.ankle_height;
  I.half_sitting_com = I.r->subtree_com[3 * I.pelvis + 2] - sole_z;
}

Humanoid::~Humanoid() = default;

double Humanoid::mass() const { return impl_->total_mass; }
double Humanoid::timestep() const { return impl_->m->opt.timestep; }
int Humanoid::steps_per_sample() const { return impl_->o.robot.steps_per_sample; }
const RobotDescription& Humanoid::description() const { return impl_->o.robot; }
double Humanoid::gravity() const { return -impl_->m->opt.gravity[2]; }
Eigen::Vector2d Humanoid::sole_offset() const { return impl_->sole_offset; }
Eigen::Vector2d Humanoid::sole_half_size() const { return impl_->sole_half; }
double Humanoid::half_sitting_com_height() const { return impl_->half_sitting_com; }

void Humanoid::reset(const FootPose& left, const FootPose& right, const Eigen::Vector3d& com, double settle) {
  Impl& I = *impl_;
  mj_resetData(I.m, I.d);
  mj_resetData(I.m, I.r);
  for (int i = 0; i < I.m->nq; ++i) I.r->qpos[i] = I.q_half[size_t(i)];
  // Start the base above the feet's midpoint, facing their mean yaw.
  I.r->qpos[0] = 0.5 * (left.position.x() + right.position.x());
  I.r->qpos[1] = 0.5 * (left.position.y() + right.position.y());
  I.r->qpos[2] = com.z();
  const Eigen::Quaterniond q(rot_z(0.5 * (left.yaw + right.yaw)));
  I.r->qpos[3] = q.w(), I.r->qpos[4] = q.x(), I.r->qpos[5] = q.y(), I.r->qpos[6] = q.z();
  HumanoidTargets t{com, left, right};
  for (int it = 0; it < 200; ++it) I.ik_step(t);
  for (int i = 0; i < I.m->nq; ++i) I.d->qpos[i] = I.r->qpos[i];
  mj_forward(I.m, I.d);
  I.keep_contact_feet();
  I.pelvis_force.setZero();
  I.have_last_com_target = false;
  I.divergence.clear();
  for (int kind = 0; kind < mjNWARNING; ++kind) I.d->warning[kind].number = 0;
  const int steps = int(std::lround(settle / I.m->opt.timestep));
  for (int k = 0; k < steps; ++k) step(t);
}

void Humanoid::step(const HumanoidTargets& targets) {
  Impl& I = *impl_;
  // A leg whose foot is in the air (target above the floor) gets the swing damping.
  const bool swinging[2] = {targets.left.position.z() > 1e-9, targets.right.position.z() > 1e-9};
  for (size_t i = 0; i < I.leg_side.size(); ++i)
    if (I.leg_side[i] >= 0)
      I.m->dof_damping[I.act_dof[i]] = swinging[I.leg_side[i]] ? I.o.robot.servo.swing_leg_damping : I.o.robot.servo.leg_damping;
  const RobotDescription& rd = I.o.robot;
  if (rd.com_position_feedback > 0 || rd.com_velocity_feedback > 0) {
    // c_target = c* - P (c - c*) - V (cdot - cdot*) in the plane, on the measured CoM.
    Eigen::Vector3d c, v;
    I.measured_com(&c, &v);
    const Eigen::Vector3d v_target =
        I.have_last_com_target ? Eigen::Vector3d((targets.com - I.last_com_target) / I.m->opt.timestep) : Eigen::Vector3d::Zero();
    I.last_com_target = targets.com;
    I.have_last_com_target = true;
    HumanoidTargets corrected = targets;
    corrected.com.head<2>() -= rd.com_position_feedback * (c - targets.com).head<2>() + rd.com_velocity_feedback * (v - v_target).head<2>();
    impl_->ik_step(corrected);
  } else {
    impl_->ik_step(targets);
  }
  impl_->pd_and_step();
}

void Humanoid::set_pelvis_force(const Eigen::Vector3d& force) { impl_->pelvis_force = force; }

const std::string& Humanoid::divergence() const { return impl_->divergence; }

HumanoidMeasurement Humanoid::measure() const {
  const Impl& I = *impl_;
  mjData* d = I.d;
  HumanoidMeasurement out;
  I.measured_com(&out.com, &out.com_velocity);
  out.t = d->time;
  ContactZmpSum sum;
  for (int c = 0; c < d->ncon; ++c) {
    mjtNum f[6];
    const double fn = I.floor_normal_force(c, f);
    if (fn < 0) continue;
    const mjContact& con = d->contact[c];
    sum.add(fn, con.pos);
    // The contact frame's rows are the normal and the two tangents; the floor pushes up.
    Eigen::Vector3d fw = Eigen::Vector3d::Zero();
    for (int r = 0; r < 3; ++r) fw += f[r] * Eigen::Vector3d(con.frame[3 * r], con.frame[3 * r + 1], con.frame[3 * r + 2]);
    if (fw.z() < 0) fw = -fw;
    const int other = con.geom1 == I.floor_geom ? con.geom2 : con.geom1;
    bool foot = false;
    for (int f = 0; f < 2; ++f) {
      if (I.m->geom_bodyid[other] != I.foot[f]) continue;
      out.foot_force[f] += fn;
      out.foot_contact_force[f] += fw;
      foot = true;
    }
    if (!foot && !out.other_floor_contact) {
      out.other_floor_contact = true;
      out.other_floor_body = I.m->geom_bodyid[other];
    }
    if (out.floor_contact_count < HumanoidMeasurement::kMaxFloorContacts) {
      out.floor_contacts[out.floor_contact_count] = Eigen::Vector3d(con.pos[0], con.pos[1], fn);
      out.floor_contact_foot[out.floor_contact_count] = foot ? (I.m->geom_bodyid[other] == I.foot[0] ? 0 : 1) : -1;
    }
    ++out.floor_contact_count;
  }
  out.normal_force = sum.fz;
  for (int f = 0; f < 2; ++f) {
    const FootPose sole = I.sole_pose(f);
    out.foot_position[f] = sole.position;
    out.foot_yaw[f] = sole.yaw;
    for (int c = 0; c < 4; ++c) {
      const Eigen::Vector3d local(I.sole_points[c].x(), I.sole_points[c].y(), -I.ankle_height);
      out.sole_corners[f][c] = (I.contact_foot_position[f] + I.contact_foot_rotation[f] * local).head<2>();
    }
  }
  out.zmp_valid = sum.zmp(&out.zmp);
  return out;
}

bool Humanoid::contact_zmp(Eigen::Vector2d* zmp) const {
  const Impl& I = *impl_;
  ContactZmpSum sum;
  for (int c = 0; c < I.d->ncon; ++c) {
    mjtNum f[6];
    const double fn = I.floor_normal_force(c, f);
    if (fn >= 0) sum.add(fn, I.d->contact[c].pos);
  }
  return sum.zmp(zmp);
}

Eigen::Vector3d Humanoid::reference_com() const {
  return Eigen::Map<const Eigen::Vector3d>(impl_->r->subtree_com + 3 * impl_->pelvis);
}

double Humanoid::pelvis_height() const { return impl_->d->xpos[3 * impl_->pelvis + 2]; }

std::string Humanoid::body_name(int body) const {
  const char* n = body >= 0 && body < impl_->m->nbody ? mj_id2name(impl_->m, mjOBJ_BODY, body) : nullptr;
  return n ? std::string(n) : "body " + std::to_string(body);
}

}  // namespace tubempc

namespace tubempc {

int Humanoid::num_actuators() const { return impl_->m->nu; }

std::vector<std::string> Humanoid::actuator_joint_names() const {
  const Impl& I = *impl_;
  std::vector<std::string> names;
  for (int i = 0; i < I.m->nu; ++i) {
    const char* n = mj_id2name(I.m, mjOBJ_JOINT, I.m->actuator_trnid[2 * i]);
    names.push_back(n ? n : "joint" + std::to_string(i));
  }
  return names;
}

void Humanoid::joint_state(double* q, double* qdot, double* tau) const {
  const Impl& I = *impl_;
  for (size_t i = 0; i < I.act_qpos.size(); ++i) {
    const int va = I.act_dof[i];
    q[i] = I.d->qpos[I.act_qpos[i]];
    qdot[i] = I.d->qvel[va];
    tau[i] = I.d->actuator_force[i] + (I.leg_joint[i] ? I.d->qfrc_passive[va] : 0.0);
  }
}

std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> Humanoid::link_segments() const {
  const Impl& I = *impl_;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> out;
  for (int b = 1; b < I.m->nbody; ++b) {
    const int parent = I.m->body_parentid[b];
    if (parent <= 0) continue;
    const Eigen::Vector3d p = Eigen::Map<const Eigen::Vector3d>(I.d->xpos + 3 * parent);
    const Eigen::Vector3d q = Eigen::Map<const Eigen::Vector3d>(I.d->xpos + 3 * b);
    if ((q - p).norm() > 1e-6) out.emplace_back(p, q);
  }
  return out;
}

}  // namespace tubempc
