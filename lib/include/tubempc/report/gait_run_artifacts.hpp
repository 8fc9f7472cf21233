// The files of one gait run, written into an output folder (staged: OutputDirectory commits them):
// trajectory.csv and summary.json for every plant, then the plant's own (PlantRun::write_artifacts:
// the robot's are listed in plant/robot_plant.hpp), and the lines `tubempc run` prints about them.
#pragma once

#include <string>

#include "tubempc/experiment/gait_experiment.hpp"
#include "tubempc/io/files.hpp"

namespace tubempc {

// `title`: the filmstrip's (the scenario's name); the returned text is the console summary,
// naming the folder's final paths.
std::string write_gait_run_artifacts(OutputDirectory& out, const std::string& title, const GaitExperiment& g,
                                     const GaitRunResult& r);

}  // namespace tubempc
