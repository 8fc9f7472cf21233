#include "tubempc/plant/plant_kind.hpp"

#include "tubempc/common/errors.hpp"
#include "tubempc/common/keyed_entries.hpp"

namespace tubempc {

#define TUBEMPC_PLANT_KIND(name) PlantKind name##_plant_kind();
#include "builtin.def"
#undef TUBEMPC_PLANT_KIND

#ifndef TUBEMPC_HAVE_ROBOT
// A build without MuJoCo knows the key and refuses it with what to do.
PlantKind mujoco_plant_kind() {
  PlantKind k;
  k.key = "mujoco";
  k.description = "the multibody humanoid in MuJoCo (not in this build)";
  k.own_disturbance = "the robot's disturbance and omega* are its own; a push is plant.push";
  auto refuse = [](const GaitScenario&) -> std::string {
    throw ScenarioError("plant.kind: mujoco: this build of tubempc has no MuJoCo (install libmujoco-dev and configure again)");
  };
  k.identity = refuse;
  k.make = [refuse](const GaitScenario& s) -> PlantSetup {
    refuse(s);
    return {};
  };
  return k;
}
#endif

bool PlantKind::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (const std::string k = registry_key_problem(key); !k.empty()) return fail(k);
  if (description.empty()) return fail("plant kind '" + key + "' has no description");
  if (!identity) return fail("plant kind '" + key + "' has no identity");
  if (!make) return fail("plant kind '" + key + "' has no factory (make)");
  return true;
}

void PlantKindRegistry::add(PlantKind k) { add_keyed(&entries_, std::move(k), "PlantKindRegistry"); }

const PlantKind* PlantKindRegistry::find(const std::string& key) const { return find_keyed(entries_, key); }

const PlantKind& PlantKindRegistry::at(const std::string& key) const {
  if (const PlantKind* k = find(key)) return *k;
  throw ScenarioError("plant.kind: '" + key + "' is not one of " + keys());
}

std::string PlantKindRegistry::keys(const std::string& separator) const { return joined_keys(entries_, separator); }

void check_draws_scenario_disturbance(const GaitScenario& s, const std::string& what, const PlantKindRegistry& kinds) {
  const PlantKind& k = kinds.at(s.plant_kind);
  if (!k.own_disturbance.empty()) throw InvalidValueError(what + ": not for plant.kind: " + k.key + ": " + k.own_disturbance);
}

const PlantKindRegistry& default_plant_kinds() {
  static const PlantKindRegistry registry = [] {
    PlantKindRegistry r;
#define TUBEMPC_PLANT_KIND(name) r.add(name##_plant_kind());
#include "builtin.def"
#undef TUBEMPC_PLANT_KIND
    return r;
  }();
  return registry;
}

}  // namespace tubempc
