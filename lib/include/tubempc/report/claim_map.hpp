// Where a paper claim holds: "under a bounded disturbance the restricted controller keeps
// balance where its nominal counterpart loses it" (Section 2.3, Figures 5, 6 and 8), mapped over
// the disturbance amplitude wbar and a second parameter that decides it (ClaimParameter: the
// sole's half-width, the horizon N, the LQR input weight R, IS-MPC's ZMP-tracking weight beta,
// or the start, 0 on the reference and 1 at rest) for every
// restricted formulation of the registry against its nominal counterpart (Formulation::nominal),
// under one disturbance model (experiment/push.hpp: direction eq17 | eq18 | eq19, a generator),
// or, for direction omega+ | omega-, the relative omega error e as the amplitude: the plant's
// omega* = omega (1 +- e), no push, the tube from the DESIGN §5 bound for e (Figure 6).
// Each cell is classified
//   both       both balanced (gait/balance.hpp)
//   restricted only the restricted one (the claim's case)
//   nominal    only the nominal one (e.g. where the restriction empties: no restricted controller)
//   neither    neither
// and carries the quantity that decides it: the nominal run's minimum polygon margin against
// the restricted controller's tightening at the horizon's end h_{R_N} (the restriction acts
// only where the nominal's ZMP comes closer to the polygon than the tightening).
#pragma once

#include <string>
#include <vector>

#include "tubempc/experiment/gait_experiment.hpp"
#include "tubempc/io/files.hpp"

namespace tubempc {

enum class ClaimClass { kBoth = 0, kRestrictedOnly = 1, kNominalOnly = 2, kNeither = 3 };

// The second axis of a map: "half_width" (m), "horizon" (N), "input_weight" (the LQR's R),
// "tracking_weight" (beta), "start" (0: on the reference, 1: at rest).
struct ClaimParameter {
  std::string name = "half_width";
  std::vector<double> values;
  std::string label() const;  // the axis title
  // The scenario with the parameter set to v. InvalidValueError naming the parameter otherwise.
  void apply(double v, GaitScenario* s) const;
};
const char* to_string(ClaimClass c);
// The gnuplot palette of the four classes on cbrange [-0.5:3.5]: one flat colour per class
// (a palette given at 0, 1, 2, 3 alone would blend neighbouring classes' colours).
inline constexpr const char* kClaimClassPalette =
    "set palette defined (-0.5 '#9ecae1', 0.5 '#9ecae1', 0.5 '#31a354', 1.5 '#31a354', 1.5 '#fdae6b', 2.5 '#fdae6b', "
    "2.5 '#de2d26', 3.5 '#de2d26')\n";

struct ClaimCell {
  std::string restricted, nominal;  // registry keys
  double wbar = 0.0, value = 0.0;  // the amplitude and the second parameter's value
  bool restricted_built = false;    // false: the restriction is empty
  bool restricted_balanced = false, nominal_balanced = false;
  double nominal_min_margin = 0.0;  // m
  double restricted_min_margin = 0.0;
  ClaimClass cls = ClaimClass::kNeither;
};

struct ClaimMap {
  std::string direction, generator;
  std::vector<double> wbar;
  ClaimParameter parameter;
  std::vector<std::pair<std::string, std::string>> pairs;  // (restricted, nominal)
  std::vector<ClaimCell> cells;  // pair-major, then the parameter's value, then wbar
  CsvTable to_csv(const FormulationRegistry& registry) const;
  // One sentence per pair: where the claim holds (counts and ranges) and the deciding quantity.
  std::string summary(const FormulationRegistry& registry) const;
  // A gnuplot body: one panel per pair, cells coloured by class.
  std::string gnuplot(const std::string& csv_name, const std::string& title, const FormulationRegistry& registry) const;
};

// The map on the scenario's plan and parameters (its disturbance replaced by the push; the
// parameter replaced per cell). `threads` 0: the machine's cores.
ClaimMap claim_map(const GaitScenario& base, const std::string& direction, const std::string& generator,
                   const std::vector<double>& wbar, const ClaimParameter& parameter, int threads = 0,
                   const FormulationRegistry& registry = default_formulations());

}  // namespace tubempc
