// adversarial: the vertex that maximises the loop's one-step-ahead badness (ties: the lowest
// vertex index); the loop states what is bad (sim/disturbance_source.hpp).
#include <limits>

#include "tubempc/sim/disturbance_source.hpp"

namespace tubempc {

DisturbanceKindSpec adversarial_disturbance() {
  DisturbanceKindSpec s;
  s.name = "adversarial";
  s.description = "the vertex the loop judges worst one step ahead";
  s.push_rows = {{"adversarial", 0}};
  s.next = [](const DisturbanceDraw& d) {
    double worst = -std::numeric_limits<double>::infinity();
    int arg = 0;
    for (int v = 0; v < (1 << d.W.dimension()); ++v) {
      const double b = d.badness(d.vertex(v));
      if (b > worst) {
        worst = b;
        arg = v;
      }
    }
    return d.vertex(arg);
  };
  return s;
}

}  // namespace tubempc
