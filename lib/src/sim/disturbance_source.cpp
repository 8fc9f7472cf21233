#include "tubempc/sim/disturbance_source.hpp"

#include "tubempc/common/errors.hpp"

namespace tubempc {

DisturbanceGenerator::DisturbanceGenerator(const Box& W, DisturbanceOptions options)
    : W_(W), options_(options), rng_(options.seed) {
  std::string why;
  if (!options.IsValid(&why)) throw InvalidValueError("DisturbanceOptions: " + why);
  next_ = disturbance_registry().at(options.kind.name).next;
}

Eigen::VectorXd DisturbanceGenerator::vertex(int index) const { return box_vertex(W_, index); }

Eigen::VectorXd DisturbanceGenerator::next(int k, const std::function<double(const Eigen::VectorXd&)>& badness) {
  return next_(DisturbanceDraw{W_, k, options_, rng_, badness});
}

}  // namespace tubempc
