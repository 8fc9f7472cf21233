// The LQR tube (paper Sec. 3, Chisci 2001): u = F e + u_ref + c, the ZMP bound of prediction
// step j tightened by h_{R_j}(+-C'), R_j the reachable sets of the pre-stabilised error dynamics.
#include "tubempc/formulations/formulation.hpp"

namespace tubempc {

Formulation lqr_tube_formulation() {
  Formulation f;
  f.key = "lqr-tube";
  f.label = "LQR tube";
  f.description = "LQR pre-stabilised MPC, ZMP bounds tightened by the closed-loop reachable sets";
  f.source = "paper Sec. 3 (Chisci et al. 2001)";
  f.restricted = true;
  f.nominal = "nominal-mpc";
  f.make_axis = [](const FormulationInputs& in) -> std::unique_ptr<GaitAxisController> {
    LqrTubeOptions o = in.lqr;
    o.horizon = in.plan.horizon;
    o.restriction = true;
    return std::make_unique<LqrTubeAxis>(in.plan, in.axis, in.omega, in.disturbance, o);
  };
  return f;
}

}  // namespace tubempc
