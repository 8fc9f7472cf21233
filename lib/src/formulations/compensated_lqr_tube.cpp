// The compensated LQR tube (DESIGN §9): the LQR tube, its reachable sets built for W~, the
// observer's estimate held over the horizon and removed by CompensatedAxis.
#include "compensated_parts.hpp"

namespace tubempc {

Formulation compensated_lqr_tube_formulation() {
  Formulation f;
  f.key = "compensated-lqr-tube";
  f.label = "compensated LQR tube";
  f.description = "LQR pre-stabilised MPC with the observed disturbance held, ZMP bounds tightened by the reachable sets of the deviation W~";
  f.nominal = "compensated-mpc";
  return compensated_formulation(lqr_tube_formulation(), f);
}

}  // namespace tubempc
