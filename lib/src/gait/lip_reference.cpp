#include "tubempc/gait/lip_reference.hpp"

#include <cmath>
#include <string>

#include "tubempc/common/errors.hpp"
#include "tubempc/common/number_text.hpp"

namespace tubempc {

LipReference lip_reference(double omega, double delta, const Eigen::VectorXd& zmp) {
  if (!(omega > 0) || !std::isfinite(omega)) throw InvalidValueError("lip_reference: omega = " + number_text(omega) + " must be > 0");
  if (!(delta > 0) || !std::isfinite(delta)) throw InvalidValueError("lip_reference: delta = " + number_text(delta) + " must be > 0");
  if (zmp.size() < 2 || !zmp.allFinite()) throw InvalidValueError("lip_reference: the ZMP path needs >= 2 finite samples");
  const Eigen::Index K = zmp.size() - 1;
  LipReference r;
  r.inputs.resize(K);
  for (Eigen::Index k = 0; k < K; ++k) r.inputs(k) = (zmp(k + 1) - zmp(k)) / delta;
  const double decay = std::exp(-omega * delta);
  // Over one sample with x_z = z_k + u tau: x_u(k+1) = (x_u(k) - z_k - u/omega) e^{omega delta} + z_{k+1} + u/omega,
  // inverted (backward, stable): x_u(k) = (x_u(k+1) - z_{k+1} - u/omega) e^{-omega delta} + z_k + u/omega.
  Eigen::VectorXd xu(K + 1), xs(K + 1);
  xu(K) = zmp(K);
  for (Eigen::Index k = K - 1; k >= 0; --k) {
    const double u = r.inputs(k);
    xu(k) = (xu(k + 1) - zmp(k + 1) - u / omega) * decay + zmp(k) + u / omega;
  }
  // x_s(k+1) = (x_s(k) - z_k + u/omega) e^{-omega delta} + z_{k+1} - u/omega (forward, stable).
  xs(0) = zmp(0);
  for (Eigen::Index k = 0; k < K; ++k) {
    const double u = r.inputs(k);
    xs(k + 1) = (xs(k) - zmp(k) + u / omega) * decay + zmp(k + 1) - u / omega;
  }
  r.states.resize(K + 1, 3);
  for (Eigen::Index k = 0; k <= K; ++k) {
    r.states(k, 0) = 0.5 * (xu(k) + xs(k));
    r.states(k, 1) = 0.5 * omega * (xu(k) - xs(k));
    r.states(k, 2) = zmp(k);
  }
  return r;
}

}  // namespace tubempc
