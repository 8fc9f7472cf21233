#include "tubempc/report/lti_sets.hpp"

#include <sstream>

#include "tubempc/io/files.hpp"
#include "tubempc/sets/reachable_sets.hpp"

namespace tubempc {

std::string lti_sets_report(const Scenario& s) {
  RestrictedConstraintMpc mpc = scenario_mpc(s, true, false);
  const RestrictedBounds& y = mpc.output_bounds();
  const RestrictedBounds& u = mpc.input_bounds();
  CsvTable t;
  t.header.push_back("n");
  for (Eigen::Index i = 0; i < y.lower.cols(); ++i) {
    t.header.push_back("y" + std::to_string(i) + "_lower");
    t.header.push_back("y" + std::to_string(i) + "_upper");
  }
  for (Eigen::Index i = 0; i < u.lower.cols(); ++i) {
    t.header.push_back("u" + std::to_string(i) + "_lower");
    t.header.push_back("u" + std::to_string(i) + "_upper");
  }
  for (int n = 0; n <= s.mpc.horizon; ++n) {
    std::vector<double> r{double(n)};
    for (Eigen::Index i = 0; i < y.lower.cols(); ++i) {
      r.push_back(y.lower(n, i));
      r.push_back(y.upper(n, i));
    }
    for (Eigen::Index i = 0; i < u.lower.cols(); ++i) {
      r.push_back(u.lower(n, i));
      r.push_back(u.upper(n, i));
    }
    t.rows.push_back(r);
  }
  const LqrSolution& l = mpc.lqr();
  const RinfApproximation F = approximate_minimal_rpi(l.Phi, s.system.D(), s.disturbance, {s.rinf_epsilon});
  std::ostringstream os;
  os << t.to_string();
  os << "# rinf: s = " << F.s << ", alpha = " << format_double(F.alpha) << ", epsilon = " << format_double(F.epsilon)
     << ", eta = " << format_double(F.eta) << ", rho(Phi) = " << format_double(l.spectral_radius) << "\n";
  auto limit = [&](const char* name, Eigen::Index i, double lo, double hi) {
    os << "# limit " << name << i << ": ";
    if (lo > hi) os << "empty (lower " << format_double(lo) << " > upper " << format_double(hi) << ")\n";
    else os << "[" << format_double(lo) << ", " << format_double(hi) << "]\n";
  };
  for (Eigen::Index i = 0; i < s.system.output_dim() && !s.output.empty(); ++i) {
    const Eigen::VectorXd a = s.system.C().row(i).transpose();
    limit("y", i, s.output.lower(i) + F.set.support(-a), s.output.upper(i) - F.set.support(a));
  }
  for (Eigen::Index i = 0; i < s.system.input_dim() && !s.input.empty(); ++i) {
    const Eigen::VectorXd a = l.F.row(i).transpose();
    limit("u", i, s.input.lower(i) + F.set.support(-a), s.input.upper(i) - F.set.support(a));
  }
  return os.str();
}

}  // namespace tubempc
