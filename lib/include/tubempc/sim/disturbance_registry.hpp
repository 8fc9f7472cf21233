// The disturbance generators as a registry: w_k = next(draw) in the box W, one generator a file
// (lib/src/sim/disturbances/<name>.cpp, which says what it draws) and one line in
// lib/src/sim/disturbances/builtin.def:
//   zero, constant, flip, random, adversarial, pulse, square.
// Every tool takes the names from here: the YAML's `generator:` keys and their error text, the
// generator's own keys (pulse_start, ...), the CLI's --disturbance help and check, the push
// table's rows (experiment/push.hpp) and Python's set_generator. A generator added at run time
// (disturbance_registry().add(spec), e.g. from a test or a program of your own) is then a name
// like the built-in ones in every one of them.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "tubempc/sets/sets.hpp"

namespace tubempc {

// A generator's registered name.
struct DisturbanceKind {
  std::string name;
  bool operator==(const DisturbanceKind&) const = default;
  // The built-ins' names (the registry holds what they draw).
  static const DisturbanceKind kZero, kConstantVertex, kFlip, kRandom, kAdversarial, kPulse, kSquare;
};
inline const DisturbanceKind DisturbanceKind::kZero{"zero"};
inline const DisturbanceKind DisturbanceKind::kConstantVertex{"constant"};
inline const DisturbanceKind DisturbanceKind::kFlip{"flip"};
inline const DisturbanceKind DisturbanceKind::kRandom{"random"};
inline const DisturbanceKind DisturbanceKind::kAdversarial{"adversarial"};
inline const DisturbanceKind DisturbanceKind::kPulse{"pulse"};
inline const DisturbanceKind DisturbanceKind::kSquare{"square"};
inline const char* to_string(const DisturbanceKind& k) { return k.name.c_str(); }

struct DisturbanceOptions;

// Vertex `index` of the box W: bit i selects upper_i.
Eigen::VectorXd box_vertex(const Box& W, int index);

// What a generator sees at sample k.
struct DisturbanceDraw {
  const Box& W;
  int k = 0;
  const DisturbanceOptions& options;
  std::mt19937& rng;  // seeded with options.seed at the generator's construction
  // The loop's one-step-ahead badness of a w (the adversary's objective; sim/disturbance_source.hpp).
  const std::function<double(const Eigen::VectorXd& w)>& badness;
  Eigen::VectorXd vertex(int index) const { return box_vertex(W, index); }
};

struct DisturbanceKindSpec {
  std::string name;         // the YAML's generator: NAME
  std::string description;  // one line, for --help
  std::vector<std::string> keys;  // the DisturbanceOptions keys of its own (pulse_start, ...)
  bool needs_zero_in_W = false;   // it returns 0 at some samples (pulse): W must contain 0
  bool seeded = false;            // its draws depend on the seed (margins averages over seeds)
  // Its rows of the push table (experiment/push.hpp): name and vertex (bit 0: upper).
  std::vector<std::pair<std::string, int>> push_rows;
  std::function<Eigen::VectorXd(const DisturbanceDraw&)> next;
};

class DisturbanceRegistry {
 public:
  // Throws InvalidValueError for an empty or taken name or a spec without next().
  void add(DisturbanceKindSpec spec);
  const DisturbanceKindSpec* find(const std::string& name) const;
  // Throws InvalidValueError "disturbance 'NAME' is not one of zero, constant, ...".
  const DisturbanceKindSpec& at(const std::string& name) const;
  const std::vector<DisturbanceKindSpec>& all() const { return specs_; }
  std::vector<std::string> names() const;
  // The position of `name` in the table (CSV legends: zero 0, constant 1, flip 2, random 3,
  // adversarial 4, pulse 5, square 6, then the added ones); InvalidValueError as at().
  int index_of(const std::string& name) const;
  std::string names_text() const;  // "zero, constant, flip, ..."

 private:
  std::vector<DisturbanceKindSpec> specs_;
};

// The process's registry: the built-ins of builtin.def, in that order, then whatever was added.
DisturbanceRegistry& disturbance_registry();

// The kind named `s` (registry().at; the old name 'alternating' is refused with its successor).
DisturbanceKind parse_disturbance_kind(const std::string& s);

}  // namespace tubempc
