// The restricted IS-MPC (paper Sec. 4): the ZMP bound of prediction step n tightened by
// h_{R_min(n, h)}(+-C'), R_n the reachable sets of the open-loop LIP, h the hold rule
// (is_mpc_restriction). The exact check proves, in rational arithmetic, that the tightest box
// keeps Y_h and loses Y_{h+1} (certify_is_mpc_horizon).
#include <sstream>

#include "tubempc/exact/certificates.hpp"
#include "tubempc/formulations/is_mpc_certificate.hpp"
#include "is_mpc_parts.hpp"

namespace tubempc {

std::string certify_reachable_is_mpc(const GaitAxisController& axis, const AxisDisturbance& d) {
  // This file's own type: the registry built `axis` with the factory below.
  const IsMpcAxis& a = dynamic_cast<const IsMpcAxis&>(axis);
  const RestrictionHorizonReport cert = certify_is_mpc_horizon(a.qp(), d.D, d.lower, d.upper);
  std::ostringstream os;
  os << "exact (CGAL): tightest box at sample " << cert.sample << " (width " << cert.width << "): Y_" << cert.h
     << " non-empty and Y_" << cert.h + 1 << " empty " << (cert.certificate.holds() ? "PROVED" : "NOT proved") << ": "
     << cert.certificate.what;
  return os.str();
}

Formulation restricted_is_mpc_formulation() {
  Formulation f;
  f.key = "restricted-is-mpc";
  f.label = "restricted IS-MPC";
  f.description = "IS-MPC, ZMP bounds tightened by the open-loop reachable sets with the hold rule";
  f.source = "paper Sec. 4";
  f.restricted = true;
  f.nominal = "nominal-is-mpc";
  f.make_axis = [](const FormulationInputs& in) -> std::unique_ptr<GaitAxisController> {
    IsMpcGaitOptions o = in.is_mpc;
    o.horizon = in.plan.horizon;
    o.restriction = true;
    return std::make_unique<IsMpcAxis>(in.plan, in.axis, in.omega, in.disturbance, o);
  };
  f.exact_check = certify_reachable_is_mpc;
  return f;
}

}  // namespace tubempc
