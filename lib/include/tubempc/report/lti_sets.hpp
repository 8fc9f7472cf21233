// `tubempc sets LTI.yaml`: the restricted output and input bounds Y (-) C R_n and U (-) F R_n for
// n = 0..N (CSV), then the R_inf outer approximation (RKKM05: s, alpha, epsilon, eta, rho(Phi))
// and the limits Y (-) C F_inf, U (-) F F_inf per output and input (empty ones named).
#pragma once

#include <string>

#include "tubempc/io/scenario.hpp"

namespace tubempc {

std::string lti_sets_report(const Scenario& scenario);

}  // namespace tubempc
