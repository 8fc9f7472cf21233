#include "compensated_parts.hpp"

#include "tubempc/gait/compensated_axis.hpp"
#include "tubempc/model/lti_system.hpp"

namespace tubempc {

std::unique_ptr<GaitAxisController> compensated(std::unique_ptr<GaitAxisController> inner, const FormulationInputs& in) {
  const LtiSystem m = lip_discrete_closed_form(in.omega, in.plan.dt, Eigen::MatrixXd(in.disturbance.D));
  return std::make_unique<CompensatedAxis>(std::move(inner), Eigen::Matrix3d(m.A()), Eigen::Vector3d(m.B().col(0)),
                                           in.disturbance.D, in.plan.dt, in.observer);
}

}  // namespace tubempc
