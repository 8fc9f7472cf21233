// The identity of a MuJoCo plant as it is simulated:
//   fingerprint = FNV-1a( mj_saveModel(mj_loadXML(model)) ) continued over the description's
//   canonical text (robot/robot_description.hpp) and the bytes of its servo.gains_file
// The compiled model's binary holds every array the simulation reads, so an edit of the MJCF, of
// any file it includes or of a mesh it loads changes the fingerprint, and an edit that does not
// change the compiled model (a comment, a reformatting) does not. Sweep identities take it
// (report/sweep.hpp), so a resumed or merged sweep never reuses a cell of another model.
#pragma once

#include <string>

#include "tubempc/robot/robot_description.hpp"

namespace tubempc {

// 16 hexadecimal digits. Throws IoError naming the description and its key (model, with MuJoCo's
// own error text, when the model does not load; servo.gains_file when it cannot be read).
std::string mujoco_model_fingerprint(const RobotDescription& robot);

}  // namespace tubempc
