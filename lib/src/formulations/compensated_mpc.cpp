// The compensated MPC (DESIGN §9): the observer's estimate held over the horizon and removed by
// CompensatedAxis; the inner LqrTubeAxis tightens by nothing (the nominal counterpart).
#include "compensated_parts.hpp"

namespace tubempc {

Formulation compensated_mpc_formulation() {
  Formulation f;
  f.key = "compensated-mpc";
  f.label = "compensated MPC";
  f.description = "LQR pre-stabilised MPC predicting with the observed disturbance held over the horizon, ZMP bounds not tightened";
  f.source = "Smaldone et al., robust IS-MPC for HRP-4 (its Controller.cpp: a Luenberger observer on CoM and ZMP); DESIGN §9";
  f.restricted = false;
  f.compensated = true;
  f.uncompensated = "nominal-mpc";
  f.nominal = "";
  f.make_axis = [](const FormulationInputs& in) -> std::unique_ptr<GaitAxisController> {
    LqrTubeOptions o = in.lqr;
    o.horizon = in.plan.horizon;
    o.restriction = false;
    return compensated(std::make_unique<LqrTubeAxis>(in.plan, in.axis, in.omega, in.disturbance, o), in);
  };
  return f;
}

}  // namespace tubempc
