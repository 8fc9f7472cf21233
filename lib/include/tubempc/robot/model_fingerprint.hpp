// The identity of a MuJoCo plant as it is simulated:
//   fingerprint = FNV-1a( mj_saveModel(mj_loadXML(model)) ) continued over the bytes of pd_gains
// The compiled model's binary holds every array the simulation reads, so an edit of the MJCF, of
// any file it includes or of a mesh it loads changes the fingerprint, and an edit that does not
// change the compiled model (a comment, a reformatting) does not. Sweep identities take it
// (report/sweep.hpp), so a resumed or merged sweep never reuses a cell of another model.
#pragma once

#include <string>

namespace tubempc {

// 16 hexadecimal digits. Throws IoError naming the file, with MuJoCo's own error text, when the
// model does not load, and naming pd_gains when it cannot be read.
std::string mujoco_model_fingerprint(const std::string& model, const std::string& pd_gains);

}  // namespace tubempc
