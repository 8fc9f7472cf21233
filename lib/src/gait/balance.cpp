#include "tubempc/gait/balance.hpp"

#include <cmath>
#include <sstream>

#include "tubempc/common/errors.hpp"

namespace tubempc {

bool is_balanced(const GaitSummary& s) { return balance_failure(s).empty(); }

namespace {

std::string digits(double v, int precision) {
  std::ostringstream os;
  os.precision(precision);
  os << v;
  return os.str();
}
std::string three_digits(double v) { return digits(v, 3); }

// A plant that can fall: the fall, the whole plan and its stand, at rest above the feet.
std::string fall_failure(const GaitSummary& s) {
  if (s.fallen_at >= 0) {
    std::ostringstream os;
    os.precision(4);
    os << "fell at " << s.fallen_at * s.sample_time << " s" << (s.fall_cause.empty() ? std::string() : ": " + s.fall_cause);
    return os.str();
  }
  if (s.steps < s.planned_steps) return "stopped after " + std::to_string(s.steps) + " of " + std::to_string(s.planned_steps) + " samples";
  std::ostringstream os;
  auto clause = [&](const std::string& c) { os << (os.tellp() > 0 ? ", " : "") << c; };
  if (!(s.stand_time >= kStandAfterLastStep - 1e-9))
    clause("stood " + digits(s.stand_time, 6) + " s after its last step, not " + three_digits(kStandAfterLastStep) + " s");
  if (!(s.final_com_speed >= 0 && s.final_com_speed < kRestSpeed))
    clause("not at rest after the stand: the CoM at " + three_digits(s.final_com_speed) + " m/s (at rest: below " + three_digits(kRestSpeed) + ")");
  if (std::isnan(s.final_com_margin))
    clause("no foot on the floor after the stand");
  else if (!(s.final_com_margin >= 0))
    clause("the CoM " + three_digits(-s.final_com_margin) + " m outside the support polygon after the stand");
  return os.str();
}

}  // namespace

std::string balance_remarks(const GaitSummary& s) {
  std::ostringstream os;
  os << "DCM error " << three_digits(s.max_dcm_error_axis[0]) << " / " << three_digits(s.max_dcm_error_axis[1]) << " m on x / y";
  if (s.first_dcm_violation >= 0) os << " (above its limit from sample " << s.first_dcm_violation << ")";
  os << ", " << s.infeasible_steps[0] + s.infeasible_steps[1] << " infeasible QPs, ZMP margin " << three_digits(s.min_polygon_margin) << " m";
  if (s.polygon_violations > 0 || s.no_zmp_samples > 0) {
    os << " (";
    if (s.polygon_violations > 0) os << s.polygon_violations << " samples outside";
    if (s.no_zmp_samples > 0) os << (s.polygon_violations > 0 ? ", " : "") << s.no_zmp_samples << " with no foot on the floor";
    os << ")";
  }
  return os.str();
}

std::string balance_failure(const GaitSummary& s) {
  if (s.diverged_at >= 0) return s.divergence.empty() ? "the simulation diverged at sample " + std::to_string(s.diverged_at) : s.divergence;
  if (s.judged_by_fall) return fall_failure(s);
  std::ostringstream os;
  auto clause = [&](const std::string& c) { os << (os.tellp() > 0 ? ", " : "") << c; };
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
