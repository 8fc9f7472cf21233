// The largest amplitude w for which ok(w) holds (DESIGN §7), one search for margins and reproduce.
// Monotonicity in w is not guaranteed, so the search reports what it checked:
//   1. from `start`, double while ok holds (up to `cap`); if ok(start) fails, halve up to 8 times
//      (below start / 256 the result is 0);
//   2. if ok(cap) holds, the result is cap, `unbounded`;
//   3. else bisect the bracket [lo, hi] until hi - lo <= relative_precision * max(lo, start);
//   4. check `grid_points` amplitudes lo * i / (grid_points + 1) below the result and report the
//      first that fails (grid_failure, -1: none).
#pragma once

#include <functional>
#include <string>

namespace tubempc {

struct AmplitudeSearchOptions {
  double start = 0.02;
  double cap = 10.0;
  double relative_precision = 0.01;
  int grid_points = 5;
  bool IsValid(std::string* why) const;
};

struct AmplitudeSearchResult {
  double amplitude = 0.0;      // the largest passing amplitude found (0: fails at start / 256)
  bool unbounded = false;      // passed at the cap
  double grid_failure = -1.0;  // the first grid point below `amplitude` that fails (-1: none)
  double first_failure = -1.0; // the smallest amplitude seen to fail (-1: none)
};

// Throws InvalidValueError naming the option for bad options.
AmplitudeSearchResult largest_passing_amplitude(const std::function<bool(double)>& ok, const AmplitudeSearchOptions& options);

}  // namespace tubempc
