// A humanoid as data: what the gait plant (robot/humanoid.hpp) needs to know of a robot, read
// from a description file beside its model (datasets/robots/<name>/robot.yaml):
//   name: TEXT                      the robot's name in reports
//   model: PATH                     the MJCF scene (robot + floor), relative to the description
//   floor_geom: NAME                the floor's geom (default floor)
//   base_body: NAME                 the CoM is this body's subtree centre of mass
//   feet: {left: BODY, right: BODY, sole: mesh_bottom_face | contact_spheres}
//     mesh_bottom_face: the vertices of the foot's collision meshes within 1 mm of the lowest;
//     contact_spheres:  the bottoms of the foot's colliding spheres (their centres' z - radius);
//     the sole is those points' hull, the plan's sole rectangle the largest one centred in it.
//   legs: {left: [JOINT...], right: [JOINT...]}   get the leg servo below
//   half_sitting: {JOINT: rad, ...}  the posture (every other joint at the model's qpos0)
//   servo: {gains_file: PATH | kp: K, kd: D, leg_stiffness: K, leg_damping: D, swing_leg_damping: D}
//     the joints' PD tau = Kp (q_ref - q) - Kd qdot; the leg joints' Kp is leg_stiffness and their
//     damping MuJoCo's joint damping (leg_damping; swing_leg_damping for a foot in the air);
//   com_feedback: {position: P, velocity: V}   optional (default 0, 0): the whole-body
//                                   controller's CoM target corrected at every physics step by the
//                                   measured CoM, c_target = c* - P (c - c*) - V (cdot - cdot*) in
//                                   the plane (cdot* the target's own velocity): V damps the
//                                   robot's sway on soft legs, P takes back the servo's offset
//   com_height: m                   the CoM height the robot walks at (plant.com_height overrides)
//   fall_pelvis_height: m           fallen: the base body (pelvis) below this height (or a body but
//                                   the feet touching the floor); below com_height
//   steps_per_sample: N             physics steps per control sample: delta = N * the model's timestep
// Only the description's fields are read here (no MuJoCo): Humanoid checks the names against
// the model. Errors name the file and the key.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace tubempc {

enum class SoleSource { kMeshBottomFace, kContactSpheres };
const char* to_string(SoleSource s);

struct ServoDescription {
  std::string gains_file;  // "Kp Kd" per actuator in actuator order; empty: kp, kd for every actuator
  double kp = 0.0, kd = 0.0;
  double leg_stiffness = 0.0, leg_damping = 0.0, swing_leg_damping = 0.0;
};

struct RobotDescription {
  std::string file;  // the description's path (as given, normalised)
  std::string name;
  std::string model;  // resolved against the description's folder
  std::string floor_geom = "floor";
  std::string base_body;
  std::string foot_body[2];  // left, right
  SoleSource sole = SoleSource::kMeshBottomFace;
  std::vector<std::string> leg_joints[2];
  std::vector<std::pair<std::string, double>> half_sitting;
  ServoDescription servo;
  double com_position_feedback = 0.0, com_velocity_feedback = 0.0;  // com_feedback: position, velocity [s]
  double com_height = 0.0;
  double fall_pelvis_height = 0.0;
  int steps_per_sample = 0;
  // The description's canonical text (every field above, the paths resolved): its identity.
  std::string canonical() const;
};

// Throws IoError "robot description FILE: KEY: ..." for a file that cannot be read, a missing or
// unknown key, or a value of the wrong kind.
RobotDescription load_robot_description(const std::string& file);

}  // namespace tubempc
