// random: uniform in W, from std::mt19937(seed), one draw per component and sample.
#include "tubempc/sim/disturbance_source.hpp"

namespace tubempc {

DisturbanceKindSpec random_disturbance() {
  DisturbanceKindSpec s;
  s.name = "random";
  s.description = "uniform in W (std::mt19937 of the seed)";
  s.seeded = true;
  s.push_rows = {{"random", 0}};
  s.next = [](const DisturbanceDraw& d) {
    Eigen::VectorXd w(d.W.dimension());
    for (Eigen::Index i = 0; i < w.size(); ++i) w(i) = std::uniform_real_distribution<double>(d.W.lower()(i), d.W.upper()(i))(d.rng);
    return w;
  };
  return s;
}

}  // namespace tubempc
