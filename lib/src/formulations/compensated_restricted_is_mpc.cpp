// The compensated restricted IS-MPC (DESIGN §9): the restricted IS-MPC, its reachable sets built
// for W~, the observer's estimate held over the horizon and removed by CompensatedAxis.
#include "compensated_parts.hpp"

namespace tubempc {

Formulation compensated_restricted_is_mpc_formulation() {
  Formulation f;
  f.key = "compensated-restricted-is-mpc";
  f.label = "compensated restricted IS-MPC";
  f.description = "IS-MPC with the observed disturbance held, ZMP bounds tightened by the open-loop reachable sets of the deviation W~ with the hold rule";
  f.nominal = "compensated-is-mpc";
  return compensated_formulation(restricted_is_mpc_formulation(), f);
}

}  // namespace tubempc
