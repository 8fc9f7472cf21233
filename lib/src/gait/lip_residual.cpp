#include "tubempc/gait/lip_residual.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "tubempc/common/errors.hpp"
#include "tubempc/common/number_text.hpp"
#include "tubempc/model/lti_system.hpp"

namespace tubempc {

namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * double(v.size() - 1);
  const size_t i = size_t(pos);
  const double f = pos - double(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

// The statistics of the residuals r[k] whose phase[k] == kind (all of them without `phase`).
LipResidualStats stats_of(const std::vector<Eigen::Vector3d>& r, const std::vector<int>* phase, int kind) {
  LipResidualStats s;
  for (int i = 0; i < 3; ++i) {
    std::vector<double> abs_values;
    abs_values.reserve(r.size());
    double lo = 0.0, hi = 0.0;
    for (size_t k = 0; k < r.size(); ++k) {
      if (phase && (*phase)[k] != kind) continue;
      abs_values.push_back(std::abs(r[k](i)));
      lo = std::min(lo, r[k](i));
      hi = std::max(hi, r[k](i));
    }
    s.samples = int(abs_values.size());
    s.max_abs(i) = abs_values.empty() ? 0.0 : *std::max_element(abs_values.begin(), abs_values.end());
    s.p99(i) = quantile(abs_values, 0.99);
    s.p90(i) = quantile(abs_values, 0.90);
    s.median(i) = quantile(abs_values, 0.5);
    s.lower(i) = lo;
    s.upper(i) = hi;
  }
  return s;
}

}  // namespace

LipResiduals lip_residuals(const GaitRunResult& run, double omega, double delta) {
  if (!(omega > 0) || !(delta > 0))
    throw InvalidValueError("lip_residuals: omega = " + number_text(omega) + " and delta = " + number_text(delta) +
                            " must be positive");
  const LtiSystem lip = lip_discrete_closed_form(omega, delta, Eigen::Vector3d::Zero());
  const Eigen::Matrix3d A = lip.A();
  const Eigen::Vector3d B = lip.B();
  LipResiduals out;
  out.omega = omega;
  out.delta = delta;
  for (int a = 0; a < 2; ++a) {
    for (size_t k = 0; k + 1 < run.log.size(); ++k) {
      const GaitStepLog& L = run.log[k];
      out.r[a].push_back(run.log[k + 1].x[a] - (A * L.x[a] + B * L.u[a]));
    }
    out.stats[a] = stats_of(out.r[a], nullptr, 0);
  }
  return out;
}

CsvTable LipResiduals::to_csv() const {
  CsvTable t;
  t.header = {"k", "t", "r_com_x", "r_vel_x", "r_zmp_x", "r_com_y", "r_vel_y", "r_zmp_y"};
  for (size_t k = 0; k < r[0].size(); ++k)
    t.rows.push_back({double(k), double(k) * delta, r[0][k](0), r[0][k](1), r[0][k](2), r[1][k](0), r[1][k](1), r[1][k](2)});
  return t;
}

std::string LipResiduals::to_json() const {
  std::ostringstream os;
  os.precision(6);
  os << "{\n  \"omega\": " << omega << ", \"delta\": " << delta << ",\n";
  const char* names[3] = {"com", "velocity", "zmp"};
  for (int a = 0; a < 2; ++a) {
    const LipResidualStats& s = stats[a];
    os << "  \"" << (a == 0 ? "x" : "y") << "\": {\"samples\": " << s.samples;
    for (int i = 0; i < 3; ++i) {
      os << ", \"" << names[i] << "\": {\"max_abs\": " << s.max_abs(i) << ", \"p99\": " << s.p99(i) << ", \"p90\": " << s.p90(i)
         << ", \"median\": " << s.median(i) << ", \"lower\": " << s.lower(i) << ", \"upper\": " << s.upper(i) << "}";
    }
    os << ", \"push_p99_m_per_s2\": " << s.p99(1) / delta << "}" << (a == 0 ? "," : "") << "\n";
  }
  os << "}\n";
  return os.str();
}

}  // namespace tubempc

namespace tubempc {

LipResidualPhases lip_residuals_by_phase(const LipResiduals& res, const PlanePlan& plan) {
  const std::vector<PlanePhase> phases = plan.phases();
  std::vector<int> kind(res.r[0].size(), 0);
  size_t p = 0;
  for (size_t k = 0; k < kind.size(); ++k) {
    const double t = double(k) * res.delta;
    while (p + 1 < phases.size() && t >= phases[p].t_start + phases[p].duration - 1e-9) ++p;
    kind[k] = phases.empty() ? 0 : phases[p].kind == PlanePhase::Kind::kSingleSupport ? 1 : 0;
  }
  LipResidualPhases out;
  for (int ph = 0; ph < 2; ++ph)
    for (int a = 0; a < 2; ++a) out.stats[ph][a] = stats_of(res.r[a], &kind, ph);
  return out;
}

std::string LipResidualPhases::to_json() const {
  std::ostringstream os;
  os.precision(6);
  const char* phase[2] = {"double_support", "single_support"};
  const char* axis[2] = {"x", "y"};
  const char* names[3] = {"com", "velocity", "zmp"};
  os << "{\n";
  for (int ph = 0; ph < 2; ++ph) {
    os << "  \"" << phase[ph] << "\": {";
    for (int a = 0; a < 2; ++a) {
      const LipResidualStats& s = stats[ph][a];
      os << (a ? ", " : "") << "\"" << axis[a] << "\": {\"samples\": " << s.samples;
      for (int i = 0; i < 3; ++i)
        os << ", \"" << names[i] << "\": {\"max_abs\": " << s.max_abs(i) << ", \"p99\": " << s.p99(i) << ", \"median\": " << s.median(i) << "}";
      os << "}";
    }
    os << "}" << (ph == 0 ? "," : "") << "\n";
  }
  os << "}\n";
  return os.str();
}

}  // namespace tubempc
