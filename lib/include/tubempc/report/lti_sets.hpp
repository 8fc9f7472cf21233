// `tubempc sets LTI.yaml`: the restricted output and input bounds Y (-) C R_n and U (-) F R_n for
// n = 0..N (CSV), then the R_inf outer approximation (RKKM05: s, alpha, epsilon, eta, rho(Phi))
// and the limits Y (-) C F_inf, U (-) F F_inf per output and input (empty ones named: lower > upper).
#pragma once

#include <string>
#include <vector>

#include "tubempc/io/scenario.hpp"
#include "tubempc/sets/reachable_sets.hpp"

namespace tubempc {

// The numbers of the report: the restricted bounds (scenario_mpc with the restriction on, no
// terminal set), the pre-stabiliser, the R_inf approximation of x+ = Phi x + D w, w in W, and the
// limits lower + h_F(-a), upper - h_F(a) with a = C_i' (outputs) and F_i' (inputs).
struct LtiSets {
  RestrictedBounds output, input;
  LqrSolution lqr;
  RinfApproximation rinf;
  std::vector<std::pair<double, double>> output_limits, input_limits;
  CsvTable table() const;  // n, y<i>_lower, y<i>_upper, ..., u<i>_lower, u<i>_upper
};
LtiSets lti_sets(const Scenario& scenario);

std::string lti_sets_report(const Scenario& scenario);

}  // namespace tubempc
