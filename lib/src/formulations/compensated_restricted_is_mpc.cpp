// The compensated restricted IS-MPC (DESIGN §9): the observer's estimate held over the horizon and removed by
// CompensatedAxis; the inner IsMpcAxis tightens by W~ (FormulationInputs::deviation).
#include "compensated_parts.hpp"

namespace tubempc {

Formulation compensated_restricted_is_mpc_formulation() {
  Formulation f;
  f.key = "compensated-restricted-is-mpc";
  f.label = "compensated restricted IS-MPC";
  f.description = "IS-MPC with the observed disturbance held, ZMP bounds tightened by the open-loop reachable sets of the deviation W~ with the hold rule";
  f.source = "Smaldone et al., robust IS-MPC for HRP-4 (its Controller.cpp: a Luenberger observer on CoM and ZMP); DESIGN §9";
  f.restricted = true;
  f.compensated = true;
  f.uncompensated = "restricted-is-mpc";
  f.nominal = "compensated-is-mpc";
  f.make_axis = [](const FormulationInputs& in) -> std::unique_ptr<GaitAxisController> {
    IsMpcGaitOptions o = in.is_mpc;
    o.horizon = in.plan.horizon;
    o.restriction = true;
    return compensated(std::make_unique<IsMpcAxis>(in.plan, in.axis, in.omega, in.deviation, o), in);
  };
  return f;
}

}  // namespace tubempc
