#include "tubempc/experiment/push.hpp"

#include <cmath>

#include "tubempc/common/errors.hpp"

namespace tubempc {

const std::vector<PushDirection>& push_directions() {
  static const std::vector<PushDirection> d{{"eq17", Eigen::Vector3d(0, 1, 0), true},
                                            {"eq18", Eigen::Vector3d(0, 1, 1), true},
                                            {"eq19", Eigen::Vector3d(0, 0.01, 0), false}};
  return d;
}

std::vector<PushGenerator> push_generators() {
  std::vector<PushGenerator> g;
  for (const DisturbanceKindSpec& spec : disturbance_registry().all())
    for (const auto& [name, vertex] : spec.push_rows) g.push_back(PushGenerator{name, DisturbanceKind{spec.name}, vertex});
  return g;
}

std::string push_direction_names() {
  std::string s;
  for (const PushDirection& d : push_directions()) s += (s.empty() ? "" : ", ") + d.name;
  return s;
}

std::string push_generator_names() {
  std::string s;
  for (const PushGenerator& g : push_generators()) s += (s.empty() ? "" : ", ") + g.name;
  return s;
}

const PushDirection& push_direction(const std::string& name, const std::string& field) {
  for (const PushDirection& d : push_directions())
    if (d.name == name) return d;
  throw InvalidValueError(field + ": '" + name + "' is not one of " + push_direction_names());
}

PushGenerator push_generator(const std::string& name, const std::string& field) {
  for (const PushGenerator& g : push_generators())
    if (g.name == name) return g;
  throw InvalidValueError(field + ": '" + name + "' is not one of " + push_generator_names());
}

GaitScenario with_push(const GaitScenario& base, const std::string& direction, const std::string& generator, double wbar,
                       std::uint32_t seed) {
  if (!(std::isfinite(wbar) && wbar >= 0))
    throw InvalidValueError("wbar: the push amplitude must be finite and >= 0, got " + format_double(wbar));
  const PushDirection& d = push_direction(direction);
  const PushGenerator g = push_generator(generator);
  GaitScenario s = base;
  s.D = d.D;
  s.continuous_disturbance = d.continuous;
  s.tube_omega_error.reset();
  for (int a = 0; a < 2; ++a) {
    s.axis[a].lower = -wbar;
    s.axis[a].upper = wbar;
    s.axis[a].generator.kind = g.kind;
    s.axis[a].generator.vertex = g.vertex;
    s.axis[a].generator.seed = axis_seed(seed, a);
  }
  return s;
}

}  // namespace tubempc
