// The nominal MPC: the LQR-pre-stabilised gait MPC of paper Sec. 3 with the ZMP bounds not
// tightened (u = F e + u_ref + c, cost sum Psi c^2, box_lower <= z <= box_upper).
#include "tubempc/formulations/formulation.hpp"

namespace tubempc {

Formulation nominal_mpc_formulation() {
  Formulation f;
  f.key = "nominal-mpc";
  f.label = "nominal MPC";
  f.description = "LQR pre-stabilised MPC, ZMP bounds not tightened";
  f.source = "paper Sec. 3 without the restriction";
  f.restricted = false;
  f.make_axis = [](const FormulationInputs& in) -> std::unique_ptr<GaitAxisController> {
    LqrTubeOptions o = in.lqr;
    o.horizon = in.plan.horizon;
    o.restriction = false;
    return std::make_unique<LqrTubeAxis>(in.plan, in.axis, in.omega, in.disturbance, o);
  };
  return f;
}

}  // namespace tubempc
