// The disturbance w_k in a box W = [lower, upper] (p-dimensional), one source for every closed
// loop (the LTI loop of sim/closed_loop.hpp and the gait loop, one source per axis):
//   zero          w_k = 0;
//   constant      the vertex `vertex` of W at every step (bit i selects upper_i);
//   flip          the vertex `vertex` at even k, the opposite vertex at odd k: a sign flip every
//                 sample for a centred W (period 2 samples; for a pendulum of omega = 3.5 1/s
//                 sampled at 10 ms nearly no disturbance: each pair of samples cancels). It was
//                 called "alternating", a name that promised more; that name is refused now;
//   square        a square wave: the vertex `vertex` for the first half of each period of
//                 `square_period` samples, the opposite vertex for the second half. The default
//                 period, 200 samples (2 s at 10 ms), is two steps of the standard plans: the
//                 lateral sway's own period, so each half pushes the CoM outward over the foot it
//                 swings towards (the resonant, hence the telling, alternation for a gait);
//   pulse         the vertex `vertex` for pulse_start <= k < pulse_start + pulse_samples, 0
//                 before and after (a push of a given duration: the LIP's counterpart of a
//                 force on the robot's pelvis; W must contain 0);
//   random        uniform in W, from std::mt19937(seed), one draw per component and step;
//   adversarial   the vertex that maximises the loop's one-step-ahead `badness` (ties: the lowest
//                 vertex index); the loop states what is bad (the LTI loop: the smallest margin
//                 of the next output and state to their bounds; the gait loop: the DCM error and
//                 the ZMP's excess over the box at the next sample).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <random>
#include <string>

#include "tubempc/sets/sets.hpp"

namespace tubempc {

enum class DisturbanceKind { kZero, kConstantVertex, kFlip, kRandom, kAdversarial, kPulse, kSquare };
// The one name table: "zero", "constant", "flip", "random", "adversarial", "pulse", "square".
const char* to_string(DisturbanceKind k);
// Throws InvalidValueError listing the names.
DisturbanceKind parse_disturbance_kind(const std::string& s);

// The one seeding rule of a gait scenario's two axes, so that their random draws are independent:
//   seed_x = seed,  seed_y = seed + 1000 (mod 2^32)
// It gives the seeds of `disturbance.{x,y}.seed` when the file states none (1 and 1001), of
// with_push(..., seed) (experiment/push.hpp, the margins and sweeps) and of Python's
// set_generator(kind, seed). A seed stated in the file for an axis is that axis's own.
inline std::uint32_t axis_seed(std::uint32_t seed, int axis) { return axis == 0 ? seed : seed + 1000u; }

struct DisturbanceOptions {
  DisturbanceKind kind = DisturbanceKind::kRandom;
  std::uint32_t seed = 1;
  int vertex = 0;  // bit i selects the upper bound of w_i
  int pulse_start = 0, pulse_samples = 0;  // kPulse: the samples the vertex acts
  int square_period = 200;                 // kSquare: samples per period (even, >= 2)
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
  DisturbanceGenerator(const Box& W, DisturbanceOptions options);
  // w_k; `badness(w)` is evaluated (for each vertex) only by the adversary.
  Eigen::VectorXd next(int k, const std::function<double(const Eigen::VectorXd& w)>& badness);
  Eigen::VectorXd vertex(int index) const;
  const Box& box() const { return W_; }

 private:
  Box W_;
  DisturbanceOptions options_;
  std::mt19937 rng_;
};

}  // namespace tubempc
