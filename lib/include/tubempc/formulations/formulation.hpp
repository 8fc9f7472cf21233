// One interface for every gait controller formulation (issue 17). A formulation is a key, a
// label, a one-line description, its source, whether it restricts the constraints by the
// scenario's disturbance bound, and a factory
//   make_axis : (sampled plan, axis, omega, W of the axis, the scenario's weights) -> GaitAxisController
// Every tool (compare, margins, sweep, reproduce, run, sets) takes its formulations from a
// FormulationRegistry and sees only the GaitAxisController interface; nothing outside a
// formulation's own file (lib/src/formulations/<key>.cpp) knows its concrete type.
//
// Adding one: copy lib/src/formulations/nominal_is_mpc.cpp to <your_key>.cpp, change the entry,
// and add TUBEMPC_FORMULATION(your_key) to lib/src/formulations/builtin.def (and the file to
// lib/CMakeLists.txt). A registry of your own (FormulationRegistry::add) works with every tool too.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tubempc/gait/is_mpc_gait.hpp"
#include "tubempc/gait/lqr_tube_gait.hpp"
#include "tubempc/observer/disturbance_observer.hpp"

namespace tubempc {

// What a factory is given: the scenario made concrete for one axis.
struct FormulationInputs {
  const SampledPlan& plan;
  int axis = 0;                        // 0: x (sagittal), 1: y (lateral)
  double omega = 0.0;                  // the model's omega = sqrt(g / h)
  const AxisDisturbance& disturbance;  // the tube's W on this axis (with the omega-error term, DESIGN §5)
  const LqrTubeOptions& lqr;           // the scenario's lqr weights (its restriction flag is the factory's to set)
  const IsMpcGaitOptions& is_mpc;      // the scenario's is_mpc weights and tail (likewise)
  const ObserverOptions& observer;     // the scenario's observer (compensated formulations, DESIGN §9)
  // W~, the bound on the deviation w - d^ of the disturbance from the observer's held estimate
  // (tube.deviation, or derived from observer.rate_bound: GaitExperiment): what a compensated
  // restricted formulation tightens by instead of `disturbance`.
  const AxisDisturbance& deviation;
};

struct Formulation {
  std::string key;          // scenario files, sweep grids, CSV: lowercase letters, digits and '-'
  std::string label;        // tables and figure legends
  std::string description;  // one line
  std::string source;       // where the formulation comes from (paper section, public implementation)
  // True: the formulation tightens its constraints by the scenario's disturbance bound, and by the
  // equivalent disturbance of tube.omega_error when the scenario states one (a compensated one: by
  // the deviation bound W~); false: it ignores both.
  bool restricted = false;
  // True: the formulation observes the disturbance and compensates its estimate (CompensatedAxis);
  // `uncompensated` is then the key of the same controller without the observer (claim maps and
  // margins set the two side by side).
  bool compensated = false;
  std::string uncompensated;
  // The key of the same controller without its restriction ("" when this one is nominal or has
  // none): `run --nominal`, and `sets` where the restriction is empty.
  std::string nominal;
  std::function<std::unique_ptr<GaitAxisController>(const FormulationInputs&)> make_axis;
  // Optional: an exact check of the axis's restriction (one line for `tubempc sets`).
  std::function<std::string(const GaitAxisController&, const AxisDisturbance&)> exact_check;
  bool IsValid(std::string* why) const;
};

class FormulationRegistry {
 public:
  // Throws InvalidValueError naming the key: an invalid entry or a key already registered.
  void add(Formulation f);
  const std::vector<Formulation>& all() const { return entries_; }
  size_t size() const { return entries_.size(); }
  // nullptr when absent.
  const Formulation* find(const std::string& key) const;
  // Throws ScenarioError "<field>: 'KEY' is not one of k1, k2, ...".
  const Formulation& at(const std::string& key, const std::string& field = "formulation") const;
  // The key of `key`'s nominal counterpart (Formulation::nominal), or `key` itself when it has
  // none. Throws as at().
  const std::string& nominal_of(const std::string& key) const;
  // The position of `key` (its code in numeric CSV columns), -1 when absent.
  int index_of(const std::string& key) const;
  std::string keys(const std::string& separator = ", ") const;
  // "key: label — description" per line (the help texts).
  std::string describe() const;

 private:
  std::vector<Formulation> entries_;
};

// The built-in formulations (lib/src/formulations/builtin.def), in their table order.
const FormulationRegistry& default_formulations();

}  // namespace tubempc
