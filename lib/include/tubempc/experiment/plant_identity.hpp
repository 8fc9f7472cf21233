// The plant's part of a run's identity: every input of the scenario's plant that can change a
// closed loop, written as text, one field a token, doubles with 17 digits:
//   LIP    omega_scale, the balance limits, start
//   robot  model and pd_gains paths, com_height, command_correction, the push (direction, phase,
//          step, duration, impulse) and the model's fingerprint (robot/model_fingerprint.hpp:
//          the compiled MJCF with its includes and meshes, and the PD-gain file's bytes)
// The sweep identity (report/sweep.hpp) writes it, so an edited push or model file makes a resumed
// sweep redo its cells and a merge refuse shards of another plant.
#pragma once

#include <string>

#include "tubempc/io/gait_scenario.hpp"

namespace tubempc {

// Throws ScenarioError naming plant.model or plant.pd_gains (a model that does not load, with
// MuJoCo's own text; gains that cannot be read) and naming plant.kind in a build without MuJoCo.
std::string plant_identity(const GaitScenario& s);

// A robot's files are the scenario's input: an IoError of loading them (robot/humanoid.hpp,
// robot/model_fingerprint.hpp) as the ScenarioError naming the key (plant.pd_gains for the gain
// file, plant.model for everything else the model loads), so that it exits 2 as bad input.
ScenarioError robot_files_error(const IoError& e);

}  // namespace tubempc
