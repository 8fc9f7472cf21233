#include "tubempc/robot/robot_description.hpp"

#include <filesystem>
#include <sstream>

#include "tubempc/common/errors.hpp"
#include "tubempc/common/number_text.hpp"
#include "tubempc/io/files.hpp"
#include "tubempc/io/yaml_strict.hpp"

namespace tubempc {

const char* to_string(SoleSource s) {
  return s == SoleSource::kMeshBottomFace ? "mesh_bottom_face" : "contact_spheres";
}

std::string RobotDescription::canonical() const {
  std::ostringstream os;
  os.precision(17);
  os << "robot " << name << "\nmodel " << model << "\nfloor_geom " << floor_geom << "\nbase_body " << base_body
     << "\nfeet " << foot_body[0] << " " << foot_body[1] << " " << to_string(sole) << "\n";
  for (int side = 0; side < 2; ++side) {
    os << (side == 0 ? "legs.left" : "legs.right");
    for (const std::string& j : leg_joints[side]) os << " " << j;
    os << "\n";
  }
  os << "half_sitting";
  for (const auto& [joint, q] : half_sitting) os << " " << joint << "=" << q;
  os << "\nservo " << servo.gains_file << " " << servo.kp << " " << servo.kd << " " << servo.leg_stiffness << " "
     << servo.leg_damping << " " << servo.swing_leg_damping << "\ncom_height " << com_height << "\nfall_pelvis_height "
     << fall_pelvis_height << "\nsteps_per_sample " << steps_per_sample << "\n";
  if (com_position_feedback != 0 || com_velocity_feedback != 0)
    os << "com_feedback " << com_position_feedback << " " << com_velocity_feedback << "\n";
  return os.str();
}

namespace {

using namespace yaml_strict;

double positive_number(const YAML::Node& n, const std::string& key) {
  const double v = number(n, key);
  if (!(v > 0 && v < 1e12)) fail(key, "expected a positive number, got " + number_text(v));
  return v;
}

RobotDescription parse(const std::string& text, const std::filesystem::path& file) {
  const YAML::Node root = load_one_document(text, "robot description");
  only_keys(root, "", {"name", "model", "floor_geom", "base_body", "feet", "legs", "half_sitting", "servo", "com_feedback", "com_height",
                       "fall_pelvis_height", "steps_per_sample"});
  const std::filesystem::path base = file.parent_path();
  auto required = [&](const YAML::Node& parent, const char* key, const std::string& path) {
    const YAML::Node n = parent[key];
    if (!n) fail(path, "missing (a robot description needs it)");
    return n;
  };
  RobotDescription d;
  d.file = file.lexically_normal().string();
  d.name = plain_scalar(required(root, "name", "name"), "name", "a name");
  d.model = (base / plain_scalar(required(root, "model", "model"), "model", "a file path")).lexically_normal().string();
  if (root["floor_geom"]) d.floor_geom = word(root["floor_geom"], "floor_geom");
  d.base_body = word(required(root, "base_body", "base_body"), "base_body");
  const YAML::Node feet = required(root, "feet", "feet");
  only_keys(feet, "feet", {"left", "right", "sole"});
  d.foot_body[0] = word(required(feet, "left", "feet.left"), "feet.left");
  d.foot_body[1] = word(required(feet, "right", "feet.right"), "feet.right");
  const std::string sole = word(required(feet, "sole", "feet.sole"), "feet.sole");
  if (sole == "mesh_bottom_face") d.sole = SoleSource::kMeshBottomFace;
  else if (sole == "contact_spheres") d.sole = SoleSource::kContactSpheres;
  else fail("feet.sole", "expected mesh_bottom_face or contact_spheres, got '" + sole + "'");
  const YAML::Node legs = required(root, "legs", "legs");
  only_keys(legs, "legs", {"left", "right"});
  for (int side = 0; side < 2; ++side) {
    const std::string key = side == 0 ? "legs.left" : "legs.right";
    const YAML::Node list = required(legs, side == 0 ? "left" : "right", key);
    if (!list.IsSequence() || list.size() == 0) fail(key, "expected a list of joint names");
    for (std::size_t i = 0; i < list.size(); ++i) d.leg_joints[side].push_back(word(list[i], key + "[" + std::to_string(i) + "]"));
  }
  const YAML::Node posture = required(root, "half_sitting", "half_sitting");
  if (!posture.IsMap()) fail("half_sitting", "expected a mapping joint: angle [rad]");
  for (const auto& kv : posture) {
    const std::string joint = word(kv.first, "half_sitting");
    d.half_sitting.emplace_back(joint, number(kv.second, "half_sitting." + joint));
  }
  const YAML::Node servo = required(root, "servo", "servo");
  only_keys(servo, "servo", {"gains_file", "kp", "kd", "leg_stiffness", "leg_damping", "swing_leg_damping"});
  if (servo["gains_file"]) {
    if (servo["kp"] || servo["kd"]) fail("servo", "give gains_file or kp and kd, not both");
    d.servo.gains_file = (base / plain_scalar(servo["gains_file"], "servo.gains_file", "a file path")).lexically_normal().string();
  } else {
    d.servo.kp = positive_number(required(servo, "kp", "servo.kp"), "servo.kp");
    d.servo.kd = number(required(servo, "kd", "servo.kd"), "servo.kd");
    if (!(d.servo.kd >= 0)) fail("servo.kd", "expected a number >= 0");
  }
  d.servo.leg_stiffness = positive_number(required(servo, "leg_stiffness", "servo.leg_stiffness"), "servo.leg_stiffness");
  d.servo.leg_damping = positive_number(required(servo, "leg_damping", "servo.leg_damping"), "servo.leg_damping");
  d.servo.swing_leg_damping =
      servo["swing_leg_damping"] ? positive_number(servo["swing_leg_damping"], "servo.swing_leg_damping") : d.servo.leg_damping;
  if (const YAML::Node f = root["com_feedback"]) {
    only_keys(f, "com_feedback", {"position", "velocity"});
    if (f["position"]) d.com_position_feedback = number(f["position"], "com_feedback.position");
    if (f["velocity"]) d.com_velocity_feedback = number(f["velocity"], "com_feedback.velocity");
    if (!(d.com_position_feedback >= 0 && d.com_position_feedback <= 10))
      fail("com_feedback.position", "expected a gain in [0, 10], got " + number_text(d.com_position_feedback));
    if (!(d.com_velocity_feedback >= 0 && d.com_velocity_feedback <= 10))
      fail("com_feedback.velocity", "expected s in [0, 10], got " + number_text(d.com_velocity_feedback));
  }
  d.com_height = positive_number(required(root, "com_height", "com_height"), "com_height");
  d.fall_pelvis_height = positive_number(required(root, "fall_pelvis_height", "fall_pelvis_height"), "fall_pelvis_height");
  if (!(d.fall_pelvis_height < d.com_height))
    fail("fall_pelvis_height", "expected a height below com_height (" + number_text(d.com_height) + " m), got " +
                                   number_text(d.fall_pelvis_height));
  d.steps_per_sample = int(integer(required(root, "steps_per_sample", "steps_per_sample"), "steps_per_sample", 1, 100000));
  return d;
}

}  // namespace

RobotDescription load_robot_description(const std::string& file) {
  const std::string where = "robot description " + std::filesystem::path(file).lexically_normal().string();
  std::string text;
  try {
    text = read_file(file);
  } catch (const Error& e) {
    throw IoError(where + ": " + e.what());
  }
  try {
    return parse(text, file);
  } catch (const ScenarioError& e) {
    throw IoError(where + ": " + e.what());
  }
}

}  // namespace tubempc
