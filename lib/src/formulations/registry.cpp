#include <sstream>

#include "tubempc/common/errors.hpp"
#include "tubempc/common/keyed_entries.hpp"
#include "tubempc/formulations/formulation.hpp"

namespace tubempc {

#define TUBEMPC_FORMULATION(name) Formulation name##_formulation();
#include "builtin.def"
#undef TUBEMPC_FORMULATION

bool Formulation::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (const std::string k = registry_key_problem(key); !k.empty()) return fail(k);
  if (label.empty()) return fail("formulation '" + key + "' has no label");
  if (description.empty()) return fail("formulation '" + key + "' has no description");
  if (!make_axis) return fail("formulation '" + key + "' has no factory (make_axis)");
  if (compensated != !uncompensated.empty())
    return fail("formulation '" + key + "': a compensated formulation names its uncompensated counterpart, and only it");
  return true;
}

void FormulationRegistry::add(Formulation f) { add_keyed(&entries_, std::move(f), "FormulationRegistry"); }

const Formulation* FormulationRegistry::find(const std::string& key) const { return find_keyed(entries_, key); }

const Formulation& FormulationRegistry::at(const std::string& key, const std::string& field) const {
  if (const Formulation* f = find(key)) return *f;
  throw ScenarioError(field + ": '" + key + "' is not one of " + keys());
}

const std::string& FormulationRegistry::nominal_of(const std::string& key) const {
  const Formulation& f = at(key);
  return f.nominal.empty() ? f.key : f.nominal;
}

int FormulationRegistry::index_of(const std::string& key) const {
  for (size_t i = 0; i < entries_.size(); ++i)
    if (entries_[i].key == key) return int(i);
  return -1;
}

std::string FormulationRegistry::keys(const std::string& separator) const { return joined_keys(entries_, separator); }

std::string FormulationRegistry::describe() const {
  std::ostringstream os;
  for (const Formulation& f : entries_) os << "  " << f.key << ": " << f.label << " - " << f.description << "\n";
  return os.str();
}

const FormulationRegistry& default_formulations() {
  static const FormulationRegistry registry = [] {
    FormulationRegistry r;
#define TUBEMPC_FORMULATION(name) r.add(name##_formulation());
#include "builtin.def"
#undef TUBEMPC_FORMULATION
    return r;
  }();
  return registry;
}

}  // namespace tubempc
