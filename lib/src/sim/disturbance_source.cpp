#include "tubempc/sim/disturbance_source.hpp"

#include <limits>

#include "tubempc/common/errors.hpp"

namespace tubempc {

const char* to_string(DisturbanceKind k) {
  switch (k) {
    case DisturbanceKind::kZero: return "zero";
    case DisturbanceKind::kConstantVertex: return "constant";
    case DisturbanceKind::kFlip: return "flip";
    case DisturbanceKind::kRandom: return "random";
    case DisturbanceKind::kAdversarial: return "adversarial";
    case DisturbanceKind::kPulse: return "pulse";
    case DisturbanceKind::kSquare: return "square";
  }
  return "?";
}

DisturbanceKind parse_disturbance_kind(const std::string& s) {
  for (DisturbanceKind k : {DisturbanceKind::kZero, DisturbanceKind::kConstantVertex, DisturbanceKind::kFlip,
                            DisturbanceKind::kRandom, DisturbanceKind::kAdversarial, DisturbanceKind::kPulse,
                            DisturbanceKind::kSquare}) {
    if (s == to_string(k)) return k;
  }
  if (s == "alternating")
    throw InvalidValueError("disturbance 'alternating' is no longer a name: it was a sign flip every sample, now 'flip'; "
                            "'square' alternates with a period (square_period, default two steps)");
  throw InvalidValueError("disturbance '" + s + "' is not one of zero, constant, flip, random, adversarial, pulse, square");
}

DisturbanceGenerator::DisturbanceGenerator(const Box& W, DisturbanceOptions options)
    : W_(W), options_(options), rng_(options.seed) {
  std::string why;
  if (!options.IsValid(&why)) throw InvalidValueError("DisturbanceOptions: " + why);
}

Eigen::VectorXd DisturbanceGenerator::vertex(int index) const {
  Eigen::VectorXd v(W_.dimension());
  for (Eigen::Index i = 0; i < v.size(); ++i) v(i) = ((index >> i) & 1) ? W_.upper()(i) : W_.lower()(i);
  return v;
}

Eigen::VectorXd DisturbanceGenerator::next(int k, const std::function<double(const Eigen::VectorXd&)>& badness) {
  const Eigen::Index p = W_.dimension();
  switch (options_.kind) {
    case DisturbanceKind::kZero:
      return Eigen::VectorXd::Zero(p);
    case DisturbanceKind::kConstantVertex:
      return vertex(options_.vertex);
    case DisturbanceKind::kFlip:
      return vertex(k % 2 == 0 ? options_.vertex : ~options_.vertex);
    case DisturbanceKind::kSquare:
      return vertex(k % options_.square_period < options_.square_period / 2 ? options_.vertex : ~options_.vertex);
    case DisturbanceKind::kPulse:
      if (k >= options_.pulse_start && k - options_.pulse_start < options_.pulse_samples) return vertex(options_.vertex);
      return Eigen::VectorXd::Zero(p);
    case DisturbanceKind::kRandom: {
      Eigen::VectorXd w(p);
      for (Eigen::Index i = 0; i < p; ++i) w(i) = std::uniform_real_distribution<double>(W_.lower()(i), W_.upper()(i))(rng_);
      return w;
    }
    case DisturbanceKind::kAdversarial: {
      double worst = -std::numeric_limits<double>::infinity();
      int arg = 0;
      for (int v = 0; v < (1 << p); ++v) {
        const double b = badness(vertex(v));
        if (b > worst) {
          worst = b;
          arg = v;
        }
      }
      return vertex(arg);
    }
  }
  return Eigen::VectorXd::Zero(p);
}

}  // namespace tubempc
