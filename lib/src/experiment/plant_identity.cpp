#include "tubempc/experiment/plant_identity.hpp"

#include <sstream>

#include "tubempc/common/errors.hpp"
#ifdef TUBEMPC_HAVE_ROBOT
#include "tubempc/robot/model_fingerprint.hpp"
#endif

namespace tubempc {

#ifndef TUBEMPC_HAVE_ROBOT
namespace {
[[noreturn]] void no_mujoco() {
  throw ScenarioError("plant.kind: mujoco: this build of tubempc has no MuJoCo (install libmujoco-dev and configure again)");
}
}  // namespace
#endif

ScenarioError robot_files_error(const IoError& e) { return ScenarioError(std::string("plant.robot: ") + e.what()); }

RobotDescription scenario_robot(const GaitScenario& s) {
  if (!s.robot) throw ScenarioError("plant.kind: the scenario is on the LIP, not a robot (plant.kind: mujoco)");
#ifdef TUBEMPC_HAVE_ROBOT
  try {
    return load_robot_description(s.robot->robot);
  } catch (const IoError& e) {
    throw robot_files_error(e);
  }
#else
  no_mujoco();
#endif
}

double walk_com_height(const GaitScenario& s) {
  if (!s.robot) return s.com_height;
  return s.robot->com_height > 0 ? s.robot->com_height : scenario_robot(s).com_height;
}

std::string plant_identity(const GaitScenario& s) {
  std::ostringstream os;
  os.precision(17);
  os << "plant " << s.plant_omega_scale << " tube_omega_error " << (s.tube_omega_error ? *s.tube_omega_error : -1.0)
     << " dcm " << s.dcm_limit[0] << " " << s.dcm_limit[1] << " fall " << s.fall_distance << " rest " << s.start_at_rest
     << "\n";
  if (s.robot) {
    const RobotPlantSpec& r = *s.robot;
    os << "robot " << r.robot << " " << r.com_height << " " << r.command_correction << "\n";
    if (r.zmp_admittance_gain > 0) os << "robot stabiliser " << r.zmp_admittance_gain << " " << r.zmp_admittance_bandwidth << "\n";
    if (r.start_stand > 0) os << "robot start_stand " << r.start_stand << "\n";
    if (r.push)
      os << "robot push " << r.push->direction << " " << r.push->phase << " " << r.push->step << " " << r.push->duration
         << " " << r.push->impulse << "\n";
    else
      os << "robot push none\n";
#ifdef TUBEMPC_HAVE_ROBOT
    try {
      os << "robot fingerprint " << mujoco_model_fingerprint(scenario_robot(s)) << "\n";
    } catch (const IoError& e) {
      throw robot_files_error(e);
    }
#else
    no_mujoco();
#endif
  }
  return os.str();
}

}  // namespace tubempc
