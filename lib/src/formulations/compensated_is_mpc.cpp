// The compensated IS-MPC (DESIGN §9): the nominal IS-MPC, the observer's estimate held over the horizon
// and removed by CompensatedAxis.
#include "compensated_parts.hpp"

namespace tubempc {

Formulation compensated_is_mpc_formulation() {
  Formulation f;
  f.key = "compensated-is-mpc";
  f.label = "compensated IS-MPC";
  f.description = "IS-MPC with the observed disturbance held over the horizon and in its stability constraint, ZMP bounds not tightened";
  f.nominal = "";
  return compensated_formulation(nominal_is_mpc_formulation(), f);
}

}  // namespace tubempc
