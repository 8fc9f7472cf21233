// IS-MPC with a linearly shrinking ZMP box: the constraint restriction of the public robust
// IS-MPC for HRP-4 (FilippoSmald1/HRP4-Robust-ISMPC at 81e149f, MPCSolver.cpp:124 and 255-257;
// Smaldone et al., ICRA 2020). Each bound of prediction step n moves in by
//   t(n) = s n / N,  n = 0..N,  s = (0.08 - 0.04) / 2 = 0.02 m,
// that implementation's ZMP square of side 0.08 m shrinking linearly to side 0.04 m over the
// horizon. t(n) does not depend on the disturbance bound: the formulation is not `restricted` in
// the registry's sense, and its conservatism against the reachable-set restriction is the
// mean-width column of `tubempc compare`.
#include "tubempc/formulations/formulation.hpp"

namespace tubempc {

inline constexpr double kShrinkingBoxShrink = 0.02;  // m per side at n = N

Formulation shrinking_box_is_mpc_formulation() {
  Formulation f;
  f.key = "shrinking-box-is-mpc";
  f.label = "shrinking-box IS-MPC";
  f.description = "IS-MPC, each ZMP bound moved in linearly with the prediction step, by 0.02 m at n = N";
  f.source = "robust IS-MPC for HRP-4 (Smaldone et al. 2020; FilippoSmald1/HRP4-Robust-ISMPC)";
  f.restricted = false;
  f.nominal = "nominal-is-mpc";
  f.make_axis = [](const FormulationInputs& in) -> std::unique_ptr<GaitAxisController> {
    IsMpcGaitOptions o = in.is_mpc;
    o.horizon = in.plan.horizon;
    return std::make_unique<IsMpcAxis>(in.plan, in.axis, in.omega, o,
                                       linear_is_mpc_restriction(kShrinkingBoxShrink, o.horizon, axis_schedule(in.plan, in.axis), in.plan.dt));
  };
  return f;
}

}  // namespace tubempc
