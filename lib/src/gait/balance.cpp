#include "tubempc/gait/balance.hpp"

#include <sstream>

#include "tubempc/common/errors.hpp"

namespace tubempc {

bool is_balanced(const GaitSummary& s) { return balance_failure(s).empty(); }

std::string balance_failure(const GaitSummary& s) {
  std::ostringstream os;
  auto clause = [&](const std::string& c) { os << (os.tellp() > 0 ? ", " : "") << c; };
  if (s.diverged_at >= 0) return s.divergence.empty() ? "the simulation diverged at sample " + std::to_string(s.diverged_at) : s.divergence;
  if (s.fallen_at >= 0) clause("fell at sample " + std::to_string(s.fallen_at));
  else if (s.steps < s.planned_steps) clause("stopped after " + std::to_string(s.steps) + " of " + std::to_string(s.planned_steps) + " samples");
  if (s.polygon_violations > 0) clause(std::to_string(s.polygon_violations) + " samples with the ZMP outside the polygon");
  const int infeasible = s.infeasible_steps[0] + s.infeasible_steps[1];
  if (infeasible > 0) clause(std::to_string(infeasible) + " infeasible QPs");
  if (s.first_dcm_violation >= 0) {
    std::ostringstream d;
    d << "DCM error above its limit from sample " << s.first_dcm_violation << " (max " << s.max_dcm_error_axis[0] << " / "
      << s.max_dcm_error_axis[1] << " m on x / y)";
    clause(d.str());
  }
  return os.str();
}

double default_dcm_limit(const Sole& sole, int axis) {
  if (axis != 0 && axis != 1) throw InvalidValueError("default_dcm_limit: axis = " + std::to_string(axis) + " (0: x, 1: y)");
  return kDefaultDcmLimitFactor * (axis == 0 ? sole.half_length : sole.half_width);
}

}  // namespace tubempc
