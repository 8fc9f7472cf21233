// The log of a closed loop in `tubempc simulate-log`'s format (fit/gait_log.hpp), what `tubempc
// fit` reads: per logged sample t, the measured CoM, ZMP and CoM velocity (GaitStepLog::x), the
// median interval of t. A robot's run writes it as robot_log.csv.
#pragma once

#include "tubempc/fit/gait_log.hpp"
#include "tubempc/gait/gait_loop.hpp"

namespace tubempc {

GaitLog gait_log_of_run(const GaitRunResult& run);

}  // namespace tubempc
