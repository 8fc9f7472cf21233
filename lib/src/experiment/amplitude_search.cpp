#include "tubempc/experiment/amplitude_search.hpp"

#include <algorithm>
#include <cmath>

#include "tubempc/common/errors.hpp"
#include "tubempc/io/files.hpp"

namespace tubempc {

bool AmplitudeSearchOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(start > 0) || !std::isfinite(start)) return fail("start = " + format_double(start) + " must be positive");
  if (!(cap >= start) || !std::isfinite(cap)) return fail("cap = " + format_double(cap) + " must be finite and >= start");
  if (!(relative_precision > 0 && relative_precision < 1))
    return fail("relative_precision = " + format_double(relative_precision) + " must lie in (0, 1)");
  if (grid_points < 0) return fail("grid_points = " + std::to_string(grid_points) + " must be >= 0");
  return true;
}

AmplitudeSearchResult largest_passing_amplitude(const std::function<bool(double)>& ok_in, const AmplitudeSearchOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InvalidValueError("AmplitudeSearchOptions: " + why);
  AmplitudeSearchResult r;
  auto ok = [&](double w) {
    const bool pass = ok_in(w);
    if (!pass && (r.first_failure < 0 || w < r.first_failure)) r.first_failure = w;
    return pass;
  };
  double lo = 0.0, hi = std::min(o.start, o.cap);
  if (!ok(hi)) {
    double w = hi / 2;
    for (int i = 0; i < 8 && lo == 0.0; ++i, w /= 2) {
      if (ok(w)) lo = w;
      else hi = w;
    }
    if (lo == 0.0) return r;
  } else {
    while (hi <= o.cap && ok(hi)) {
      lo = hi;
      hi *= 2;
    }
  }
  if (hi > o.cap) {
    if (ok(o.cap)) {
      r.amplitude = o.cap;
      r.unbounded = true;
      return r;
    }
    hi = o.cap;
  }
  while (hi - lo > o.relative_precision * std::max(lo, o.start)) {
    const double mid = 0.5 * (lo + hi);
    (ok(mid) ? lo : hi) = mid;
  }
  r.amplitude = lo;
  for (int i = 1; i <= o.grid_points && lo > 0; ++i) {
    const double w = lo * i / (o.grid_points + 1);
    if (!ok(w)) {
      r.grid_failure = w;
      break;
    }
  }
  return r;
}

}  // namespace tubempc
