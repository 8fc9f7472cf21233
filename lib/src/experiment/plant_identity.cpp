#include "tubempc/experiment/plant_identity.hpp"

#include <sstream>

#include "tubempc/common/errors.hpp"
#ifdef TUBEMPC_HAVE_ROBOT
#include "tubempc/robot/model_fingerprint.hpp"
#endif

namespace tubempc {

ScenarioError robot_files_error(const IoError& e) {
  const std::string what = e.what();
  return ScenarioError((what.rfind("humanoid PD gains", 0) == 0 ? "plant.pd_gains: " : "plant.model: ") + what);
}

std::string plant_identity(const GaitScenario& s) {
  std::ostringstream os;
  os.precision(17);
  os << "plant " << s.plant_omega_scale << " tube_omega_error " << (s.tube_omega_error ? *s.tube_omega_error : -1.0)
     << " dcm " << s.dcm_limit[0] << " " << s.dcm_limit[1] << " fall " << s.fall_distance << " rest " << s.start_at_rest
     << "\n";
  if (s.robot) {
    const RobotPlantSpec& r = *s.robot;
    os << "robot " << r.model << " " << r.pd_gains << " " << r.com_height << " " << r.command_correction << "\n";
    if (r.push)
      os << "robot push " << r.push->direction << " " << r.push->phase << " " << r.push->step << " " << r.push->duration
         << " " << r.push->impulse << "\n";
    else
      os << "robot push none\n";
#ifdef TUBEMPC_HAVE_ROBOT
    try {
      os << "robot model fingerprint " << mujoco_model_fingerprint(r.model, r.pd_gains) << "\n";
    } catch (const IoError& e) {
      throw robot_files_error(e);
    }
#else
    throw ScenarioError("plant.kind: mujoco: this build of tubempc has no MuJoCo (install libmujoco-dev and configure again)");
#endif
  }
  return os.str();
}

}  // namespace tubempc
