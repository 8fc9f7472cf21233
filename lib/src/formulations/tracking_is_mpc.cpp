// IS-MPC with a ZMP-tracking cost, nominal: J = Psi sum u_i^2 + beta sum (z_i - z_ref)^2 with
// beta / Psi = 100, the weights w_u_zmp_velocity = 1 and w_zmp_to_midpoint = 100 of the public
// IS-MPC for HRP-4 (DIAG-Robotics-Lab/ismpc at e70d3a6, ismpc.py:25). Only the ratio decides the
// minimiser, so Psi is the scenario's is_mpc.input_weight and beta = 100 Psi, unless the scenario
// states is_mpc.zmp_tracking_weight (then that beta).
#include "is_mpc_parts.hpp"

namespace tubempc {

IsMpcGaitOptions tracking_options(const FormulationInputs& in) {
  IsMpcGaitOptions o = in.is_mpc;
  o.horizon = in.plan.horizon;
  if (!(o.zmp_tracking_weight > 0)) o.zmp_tracking_weight = kZmpTrackingRatio * o.input_weight;
  return o;
}

Formulation tracking_is_mpc_formulation() {
  Formulation f;
  f.key = "tracking-is-mpc";
  f.label = "tracking IS-MPC";
  f.description = "IS-MPC with the ZMP-tracking cost (beta = 100 Psi), ZMP bounds not tightened";
  f.source = "IS-MPC for HRP-4 (Scianca et al. 2020; DIAG-Robotics-Lab/ismpc, w_zmp_to_midpoint = 100)";
  f.restricted = false;
  f.make_axis = [](const FormulationInputs& in) -> std::unique_ptr<GaitAxisController> {
    return std::make_unique<IsMpcAxis>(in.plan, in.axis, in.omega, tracking_options(in), std::nullopt);
  };
  return f;
}

}  // namespace tubempc
