// The registries keyed by an entry's `key` (formulations/formulation.hpp, plant/plant_kind.hpp)
// share these: a key is 1 to 64 of lowercase letters, digits and '-' (it names the entry in
// scenario files, sweep grids and CSV columns); add checks the entry (T::IsValid) and that its
// key is new; find, the keys joined.
#pragma once

#include <cctype>
#include <string>
#include <utility>
#include <vector>

#include "tubempc/common/errors.hpp"

namespace tubempc {

// "" for a valid key, else what is wrong with it.
inline std::string registry_key_problem(const std::string& key) {
  if (key.empty() || key.size() > 64) return "key '" + key + "' must have 1 to 64 characters";
  for (char c : key)
    if (!(std::islower(static_cast<unsigned char>(c)) || std::isdigit(static_cast<unsigned char>(c)) || c == '-'))
      return "key '" + key + "' may hold lowercase letters, digits and '-' only";
  return "";
}

template <class T>
const T* find_keyed(const std::vector<T>& entries, const std::string& key) {
  for (const T& e : entries)
    if (e.key == key) return &e;
  return nullptr;
}

// Throws InvalidValueError "<registry>::add: ..." for an invalid entry or a key registered already.
template <class T>
void add_keyed(std::vector<T>* entries, T entry, const std::string& registry) {
  std::string why;
  if (!entry.IsValid(&why)) throw InvalidValueError(registry + "::add: " + why);
  if (find_keyed(*entries, entry.key)) throw InvalidValueError(registry + "::add: the key '" + entry.key + "' is registered already");
  entries->push_back(std::move(entry));
}

template <class T>
std::string joined_keys(const std::vector<T>& entries, const std::string& separator) {
  std::string s;
  for (const T& e : entries) s += (s.empty() ? "" : separator) + e.key;
  return s;
}

}  // namespace tubempc
