// Recursive feasibility, measured (issue 10): Chisci's sufficient condition does not hold for
// the IS-MPC tube (the open loop is unstable), so instead of asserting a guarantee this counts
// how often the QP stays feasible (a) over every sequence of vertex disturbances up to a depth,
// from the reference's state at several samples of the plan, per axis, and (b) along long
// adversarial closed loops.
#pragma once

#include <string>
#include <vector>

#include "tubempc/report/margins.hpp"

namespace tubempc {

struct FeasibilityRates {
  double wbar = 0.0;
  int depth = 0, starts = 0;
  long nodes = 0, infeasible_nodes = 0;   // QPs solved in the vertex trees, infeasible ones
  long sequences = 0, failed_sequences = 0;  // leaves reached / sequences cut by an infeasible QP
  int adversarial_steps = 0, adversarial_infeasible = 0;  // one adversarial closed loop over the plan
  double sequence_rate() const { return sequences + failed_sequences ? double(sequences) / double(sequences + failed_sequences) : 1.0; }
};

// The scenario's formulation and disturbance direction at amplitude wbar (both axes).
// `start_every`: the vertex trees start at samples 0, start_every, 2 start_every, ...
FeasibilityRates recursive_feasibility(const GaitScenario& scenario, double wbar, int depth, int start_every);

}  // namespace tubempc
