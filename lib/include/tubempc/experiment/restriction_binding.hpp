// How often a restriction binds in a closed-loop run: does the tube act on this run at all?
// At sample k and axis a, with x the state the controllers stepped on (GaitStepLog::seen), the
// restricted formulation's QP P_r = restricted.condensed_qp(k, x) and its nominal counterpart's
// P_n = nominal.condensed_qp(k, x) are solved afresh (the dense active-set solver). The two share
// their variables and rows; a row is RESTRICTED where its bounds differ (l_r > l_n or u_r < u_n).
// The restriction binds at (k, a) when both hold:
//   a restricted row is active at the restricted optimum z_r:  A_i z_r = l_r,i or u_r,i (to tol);
//   the nominal optimum z_n crosses a restricted bound:       A_i z_n < l_r,i - tol or > u_r,i + tol,
// tol = 1e-7 max(1, |bound|): without the restriction the plan would have gone where the tube
// forbids, and with it the plan is held at the tube's edge. A sample counts once when it binds on
// either axis. A restriction that never binds cannot tell a tube from no tube on that run.
// The two conditions coincide on strictly convex QPs (every formulation's), but for ties within
// tol: when z_n crosses a restricted bound, z_r != z_n and some restricted row is active at z_r
// (else z_r would be optimal for the rows the two share, hence z_n); when it does not, z_n is
// feasible for P_r and z_r = z_n, active on a restricted row only if z_n lies on its bound. So
// binding = restricted_active = nominal_crosses but for such ties (measured: equal in every one of
// the 1344 counts the committed reports and docs print).
#pragma once

#include <string>
#include <vector>

#include "tubempc/experiment/gait_experiment.hpp"

namespace tubempc {

struct RestrictionBinding {
  int samples = 0;               // logged samples examined
  int binding = 0;               // samples where the restriction binds (either axis)
  int binding_axis[2] = {0, 0};  // per axis
  int restricted_active = 0;     // samples with a restricted row active at z_r (either axis)
  int nominal_crosses = 0;       // samples where z_n crosses a restricted bound (either axis)
  int unsolved = 0;              // (sample, axis) pairs where either QP was not OPTIMAL: not counted
  int restricted_rows = 0;       // restricted rows of the first QP (0: the restriction is empty)
  std::string not_comparable;    // not empty: the two QPs do not share variables and rows (why)
  // Per logged sample, bit a: binds on axis a; bit 2 + a: the nominal plan crosses on axis a.
  std::vector<unsigned char> per_sample;
  std::string to_text() const;   // "binds at 12 of 1111 samples (...)"
};

// `restricted` and `nominal` are the run's experiment and its nominal counterpart's (the same
// scenario with formulation = the registry's nominal key), `run` the restricted experiment's run.
RestrictionBinding restriction_binding(const GaitExperiment& restricted, const GaitExperiment& nominal, const GaitRunResult& run);

}  // namespace tubempc
