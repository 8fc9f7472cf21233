// The compensated IS-MPC (DESIGN §9): the observer's estimate held over the horizon and removed by
// CompensatedAxis; the inner IsMpcAxis tightens by nothing (the nominal counterpart).
#include "compensated_parts.hpp"

namespace tubempc {

Formulation compensated_is_mpc_formulation() {
  Formulation f;
  f.key = "compensated-is-mpc";
  f.label = "compensated IS-MPC";
  f.description = "IS-MPC with the observed disturbance held over the horizon and in its stability constraint, ZMP bounds not tightened";
  f.source = "Smaldone et al., robust IS-MPC for HRP-4 (its Controller.cpp: a Luenberger observer on CoM and ZMP); DESIGN §9";
  f.restricted = false;
  f.compensated = true;
  f.uncompensated = "nominal-is-mpc";
  f.nominal = "";
  f.make_axis = [](const FormulationInputs& in) -> std::unique_ptr<GaitAxisController> {
    IsMpcGaitOptions o = in.is_mpc;
    o.horizon = in.plan.horizon;
    o.restriction = false;
    return compensated(std::make_unique<IsMpcAxis>(in.plan, in.axis, in.omega, in.disturbance, o), in);
  };
  return f;
}

}  // namespace tubempc
