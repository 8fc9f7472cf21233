#include <cctype>
#include <sstream>

#include "tubempc/common/errors.hpp"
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
  if (key.empty() || key.size() > 64) return fail("key '" + key + "' must have 1 to 64 characters");
  for (char c : key)
    if (!(std::islower(static_cast<unsigned char>(c)) || std::isdigit(static_cast<unsigned char>(c)) || c == '-'))
      return fail("key '" + key + "' may hold lowercase letters, digits and '-' only");
  if (label.empty()) return fail("formulation '" + key + "' has no label");
  if (description.empty()) return fail("formulation '" + key + "' has no description");
  if (!make_axis) return fail("formulation '" + key + "' has no factory (make_axis)");
  if (compensated != !uncompensated.empty())
    return fail("formulation '" + key + "': a compensated formulation names its uncompensated counterpart, and only it");
  return true;
}

void FormulationRegistry::add(Formulation f) {
  std::string why;
  if (!f.IsValid(&why)) throw InvalidValueError("FormulationRegistry::add: " + why);
  if (find(f.key)) throw InvalidValueError("FormulationRegistry::add: the key '" + f.key + "' is registered already");
  entries_.push_back(std::move(f));
}

const Formulation* FormulationRegistry::find(const std::string& key) const {
  for (const Formulation& f : entries_)
    if (f.key == key) return &f;
  return nullptr;
}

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

std::string FormulationRegistry::keys(const std::string& separator) const {
  std::string s;
  for (const Formulation& f : entries_) s += (s.empty() ? "" : separator) + f.key;
  return s;
}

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
