// square: a square wave, the vertex `vertex` for the first half of each period of square_period
// samples, the opposite vertex for the second half. The default period, 200 samples (2 s at
// 10 ms), is two steps of the standard plans: the lateral sway's own period, so each half pushes
// the CoM outward over the foot it swings towards (the resonant, hence the telling, alternation
// for a gait).
#include "tubempc/sim/disturbance_source.hpp"

namespace tubempc {

DisturbanceKindSpec square_disturbance() {
  DisturbanceKindSpec s;
  s.name = "square";
  s.description = "the vertex for half of each square_period samples, its opposite for the other half";
  s.keys = {"square_period"};
  s.next = [](const DisturbanceDraw& d) {
    return d.vertex(d.k % d.options.square_period < d.options.square_period / 2 ? d.options.vertex : ~d.options.vertex);
  };
  return s;
}

}  // namespace tubempc
