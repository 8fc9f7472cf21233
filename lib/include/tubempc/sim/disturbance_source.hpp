// The disturbance w_k in a box W = [lower, upper] (p-dimensional), one source for every closed
// loop (the LTI loop of sim/closed_loop.hpp and the gait loop, one source per axis). What it
// draws is the generator's (sim/disturbance_registry.hpp: zero, constant, flip, random,
// adversarial, pulse, square, each in lib/src/sim/disturbances/<name>.cpp); `badness` is the
// loop's one-step-ahead judgement of a w, which only the adversary reads (the LTI loop: the
// smallest margin of the next output and state to their bounds; the gait loop: the DCM error and
// the ZMP's excess over the box at the next sample).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <random>
#include <string>

#include "tubempc/sets/sets.hpp"
#include "tubempc/sim/disturbance_registry.hpp"

namespace tubempc {

// The one seeding rule of a gait scenario's two axes, so that their random draws are independent:
//   seed_x = seed,  seed_y = seed + 1000 (mod 2^32)
// It gives the seeds of `disturbance.{x,y}.seed` when the file states none (1 and 1001), of
// with_push(..., seed) (experiment/push.hpp, the margins and sweeps) and of Python's
// set_generator(kind, seed). A seed stated in the file for an axis is that axis's own.
inline std::uint32_t axis_seed(std::uint32_t seed, int axis) { return axis == 0 ? seed : seed + 1000u; }

struct DisturbanceOptions {
  DisturbanceKind kind = DisturbanceKind::kRandom;  // a name of disturbance_registry()
  std::uint32_t seed = 1;
  int vertex = 0;  // bit i selects the upper bound of w_i
  int pulse_start = 0, pulse_samples = 0;  // pulse: the samples the vertex acts
  int square_period = 200;                 // square: samples per period (even, >= 2)
  bool IsValid(std::string* why) const {
    if (square_period < 2 || square_period % 2 != 0) {
      if (why) *why = "square_period = " + std::to_string(square_period) + " must be an even number of samples >= 2";
      return false;
    }
    if (pulse_start < 0 || pulse_samples < 0) {
      if (why) *why = "pulse_start = " + std::to_string(pulse_start) + " and pulse_samples = " + std::to_string(pulse_samples) + " must be >= 0";
      return false;
    }
    if (vertex >= 0) return true;
    if (why) *why = "vertex = " + std::to_string(vertex) + " must be >= 0 (bit i selects the upper bound of w_i)";
    return false;
  }
};

class DisturbanceGenerator {
 public:
  // Throws InvalidValueError for invalid options or a kind the registry does not hold.
  DisturbanceGenerator(const Box& W, DisturbanceOptions options);
  // w_k; `badness(w)` is evaluated (for each vertex) only by the adversary.
  Eigen::VectorXd next(int k, const std::function<double(const Eigen::VectorXd& w)>& badness);
  Eigen::VectorXd vertex(int index) const;
  const Box& box() const { return W_; }

 private:
  Box W_;
  DisturbanceOptions options_;
  std::mt19937 rng_;
  std::function<Eigen::VectorXd(const DisturbanceDraw&)> next_;  // the registry's, copied
};

}  // namespace tubempc
