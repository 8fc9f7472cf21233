// flip: the vertex `vertex` at even k, the opposite vertex at odd k: a sign flip every sample for
// a centred W (period 2 samples; for a pendulum of omega = 3.5 1/s sampled at 10 ms nearly no
// disturbance: each pair of samples cancels). It was called "alternating", a name that promised
// more; that name is refused (parse_disturbance_kind).
#include "tubempc/sim/disturbance_source.hpp"

namespace tubempc {

DisturbanceKindSpec flip_disturbance() {
  DisturbanceKindSpec s;
  s.name = "flip";
  s.description = "the vertex and its opposite in turn, a sign flip every sample";
  s.push_rows = {{"flip", 0}};
  s.next = [](const DisturbanceDraw& d) { return d.vertex(d.k % 2 == 0 ? d.options.vertex : ~d.options.vertex); };
  return s;
}

}  // namespace tubempc
