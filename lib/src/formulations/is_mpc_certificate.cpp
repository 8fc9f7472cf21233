#include "tubempc/formulations/is_mpc_certificate.hpp"

#include "tubempc/model/lti_system.hpp"

namespace tubempc {

RestrictionHorizonReport certify_is_mpc_horizon(const IsMpcQp& qp, const Eigen::Vector3d& D, double wlo, double whi) {
  const ZmpSchedule& sch = qp.schedule();
  const IsMpcOptions& o = qp.options();
  RestrictionHorizonReport r;
  Eigen::Index k = 0;
  r.width = (sch.upper - sch.lower).minCoeff(&k);
  r.sample = k;
  const IsMpcRestriction rest =
      qp.restriction() ? *qp.restriction() : is_mpc_restriction(o.omega, o.delta, o.horizon, D, wlo, whi, sch);
  r.h = 0;
  for (int n = 1; n <= o.horizon; ++n) {
    if (rest.tight_upper(n) + rest.tight_lower(n) > r.width) break;
    r.h = n;
  }
  const LtiSystem lip = lip_discrete_closed_form(o.omega, o.delta, Eigen::MatrixXd(D));
  r.certificate = certify_restriction_horizon(lip.A(), D, Eigen::RowVector3d(0, 0, 1), wlo, whi, sch.lower(k), sch.upper(k), r.h);
  return r;
}

}  // namespace tubempc
