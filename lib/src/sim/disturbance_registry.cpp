#include "tubempc/sim/disturbance_registry.hpp"

#include "tubempc/common/errors.hpp"

namespace tubempc {

#define TUBEMPC_DISTURBANCE(name) DisturbanceKindSpec name##_disturbance();
#include "disturbances/builtin.def"
#undef TUBEMPC_DISTURBANCE

Eigen::VectorXd box_vertex(const Box& W, int index) {
  Eigen::VectorXd v(W.dimension());
  for (Eigen::Index i = 0; i < v.size(); ++i) v(i) = ((index >> i) & 1) ? W.upper()(i) : W.lower()(i);
  return v;
}

void DisturbanceRegistry::add(DisturbanceKindSpec spec) {
  if (spec.name.empty() || spec.name.size() > 64 || spec.name.find_first_of(" \t\n,:") != std::string::npos)
    throw InvalidValueError("disturbance name '" + spec.name + "' must have 1 to 64 characters and no space, comma or colon");
  if (find(spec.name)) throw InvalidValueError("disturbance name '" + spec.name + "' is taken");
  if (!spec.next) throw InvalidValueError("disturbance '" + spec.name + "': next is empty");
  specs_.push_back(std::move(spec));
}

const DisturbanceKindSpec* DisturbanceRegistry::find(const std::string& name) const {
  for (const DisturbanceKindSpec& s : specs_)
    if (s.name == name) return &s;
  return nullptr;
}

const DisturbanceKindSpec& DisturbanceRegistry::at(const std::string& name) const {
  if (const DisturbanceKindSpec* s = find(name)) return *s;
  throw InvalidValueError("disturbance '" + name + "' is not one of " + names_text());
}

int DisturbanceRegistry::index_of(const std::string& name) const {
  return int(&at(name) - specs_.data());
}

std::vector<std::string> DisturbanceRegistry::names() const {
  std::vector<std::string> n;
  for (const DisturbanceKindSpec& s : specs_) n.push_back(s.name);
  return n;
}

std::string DisturbanceRegistry::names_text() const {
  std::string t;
  for (const DisturbanceKindSpec& s : specs_) t += (t.empty() ? "" : ", ") + s.name;
  return t;
}

DisturbanceRegistry& disturbance_registry() {
  static DisturbanceRegistry registry = [] {
    DisturbanceRegistry r;
#define TUBEMPC_DISTURBANCE(name) r.add(name##_disturbance());
#include "disturbances/builtin.def"
#undef TUBEMPC_DISTURBANCE
    return r;
  }();
  return registry;
}

DisturbanceKind parse_disturbance_kind(const std::string& s) {
  if (s == "alternating" && !disturbance_registry().find(s))
    throw InvalidValueError("disturbance 'alternating' is no longer a name: it was a sign flip every sample, now 'flip'; "
                            "'square' alternates with a period (square_period, default two steps)");
  return DisturbanceKind{disturbance_registry().at(s).name};
}

}  // namespace tubempc
