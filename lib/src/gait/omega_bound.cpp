#include "tubempc/gait/omega_bound.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "tubempc/common/errors.hpp"
#include "tubempc/gait/lip_reference.hpp"

namespace tubempc {

OmegaUncertaintyBound omega_uncertainty_bound(const SampledPlan& plan, double omega, double e) {
  if (!(omega > 0) || !(e >= 0) || !(e < 1)) {
    std::ostringstream os;
    os << "omega_uncertainty_bound: omega = " << omega << ", relative_error = " << e << " (need omega > 0, 0 <= e < 1)";
    throw InvalidValueError(os.str());
  }
  OmegaUncertaintyBound b;
  b.omega = omega;
  b.relative_error = e;
  for (int a = 0; a < 2; ++a) {
    const LipReference ref = lip_reference(omega, plan.dt, plan.zmp_reference.col(a));
    b.max_com_zmp_distance = std::max(b.max_com_zmp_distance, (ref.states.col(0) - ref.states.col(2)).cwiseAbs().maxCoeff());
  }
  const double w2 = omega * omega;
  const double lo = omega * (1 - e), hi = omega * (1 + e);
  b.wbar_exact = std::max(std::abs(lo * lo - w2), std::abs(hi * hi - w2)) * b.max_com_zmp_distance;
  b.wbar_first_order = 2.0 * w2 * e * b.max_com_zmp_distance;
  // h = g / omega^2: h*/h = (omega / omega*)^2.
  b.height_relative_exact[0] = 1.0 / ((1 - e) * (1 - e)) - 1.0;
  b.height_relative_exact[1] = 1.0 / ((1 + e) * (1 + e)) - 1.0;
  b.height_relative_first_order = 2.0 * e;
  return b;
}

}  // namespace tubempc
