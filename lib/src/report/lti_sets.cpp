#include "tubempc/report/lti_sets.hpp"

#include <sstream>

#include "tubempc/io/files.hpp"

namespace tubempc {

LtiSets lti_sets(const Scenario& s) {
  RestrictedConstraintMpc mpc = scenario_mpc(s, true, false);
  LtiSets r;
  r.output = mpc.output_bounds();
  r.input = mpc.input_bounds();
  r.lqr = mpc.lqr();
  r.rinf = approximate_minimal_rpi(r.lqr.Phi, s.system.D(), s.disturbance, {s.rinf_epsilon});
  const Zonotope& F = r.rinf.set;
  for (Eigen::Index i = 0; i < s.system.output_dim() && !s.output.empty(); ++i) {
    const Eigen::VectorXd a = s.system.C().row(i).transpose();
    r.output_limits.emplace_back(s.output.lower(i) + F.support(-a), s.output.upper(i) - F.support(a));
  }
  for (Eigen::Index i = 0; i < s.system.input_dim() && !s.input.empty(); ++i) {
    const Eigen::VectorXd a = r.lqr.F.row(i).transpose();
    r.input_limits.emplace_back(s.input.lower(i) + F.support(-a), s.input.upper(i) - F.support(a));
  }
  return r;
}

CsvTable LtiSets::table() const {
  CsvTable t;
  t.header.push_back("n");
  for (Eigen::Index i = 0; i < output.lower.cols(); ++i) {
    t.header.push_back("y" + std::to_string(i) + "_lower");
    t.header.push_back("y" + std::to_string(i) + "_upper");
  }
  for (Eigen::Index i = 0; i < input.lower.cols(); ++i) {
    t.header.push_back("u" + std::to_string(i) + "_lower");
    t.header.push_back("u" + std::to_string(i) + "_upper");
  }
  for (Eigen::Index n = 0; n < output.lower.rows(); ++n) {
    std::vector<double> r{double(n)};
    for (Eigen::Index i = 0; i < output.lower.cols(); ++i) {
      r.push_back(output.lower(n, i));
      r.push_back(output.upper(n, i));
    }
    for (Eigen::Index i = 0; i < input.lower.cols(); ++i) {
      r.push_back(input.lower(n, i));
      r.push_back(input.upper(n, i));
    }
    t.rows.push_back(r);
  }
  return t;
}

std::string lti_sets_report(const Scenario& s) {
  const LtiSets r = lti_sets(s);
  std::ostringstream os;
  os << r.table().to_string();
  os << "# rinf: s = " << r.rinf.s << ", alpha = " << format_double(r.rinf.alpha) << ", epsilon = " << format_double(r.rinf.epsilon)
     << ", eta = " << format_double(r.rinf.eta) << ", rho(Phi) = " << format_double(r.lqr.spectral_radius) << "\n";
  auto limit = [&](const char* name, size_t i, const std::pair<double, double>& l) {
    os << "# limit " << name << i << ": ";
    if (l.first > l.second) os << "empty (lower " << format_double(l.first) << " > upper " << format_double(l.second) << ")\n";
    else os << "[" << format_double(l.first) << ", " << format_double(l.second) << "]\n";
  };
  for (size_t i = 0; i < r.output_limits.size(); ++i) limit("y", i, r.output_limits[i]);
  for (size_t i = 0; i < r.input_limits.size(); ++i) limit("u", i, r.input_limits[i]);
  return os.str();
}

}  // namespace tubempc
