// A log a walking robot would write, made from a simulated closed loop (the format of
// fit/gait_log.hpp): what the identification of `tubempc fit` is tested on.
#pragma once

#include <cstdint>
#include <string>

#include "tubempc/fit/gait_log.hpp"
#include "tubempc/gait/gait_loop.hpp"

namespace tubempc {

// A synthetic log from a simulated walk (the project's own simulator, known omega*): the true
// CoM, ZMP and CoM velocity of each sample plus Gaussian noise, and outliers (a sample's CoM or
// ZMP on one axis displaced by +-outlier_size) in a fraction of the samples.
struct LogNoise {
  double position_sigma = 0.001;  // m, CoM and ZMP
  double velocity_sigma = 0.01;   // m/s
  double outlier_fraction = 0.0;
  double outlier_size = 0.1;      // m (the one default: the CLI and Python take theirs from here)
  bool velocity = true;           // log com_vx, com_vy
  std::uint32_t seed = 1;
  bool IsValid(std::string* why) const;
};
GaitLog make_gait_log(const GaitRunResult& run, const LogNoise& noise);

}  // namespace tubempc
