// constant: the vertex `vertex` of W at every sample (bit i selects upper_i).
#include "tubempc/sim/disturbance_source.hpp"

namespace tubempc {

DisturbanceKindSpec constant_disturbance() {
  DisturbanceKindSpec s;
  s.name = "constant";
  s.description = "the vertex `vertex` of W at every sample";
  s.push_rows = {{"constant+", 1}, {"constant-", 0}};
  s.next = [](const DisturbanceDraw& d) { return d.vertex(d.options.vertex); };
  return s;
}

}  // namespace tubempc
