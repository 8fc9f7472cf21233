// The compensated LQR tube (DESIGN §9): the observer's estimate held over the horizon and removed by
// CompensatedAxis; the inner LqrTubeAxis tightens by W~ (FormulationInputs::deviation).
#include "compensated_parts.hpp"

namespace tubempc {

Formulation compensated_lqr_tube_formulation() {
  Formulation f;
  f.key = "compensated-lqr-tube";
  f.label = "compensated LQR tube";
  f.description = "LQR pre-stabilised MPC with the observed disturbance held, ZMP bounds tightened by the reachable sets of the deviation W~";
  f.source = "Smaldone et al., robust IS-MPC for HRP-4 (its Controller.cpp: a Luenberger observer on CoM and ZMP); DESIGN §9";
  f.restricted = true;
  f.compensated = true;
  f.uncompensated = "lqr-tube";
  f.nominal = "compensated-mpc";
  f.make_axis = [](const FormulationInputs& in) -> std::unique_ptr<GaitAxisController> {
    LqrTubeOptions o = in.lqr;
    o.horizon = in.plan.horizon;
    o.restriction = true;
    return compensated(std::make_unique<LqrTubeAxis>(in.plan, in.axis, in.omega, in.deviation, o), in);
  };
  return f;
}

}  // namespace tubempc
