#include "tubempc/robot/model_fingerprint.hpp"

#include <mujoco/mujoco.h>

#include <fstream>
#include <iterator>
#include <memory>
#include <vector>

#include "tubempc/common/errors.hpp"
#include "tubempc/common/fingerprint.hpp"
#include "mujoco_warnings.hpp"

namespace tubempc {

std::string mujoco_model_fingerprint(const RobotDescription& robot) {
  const std::string where = "robot description " + robot.file + ": ";
  char err[1000] = "";
  mujoco_warnings::install();
  std::unique_ptr<mjModel, void (*)(mjModel*)> m(mj_loadXML(robot.model.c_str(), nullptr, err, sizeof err), mj_deleteModel);
  if (!m) throw IoError(where + "model: " + robot.model + " does not load: " + err);
  std::vector<char> bytes(size_t(mj_sizeModel(m.get())));
  mj_saveModel(m.get(), nullptr, bytes.data(), int(bytes.size()));
  std::uint64_t h = fnv1a(std::string_view(bytes.data(), bytes.size()));
  h = fnv1a(robot.canonical(), h);
  if (!robot.servo.gains_file.empty()) {
    std::ifstream gains(robot.servo.gains_file, std::ios::binary);
    if (!gains) throw IoError(where + "servo.gains_file: " + robot.servo.gains_file + " cannot be read");
    const std::string text((std::istreambuf_iterator<char>(gains)), std::istreambuf_iterator<char>());
    h = fnv1a(text, h);
  }
  return fingerprint_hex(h);
}

}  // namespace tubempc
