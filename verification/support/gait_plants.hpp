// The plant of the gait tests: the exact LIP with omega*, a disturbance W = [-wbar, wbar] on both
// axes through D (discrete), one generator with a vertex per axis, and the DCM limit (both axes).
#pragma once

#include "tubempc/gait/lqr_tube_gait.hpp"
#include "tubempc/gait/gait_loop.hpp"

namespace tubempc::verify {

inline GaitPlant gait_plant(double omega, const Eigen::Vector3d& D, double wbar, DisturbanceKind kind, int vertex_x,
                            int vertex_y, double dcm_limit, std::uint32_t seed = 17) {
  GaitPlant p;
  p.omega = omega;
  p.D = D;
  for (int a = 0; a < 2; ++a) {
    p.w_lower[a] = -wbar;
    p.w_upper[a] = wbar;
    p.disturbance[a].kind = kind;
    p.disturbance[a].seed = seed + std::uint32_t(a);
  }
  p.disturbance[0].vertex = vertex_x;
  p.disturbance[1].vertex = vertex_y;
  p.dcm_limit[0] = p.dcm_limit[1] = dcm_limit;
  return p;
}

}  // namespace tubempc::verify
