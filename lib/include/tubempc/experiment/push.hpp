// The disturbance a robustness study applies, one table for margins and sweep: a direction
//   eq17  D = [0; 1; 0] in continuous time (a push on xdot_c, paper eq. 17),
//   eq18  D = [0; 1; 1] in continuous time (eq. 18),
//   eq19  D = [0; 0.01; 0] in discrete time (eq. 19, the paper's Section 3 setting),
// a generator on W = [-wbar, wbar] (both axes): the rows the registered generators give
// (sim/disturbance_registry.hpp, DisturbanceKindSpec::push_rows); the built-ins':
//   constant+ / constant-   the upper / lower vertex at every sample,
//   flip                    the vertices in turn, a sign flip every sample (w_k = +wbar for odd k;
//                           sim/disturbance_source.hpp says why it is close to no disturbance),
//   random                  uniform on W (x: seed s, y: seed 1000 + s),
//   adversarial             the vertex that drives the DCM furthest from the reference's (one step ahead),
// and the amplitude wbar.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tubempc/io/gait_scenario.hpp"

namespace tubempc {

struct PushDirection {
  std::string name;
  Eigen::Vector3d D;
  bool continuous = true;
};
const std::vector<PushDirection>& push_directions();

struct PushGenerator {
  std::string name;
  DisturbanceKind kind = DisturbanceKind::kZero;
  int vertex = 0;  // bit 0: the upper vertex
};
std::vector<PushGenerator> push_generators();

// "eq17, eq18, eq19" and "constant+, constant-, flip, random, adversarial".
std::string push_direction_names();
std::string push_generator_names();
// Throws InvalidValueError naming `field` and the value for an unknown name.
const PushDirection& push_direction(const std::string& name, const std::string& field = "direction");
PushGenerator push_generator(const std::string& name, const std::string& field = "generator");

// The scenario with its disturbance model replaced by the push on both axes: D, W, the generators,
// and no tube.omega_error term (the push is the whole disturbance; the plant's omega* is kept).
GaitScenario with_push(const GaitScenario& base, const std::string& direction, const std::string& generator, double wbar,
                       std::uint32_t seed = 1);

}  // namespace tubempc
