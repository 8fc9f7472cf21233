// The files of one gait run, written into an output folder (staged: OutputDirectory commits them):
//   trajectory.csv, summary.json                      every plant
//   lip_residuals.{csv,json}, lip_residuals_by_phase.json (the disturbance the LIP sees,
//   gait/lip_residual.hpp), landings.csv, joints.csv, contact_forces.csv, robot_log.csv (the
//   log `tubempc fit` reads) and the filmstrip (report/robot_filmstrip.hpp)   the robot
// and the lines `tubempc run` prints about them.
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
