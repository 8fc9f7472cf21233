// MuJoCo's warnings, kept by tubempc instead of MuJoCo's default handler (which prints them and
// appends them to MUJOCO_LOG.TXT in the working directory): the handler keeps the last warning of
// the calling thread, which the humanoid reports when the simulation diverged (humanoid.hpp:
// divergence()). Installed by every robot-module entry that loads a model.
#pragma once

#include <mujoco/mujoco.h>

#include <string>

namespace tubempc::mujoco_warnings {

inline std::string& last() {
  thread_local std::string text;
  return text;
}

inline void keep(const char* message) { last() = message ? message : ""; }

inline void install() { mju_user_warning = &keep; }

}  // namespace tubempc::mujoco_warnings
