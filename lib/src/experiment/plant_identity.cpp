#include "tubempc/experiment/plant_identity.hpp"

#include <sstream>

#include "tubempc/common/errors.hpp"
#include "tubempc/plant/plant_kind.hpp"
#ifdef TUBEMPC_HAVE_ROBOT
#include "tubempc/plant/robot_plant.hpp"
#endif

namespace tubempc {

#ifndef TUBEMPC_HAVE_ROBOT
namespace {
[[noreturn]] void no_mujoco() {
  throw ScenarioError("plant.kind: mujoco: this build of tubempc has no MuJoCo (install libmujoco-dev and configure again)");
}
}  // namespace
#endif

RobotDescription scenario_robot(const GaitScenario& s) {
  if (!s.robot) throw ScenarioError("plant.kind: the scenario is on the LIP, not a robot (plant.kind: mujoco)");
#ifdef TUBEMPC_HAVE_ROBOT
  return scenario_robot_description(s);
#else
  no_mujoco();
#endif
}

double walk_com_height(const GaitScenario& s) {
  if (!s.robot) return s.com_height;
  return s.robot->com_height > 0 ? s.robot->com_height : scenario_robot(s).com_height;
}

std::string plant_identity(const GaitScenario& s, const PlantKindRegistry& plants) {
  std::ostringstream os;
  os.precision(17);
  os << "plant " << s.plant_omega_scale << " tube_omega_error " << (s.tube_omega_error ? *s.tube_omega_error : -1.0)
     << " dcm " << s.dcm_limit[0] << " " << s.dcm_limit[1] << " fall " << s.fall_distance << " rest " << s.start_at_rest
     << "\n";
  os << plants.at(s.plant_kind).identity(s);
  return os.str();
}

}  // namespace tubempc
