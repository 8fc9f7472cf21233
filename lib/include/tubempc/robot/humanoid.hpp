// A multibody humanoid in MuJoCo, described by a robot description (robot/robot_description.hpp:
// datasets/robots/jvrc1/robot.yaml, datasets/robots/g1/robot.yaml), as a gait plant, with the
// whole-body controller that makes it follow a CoM and two foot trajectories:
//   tasks (damped least squares on the reference configuration q_ref, each step):
//     min_dq  sum_i w_i |J_i dq - e_i|^2 + lambda |dq|^2,
//     e_com = c* - c(q_ref) (mj_jacSubtreeCom), e_foot = [p* - p; log(R* R')] (mj_jacBody) per foot,
//     e_pelvis = log(R_pelvis* R_pelvis') (roll = pitch = 0, yaw the feet's mean), e_posture =
//     q_half_sitting - q (low weight), q_ref <- q_ref (+) dq (mj_integratePos);
//   joint PD at the model's step: tau = Kp (q_ref - q) - Kd qdot (the description's servo).
// Measured, never predicted: the CoM position and velocity of the whole body (the pelvis
// subtree's centre of mass and mj_subtreeVel's linear momentum / mass) and the ZMP from the
// contact forces with the floor (sum of f_z p / sum of f_z over the contacts).
// MuJoCo stays inside this module (lib/src/robot/): the header exposes only Eigen types.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "tubempc/robot/robot_description.hpp"

namespace tubempc {

struct HumanoidOptions {
  RobotDescription robot;     // the model, its bodies and joints, the posture and the servo
  double ik_damping = 1e-4;   // lambda
  double com_weight = 10.0, foot_weight = 10.0, pelvis_weight = 1.0, posture_weight = 1e-3;
  double upper_body_weight = 10.0;  // posture of the joints that are not the legs' (held at half-sitting)
  bool IsValid(std::string* why) const;
};

struct FootPose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // the sole centre on the floor plane (z: height above it)
  double yaw = 0.0;
};

struct HumanoidTargets {
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  FootPose left, right;
};

struct HumanoidMeasurement {
  double t = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero(), com_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector2d zmp = Eigen::Vector2d::Zero();
  double normal_force = 0.0;  // sum of the contact normal forces with the floor [N]
  double foot_force[2] = {0.0, 0.0};  // of the left and the right foot [N]
  Eigen::Vector3d foot_position[2];   // sole centres of the simulated robot (left, right)
  double foot_yaw[2] = {0.0, 0.0};    // [rad]
  // The sole's four corners of each foot projected on the floor, tilt included, where the foot was
  // when the contacts (and so the ZMP) were computed: at the start of the last step, 1 ms before
  // the CoM and the feet's poses above. The contact points are corners of the sole, so the ZMP
  // lies in the hull of the loaded feet's corners [m].
  Eigen::Vector2d sole_corners[2][4];
  // The force of the floor on each foot (the sum over its contacts, world frame, z up) [N].
  Eigen::Vector3d foot_contact_force[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  bool other_floor_contact = false;   // a body other than the feet touches the floor
  int other_floor_body = -1;          // the first such body (Humanoid::body_name), -1: none
  bool zmp_valid = false;     // false: no contact force (the ZMP is undefined)
  // The floor's contacts of this step, as MuJoCo computed them: (x, y, normal force [N]) and the
  // foot (0 left, 1 right, -1 another body); the first kMaxFloorContacts of them (the count says
  // how many there were). The ZMP is their force-weighted mean.
  static constexpr int kMaxFloorContacts = 32;
  Eigen::Vector3d floor_contacts[kMaxFloorContacts];
  int floor_contact_foot[kMaxFloorContacts] = {};
  int floor_contact_count = 0;
};

class Humanoid {
 public:
  // Throws IoError naming the file for a model or gain file that does not load, and the
  // description's key for a body or joint the model does not have.
  explicit Humanoid(const HumanoidOptions& options);
  ~Humanoid();
  Humanoid(const Humanoid&) = delete;
  Humanoid& operator=(const Humanoid&) = delete;

  double mass() const;
  double timestep() const;
  int steps_per_sample() const;  // physics steps per control sample (the description's)
  const RobotDescription& description() const;
  double gravity() const;
  // The sole of a foot in its body frame (what touches the floor: the description's feet.sole),
  // the largest rectangle centred in it: centre offset (x forward, y left) and half-sizes.
  Eigen::Vector2d sole_offset() const;
  Eigen::Vector2d sole_half_size() const;
  // The CoM height of the half-sitting posture with both feet flat.
  double half_sitting_com_height() const;

  // Half-sitting with the feet at the two poses and the CoM over `com` (IK on the reference),
  // the simulated state set to it (at rest, soles on the floor), then `settle` seconds of PD.
  void reset(const FootPose& left, const FootPose& right, const Eigen::Vector3d& com, double settle);
  // One simulation step: IK towards the targets on the reference, then PD on the joints.
  void step(const HumanoidTargets& targets);
  // An external force [N] on the pelvis for the next steps (zero to remove it).
  void set_pelvis_force(const Eigen::Vector3d& force);
  HumanoidMeasurement measure() const;
  // The ZMP of the floor contacts as the last step computed them (sum f_z p / sum f_z over the
  // contacts with the floor, at the start of that step): no kinematics recomputed, no allocation
  // (the stabiliser's 1 kHz feedback). False, *zmp untouched, when nothing touches the floor.
  bool contact_zmp(Eigen::Vector2d* zmp) const;
  // "" while the simulation is sound, else why it diverged: MuJoCo's warning (a bad qacc, qvel
  // or qpos, after which MuJoCo resets the state) or the generalised velocity that passed 1000,
  // with MuJoCo's clock (which counts reset()'s settling); cleared by reset(). MuJoCo's warnings are kept here,
  // never written to MUJOCO_LOG.TXT in the working directory.
  const std::string& divergence() const;
  // The reference configuration's CoM (what the IK achieved) and the pelvis height of the simulated robot.
  Eigen::Vector3d reference_com() const;
  double pelvis_height() const;
  std::string body_name(int body) const;  // the model's name of body id `body`
  // The actuated joints in actuator order, and their state written into caller arrays of
  // num_actuators() entries (no allocation): q [rad], qdot [rad/s], and the servo's torque in the
  // last step [N m]: the actuator's, plus for the leg joints the joint damping that is the servo's
  // D term (HumanoidOptions::leg_damping, integrated implicitly by MuJoCo).
  int num_actuators() const;
  std::vector<std::string> actuator_joint_names() const;
  void joint_state(double* q, double* qdot, double* tau) const;
  // The links as segments from each body's parent frame to its own (the filmstrip's drawing).
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> link_segments() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tubempc
