// The compensated MPC (DESIGN §9): the nominal MPC, the observer's estimate held over the horizon
// and removed by CompensatedAxis.
#include "compensated_parts.hpp"

namespace tubempc {

Formulation compensated_mpc_formulation() {
  Formulation f;
  f.key = "compensated-mpc";
  f.label = "compensated MPC";
  f.description = "LQR pre-stabilised MPC predicting with the observed disturbance held over the horizon, ZMP bounds not tightened";
  f.nominal = "";
  return compensated_formulation(nominal_mpc_formulation(), f);
}

}  // namespace tubempc
