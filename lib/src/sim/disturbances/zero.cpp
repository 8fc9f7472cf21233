// zero: w_k = 0.
#include "tubempc/sim/disturbance_source.hpp"

namespace tubempc {

DisturbanceKindSpec zero_disturbance() {
  DisturbanceKindSpec s;
  s.name = "zero";
  s.description = "w = 0";
  s.next = [](const DisturbanceDraw& d) -> Eigen::VectorXd { return Eigen::VectorXd::Zero(d.W.dimension()); };
  return s;
}

}  // namespace tubempc
