#include "tubempc/gait/lip_walking_plant.hpp"

#include <cmath>

#include "tubempc/common/errors.hpp"
#include "tubempc/common/number_text.hpp"
#include "tubempc/model/lti_system.hpp"

namespace tubempc {

namespace {
const GaitPlant& checked(const GaitPlant& p) {
  if (!(p.omega > 0)) throw InvalidValueError("GaitPlant: omega = " + number_text(p.omega) + " must be positive");
  return p;
}
Box axis_box(const GaitPlant& p, int a) {
  return Box(Eigen::VectorXd::Constant(1, p.w_lower[a]), Eigen::VectorXd::Constant(1, p.w_upper[a]));
}
}  // namespace

LipWalkingPlant::LipWalkingPlant(const SampledPlan& plan, const GaitPlant& plant)
    : plan_(plan),
      plant_(checked(plant)),
      sources_{DisturbanceGenerator(axis_box(plant, 0), plant.disturbance[0]),
               DisturbanceGenerator(axis_box(plant, 1), plant.disturbance[1])} {
  const LtiSystem P = lip_discrete_closed_form(plant.omega, plan.dt, Eigen::MatrixXd(plant.D));
  A_ = P.A();
  B_ = P.B();
}

void LipWalkingPlant::reset(GaitAxisController& ax, GaitAxisController& ay) {
  GaitAxisController* axes[2] = {&ax, &ay};
  for (int a = 0; a < 2; ++a) {
    x_[a] = axes[a]->reference_states().row(0).transpose();
    if (plant_.start_at_rest) {
      const double centre = 0.5 * (plan_.box_lower(0, a) + plan_.box_upper(0, a));
      x_[a] = Eigen::Vector3d(centre, 0.0, centre);
    }
  }
}

void LipWalkingPlant::measure(int k, WalkingPlantSample* s) {
  for (int a = 0; a < 2; ++a) s->x[a] = s->seen[a] = x_[a];
  s->polygon_margin = plan_.polygon(k).signed_distance(Eigen::Vector2d(x_[0](2), x_[1](2)));
}

double LipWalkingPlant::disturbance(int k, int a, const Eigen::Vector3d& x, double u, const GaitAxisController& ctl) {
  const double om = plant_.omega;
  return sources_[a].next(k, [&](const Eigen::VectorXd& cand) {
    const Eigen::Vector3d xn = A_ * x + B_ * u + plant_.D * cand(0);
    const Eigen::Vector3d rn = ctl.reference_states().row(k + 1).transpose();
    return std::abs((xn(0) + xn(1) / om) - (rn(0) + rn(1) / om)) +
           std::max(plan_.box_lower(k + 1, a) - xn(2), xn(2) - plan_.box_upper(k + 1, a));
  })(0);
}

void LipWalkingPlant::advance(int, const double u[2], const double w[2]) {
  for (int a = 0; a < 2; ++a) x_[a] = A_ * x_[a] + B_ * u[a] + plant_.D * w[a];
}

}  // namespace tubempc
