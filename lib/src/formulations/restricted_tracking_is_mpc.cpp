// IS-MPC with the ZMP-tracking cost (beta = 100 Psi, tracking_is_mpc.cpp) and the paper's
// reachable-set restriction with the hold rule (restricted_is_mpc.cpp).
#include "is_mpc_parts.hpp"

namespace tubempc {

Formulation restricted_tracking_is_mpc_formulation() {
  Formulation f;
  f.key = "restricted-tracking-is-mpc";
  f.label = "restricted tracking IS-MPC";
  f.description = "IS-MPC with the ZMP-tracking cost (beta = 100 Psi), ZMP bounds tightened as in paper Sec. 4";
  f.source = "paper Sec. 4 restriction on the DIAG-Robotics-Lab/ismpc cost";
  f.restricted = true;
  f.nominal = "tracking-is-mpc";
  f.make_axis = [](const FormulationInputs& in) -> std::unique_ptr<GaitAxisController> {
    IsMpcGaitOptions o = tracking_options(in);
    o.restriction = true;
    return std::make_unique<IsMpcAxis>(in.plan, in.axis, in.omega, in.disturbance, o);
  };
  f.exact_check = certify_reachable_is_mpc;
  return f;
}

}  // namespace tubempc
