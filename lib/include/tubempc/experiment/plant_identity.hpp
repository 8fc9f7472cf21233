// The plant's part of a run's identity: every input of the scenario's plant that can change a
// closed loop, written as text, one field a token, doubles with 17 digits:
//   every kind  omega_scale, the balance limits, start; then the kind's own (PlantKind::identity):
//   LIP    nothing more
//   robot  the description's path, com_height, command_correction, the stabiliser (when on: its
//          gain and bandwidth), start_stand (when > 0), the push (direction, phase,
//          step, duration, impulse) and the robot's fingerprint (robot/model_fingerprint.hpp:
//          the compiled MJCF with its includes and meshes, the description's every field and
//          the servo gain file's bytes)
// The sweep identity (report/sweep.hpp) writes it, so an edited push, description or model file
// makes a resumed sweep redo its cells and a merge refuse shards of another plant.
#pragma once

#include <string>

#include "tubempc/io/gait_scenario.hpp"
#include "tubempc/plant/plant_kind.hpp"
#include "tubempc/robot/robot_description.hpp"

namespace tubempc {

// Throws ScenarioError naming plant.robot (a description or model that does not load, with the
// description's key and MuJoCo's own text) and naming plant.kind in a build without MuJoCo.
std::string plant_identity(const GaitScenario& s, const PlantKindRegistry& plants = default_plant_kinds());


// The CoM height the robot walks at: plant.com_height when stated, else the robot description's
// (ScenarioError naming plant.robot when it does not load); the model's h on the LIP plant.
double walk_com_height(const GaitScenario& s);

// The robot description of a scenario on the robot (ScenarioError naming plant.robot when it does
// not load, or plant.kind when the scenario is on the LIP or the build has no MuJoCo).
RobotDescription scenario_robot(const GaitScenario& s);

}  // namespace tubempc
