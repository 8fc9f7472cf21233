// The nominal IS-MPC (paper Sec. 4, Scianca et al. 2020): ZMP velocities as inputs, the
// stability (boundedness) equality, the ZMP bounds of the plan not tightened; cost sum Psi u^2
// (+ beta sum (z - z_ref)^2 with the scenario's is_mpc.zmp_tracking_weight).
#include "tubempc/formulations/formulation.hpp"

namespace tubempc {

Formulation nominal_is_mpc_formulation() {
  Formulation f;
  f.key = "nominal-is-mpc";
  f.label = "nominal IS-MPC";
  f.description = "IS-MPC with the boundedness constraint, ZMP bounds not tightened";
  f.source = "paper Sec. 4 without the restriction (Scianca et al. 2020)";
  f.restricted = false;
  f.make_axis = [](const FormulationInputs& in) -> std::unique_ptr<GaitAxisController> {
    IsMpcGaitOptions o = in.is_mpc;
    o.horizon = in.plan.horizon;
    return std::make_unique<IsMpcAxis>(in.plan, in.axis, in.omega, o, std::nullopt);
  };
  return f;
}

}  // namespace tubempc
