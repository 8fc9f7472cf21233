#include "tubempc/gait/compensated_axis.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <sstream>

#include "tubempc/common/errors.hpp"
#include "tubempc/common/number_text.hpp"

namespace tubempc {

CompensatedAxis::CompensatedAxis(std::unique_ptr<GaitAxisController> inner, const Eigen::Matrix3d& A, const Eigen::Vector3d& B,
                                 const Eigen::Vector3d& D, double sample_time, const ObserverOptions& options)
    : inner_(std::move(inner)), model_(A, B, D, sample_time, options), observer_(model_) {
  if (!inner_) throw InvalidValueError("CompensatedAxis: no inner controller");
  if (!(std::abs(B(2)) > 0)) throw InvalidValueError("CompensatedAxis: the input does not reach the ZMP (B_z = 0)");
  // The ZMP part of D enters like the input: cancel it there; the rest by a CoM shift.
  alpha_ = D(2) / B(2);
  const Eigen::Vector3d rest = D - B * alpha_;
  // (A - a I) s = D - B alpha with s_z = 0 (the ZMP row holds by alpha): the CoM block. It is
  // singular where a is the CoM's stable eigenvalue exp(-omega delta) (tau_d = 1/omega).
  const double a = model_.decay();
  const Eigen::Matrix2d E = A.topLeftCorner<2, 2>() - a * Eigen::Matrix2d::Identity();
  const Eigen::JacobiSVD<Eigen::Matrix2d> svd(E);
  const Eigen::Vector2d sigma = svd.singularValues();
  if (!(sigma(1) > 1e-9 * sigma(0)))
    throw InvalidValueError("observer.decay_time = " + number_text(options.decay_time) +
                            " s: the compensating shift does not exist (the decay per sample " + number_text(a) +
                            " is the LIP's stable eigenvalue; choose tau_d away from 1/omega)");
  shift_.head<2>() = E.inverse() * rest.head<2>();
  shift_(2) = 0.0;
  estimate_ = options.initial_estimate;
}

void CompensatedAxis::observe(int k, const Eigen::Vector3d& x, double previous_input) {
  if (k != last_k_ + 1 || k == 0) {
    observer_.reset(x, model_.options().initial_estimate);
    estimate_ = observer_.disturbance();
  } else {
    estimate_ = observer_.update(previous_input, x);
  }
  last_k_ = k;
}

const AxisStepResult& CompensatedAxis::step(int k, const Eigen::Vector3d& x) {
  // The plant's measurement of this sample when the observer is told to measure it (and has it).
  const bool plant = model_.options().measure_plant && measured_k_ == k;
  observe(k, plant ? measured_ : x, last_input_);
  shifted_ = x + shift_ * estimate_;
  result_ = inner_->step(k, shifted_);
  result_.input -= alpha_ * estimate_;
  result_.disturbance_estimate = estimate_;
  last_input_ = result_.input;
  return result_;
}

QpProblem CompensatedAxis::condensed_qp(int k, const Eigen::Vector3d& x) const {
  return inner_->condensed_qp(k, x + shift_ * estimate_);
}

std::string CompensatedAxis::describe_restriction(int k) const {
  std::ostringstream os;
  os << inner_->describe_restriction(k) << "; compensated: observer rho(M) = " << model_.spectral_radius()
     << ", settling (5 %) " << model_.settling_time() << " s, state shift per unit w (" << shift_(0) << ", " << shift_(1)
     << ", 0), input offset " << alpha_;
  if (model_.decay() < 1.0)
    os << ", the estimate decaying over the prediction with tau_d = " << model_.options().decay_time << " s (a = " << model_.decay()
       << " per sample)";
  return os.str();
}

}  // namespace tubempc
