// pulse: the vertex `vertex` for pulse_start <= k < pulse_start + pulse_samples, 0 before and
// after (a push of a given duration: the LIP's counterpart of a force on the robot's pelvis; W
// must contain 0).
#include "tubempc/sim/disturbance_source.hpp"

namespace tubempc {

DisturbanceKindSpec pulse_disturbance() {
  DisturbanceKindSpec s;
  s.name = "pulse";
  s.description = "the vertex for pulse_samples samples from pulse_start, 0 otherwise";
  s.keys = {"pulse_start", "pulse_samples"};
  s.needs_zero_in_W = true;
  s.next = [](const DisturbanceDraw& d) -> Eigen::VectorXd {
    if (d.k >= d.options.pulse_start && d.k - d.options.pulse_start < d.options.pulse_samples) return d.vertex(d.options.vertex);
    return Eigen::VectorXd::Zero(d.W.dimension());
  };
  return s;
}

}  // namespace tubempc
