#include "compensated_parts.hpp"

#include "tubempc/gait/compensated_axis.hpp"
#include "tubempc/model/lti_system.hpp"

namespace tubempc {

Formulation compensated_formulation(const Formulation& base, Formulation f) {
  f.source = "Smaldone et al., robust IS-MPC for HRP-4 (its Controller.cpp: a Luenberger observer on CoM and ZMP); DESIGN §9";
  f.restricted = base.restricted;
  f.compensated = true;
  f.uncompensated = base.key;
  f.make_axis = [make_inner = base.make_axis, restricted = base.restricted](const FormulationInputs& in) -> std::unique_ptr<GaitAxisController> {
    // A restricted inner controller tightens by the deviation W~, not by W (DESIGN §9).
    const FormulationInputs inner_in{in.plan, in.axis, in.omega, restricted ? in.deviation : in.disturbance,
                                     in.lqr, in.is_mpc, in.observer, in.deviation};
    const LtiSystem m = lip_discrete_closed_form(in.omega, in.plan.dt, Eigen::MatrixXd(in.disturbance.D));
    return std::make_unique<CompensatedAxis>(make_inner(inner_in), Eigen::Matrix3d(m.A()), Eigen::Vector3d(m.B().col(0)),
                                             in.disturbance.D, in.plan.dt, in.observer);
  };
  return f;
}

}  // namespace tubempc
