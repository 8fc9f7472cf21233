#include "tubempc/gait/lqr_tube_gait.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "tubempc/common/checks.hpp"
#include "tubempc/common/errors.hpp"
#include "tubempc/common/number_text.hpp"
#include "tubempc/gait/lip_reference.hpp"
#include "tubempc/sets/reachable_sets.hpp"

namespace tubempc {

bool LqrTubeOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (horizon < 1) return fail("horizon = " + std::to_string(horizon) + " must be >= 1");
  if (!(psi > 0) || !std::isfinite(psi)) return fail("psi = " + number_text(psi) + " must be positive");
  if (!(state_weight > 0) || !std::isfinite(state_weight))
    return fail("state_weight = " + number_text(state_weight) + " must be positive");
  if (!(input_weight > 0) || !std::isfinite(input_weight))
    return fail("input_weight = " + number_text(input_weight) + " must be positive");
  if (!(max_row_condition > 1)) return fail("max_row_condition = " + number_text(max_row_condition) + " must be > 1");
  return true;
}

std::string EmptyRestriction::describe(double dt) const {
  std::ostringstream os;
  os << "the restricted ZMP bounds are empty at t = " << sample * dt << " s (sample " << sample << "), prediction step "
     << step << ": box width " << width << " m < tightening " << tightening << " m";
  return os.str();
}

std::optional<EmptyRestriction> LqrTubeAxis::find_empty_restriction(const SampledPlan& plan, int axis,
                                                                    const Eigen::VectorXd& up, const Eigen::VectorXd& lo) {
  const int N = int(up.size()) - 1;
  // The widths only matter per padded sample s and step j: the first sample k = s - j.
  for (int k = 0; k < plan.samples; ++k) {
    for (int j = 1; j <= N; ++j) {
      const int s = std::min(k + j, plan.padded() - 1);
      const double width = plan.box_upper(s, axis) - plan.box_lower(s, axis);
      if (width < up(j) + lo(j)) return EmptyRestriction{k, j, width, up(j) + lo(j)};
    }
  }
  return std::nullopt;
}

namespace {

const LqrTubeOptions& checked(const LqrTubeOptions& options, int axis, const SampledPlan& plan) {
  std::string why;
  if (!options.IsValid(&why)) throw InvalidValueError("LqrTubeOptions: " + why);
  if (axis != 0 && axis != 1) throw InvalidValueError("LqrTubeAxis: axis = " + std::to_string(axis) + " (0: x, 1: y)");
  if (options.horizon != plan.horizon) {
    throw InvalidValueError("LqrTubeAxis: horizon = " + std::to_string(options.horizon) + " but the plan was sampled for " +
                            std::to_string(plan.horizon));
  }
  return options;
}

// F from the DARE of the exact LIP (Q = state_weight I, R = input_weight), the cost weight Psi.
LqrSolution tube_lqr(const LtiSystem& model, const LqrTubeOptions& o) {
  LqrSolution lqr = solve_lqr(model.A(), model.B(), o.state_weight * Eigen::MatrixXd::Identity(3, 3),
                              Eigen::MatrixXd::Constant(1, 1, o.input_weight));
  lqr.Psi = Eigen::MatrixXd::Constant(1, 1, o.psi);
  return lqr;
}

// The ZMP rows of e_1..e_N in stage form.
StageQpProblem zmp_rows(const LqrSolution& lqr, const LtiSystem& model, int N) {
  StageQpProblem p;
  p.Phi = lqr.Phi;
  p.B = model.B();
  p.Psi = lqr.Psi;
  p.horizon = N;
  p.row_state.setZero(N, 3);
  p.row_input.setZero(N, 1);
  for (int j = 0; j < N; ++j) {
    p.row_stage.push_back(j + 1);  // the ZMP of e_{j+1}
    p.row_state(j, 2) = 1.0;
  }
  return p;
}

}  // namespace

LqrTubeAxis::LqrTubeAxis(const SampledPlan& plan, int axis, double omega, const AxisDisturbance& d,
                         const LqrTubeOptions& options)
    : axis_(axis), omega_(omega), options_(checked(options, axis, plan)),
      model_(lip_discrete_closed_form(omega, plan.dt, Eigen::MatrixXd(d.D))),
      lqr_(tube_lqr(model_, options_)),
      solver_(zmp_rows(lqr_, model_, options_.horizon)) {
  if (!(d.lower <= d.upper) || !std::isfinite(d.lower) || !std::isfinite(d.upper)) {
    std::ostringstream os;
    os << "AxisDisturbance: [" << d.lower << ", " << d.upper << "] is not an interval";
    throw InvalidValueError(os.str());
  }
  N_ = options_.horizon;
  check_row_condition();
  padded_ = plan.padded();
  box_lower_ = plan.box_lower.col(axis);
  box_upper_ = plan.box_upper.col(axis);
  zref_ = plan.zmp_reference.col(axis);
  // The tightening h_{R_j}(+-C') of the error dynamics (DESIGN §2; unchanged by the reference).
  tight_up_ = Eigen::VectorXd::Zero(N_ + 1);
  tight_lo_ = Eigen::VectorXd::Zero(N_ + 1);
  if (options_.restriction) {
    const ReachableSetSequence reach(lqr_.Phi, Eigen::MatrixXd(d.D),
                                     Box(Eigen::VectorXd::Constant(1, d.lower), Eigen::VectorXd::Constant(1, d.upper)));
    const Eigen::Vector3d C(0, 0, 1);
    const std::vector<double>& up = reach.support_sequence(C, N_);
    const std::vector<double>& lo = reach.support_sequence(-C, N_);
    for (int j = 0; j <= N_; ++j) {
      tight_up_(j) = up[size_t(j)];
      tight_lo_(j) = lo[size_t(j)];
    }
    if (const auto e = find_empty_restriction(plan, axis, tight_up_, tight_lo_)) {
      throw DegenerateSetError(std::string("LqrTubeAxis (") + (axis == 0 ? "x" : "y") + "): " + e->describe(plan.dt));
    }
  }
  const LipReference ref = lip_reference(omega_, plan.dt, zref_);
  ref_states_ = ref.states;
  ref_inputs_ = ref.inputs;
  lo_.resize(N_);
  hi_.resize(N_);
  e0_.resize(3);
  previous_c_ = ShiftedPlan(N_);
}

void LqrTubeAxis::check_row_condition() const {
  // T lower-triangular Toeplitz with g_k = C Phi^k B (C = [0 0 1]); its inverse is Toeplitz too,
  // h_0 = 1 / g_0, h_k = -(sum_{j=1..k} g_j h_{k-j}) / g_0, and cond_1(T) = sum |g| sum |h|.
  const int N = N_;
  std::vector<double> g(static_cast<size_t>(N)), h(static_cast<size_t>(N));
  Eigen::RowVector3d lam(0, 0, 1);
  for (int k = 0; k < N; ++k) {
    g[size_t(k)] = lam.dot(model_.B().col(0));
    lam = lam * lqr_.Phi;
  }
  if (!(std::abs(g[0]) > 0) || N == 0) return;  // no ZMP row depends on c directly (not the LIP's)
  double sg = 0.0, sh = 0.0, cond = 0.0;
  int longest = 0;
  for (int k = 0; k < N; ++k) {
    double acc = k == 0 ? -1.0 : 0.0;
    for (int j = 1; j <= k; ++j) acc += g[size_t(j)] * h[size_t(k - j)];
    h[size_t(k)] = -acc / g[0];
    sg += std::abs(g[size_t(k)]);
    sh += std::abs(h[size_t(k)]);
    cond = sg * sh;
    if (cond <= options_.max_row_condition) longest = k + 1;
  }
  if (!(cond <= options_.max_row_condition)) {
    std::ostringstream os;
    os.precision(3);
    os << "sampling.horizon = " << N << ": the LQR tube's ZMP rows have condition " << cond << " (1-norm), above the limit "
       << options_.max_row_condition << "; the CoM's unstable mode e^(omega delta) = " << std::exp(omega_ * model_.sample_time())
       << " is a zero of the ZMP output, so the condition grows like e^(omega delta N) and double precision cannot solve "
          "the QP reliably: a horizon of at most "
       << longest << " samples here";
    throw IllConditionedError(os.str());
  }
}

void LqrTubeAxis::tightened_bounds(int k, Eigen::VectorXd& lo, Eigen::VectorXd& hi) const {
  // The one computation of the restricted ZMP rows (step's QP, condensed_qp and horizon_bounds).
  for (int j = 1; j <= N_; ++j) {
    const int s = std::min(k + j, padded_ - 1);
    lo(j - 1) = box_lower_(s) - zref_(s) + tight_lo_(j);
    hi(j - 1) = box_upper_(s) - zref_(s) - tight_up_(j);
  }
}

void LqrTubeAxis::fill_bounds(int k) { tightened_bounds(k, lo_, hi_); }

const AxisStepResult& LqrTubeAxis::step(int k, const Eigen::Vector3d& x) {
  if (k < 0 || k >= padded_ - 1) {
    throw InvalidValueError("LqrTubeAxis::step: sample " + std::to_string(k) + " outside 0.." + std::to_string(padded_ - 2));
  }
  fill_bounds(k);
  for (int i = 0; i < 3; ++i) e0_(i) = x(i) - ref_states_(k, i);
  const QpResult& r = solver_.solve(e0_, lo_, hi_);
  AxisStepResult& s = result_;
  s.status = r.status;
  s.iterations = r.iterations;
  s.active = int(r.active_set.size());
  s.solve_time = r.solve_time;
  s.used_previous_plan = r.status != QpStatus::kOptimal;
  s.objective = s.used_previous_plan ? std::numeric_limits<double>::quiet_NaN() : r.objective;
  if (!s.used_previous_plan) {
    previous_c_.accept(r.x);
  } else {
    // The previous plan shifted by one sample, then c = 0.
    previous_c_.shift();
  }
  s.c0 = previous_c_.first();
  double fe = 0.0;
  for (int i = 0; i < 3; ++i) fe += lqr_.F(0, i) * e0_(i);
  s.input = fe + ref_inputs_(k) + s.c0;
  return s;
}

void LqrTubeAxis::horizon_bounds(int k, Eigen::VectorXd* lower, Eigen::VectorXd* upper, Eigen::VectorXd* rlower,
                                 Eigen::VectorXd* rupper) const {
  lower->resize(N_);
  upper->resize(N_);
  rlower->resize(N_);
  rupper->resize(N_);
  tightened_bounds(k, *rlower, *rupper);
  for (int j = 1; j <= N_; ++j) {
    const int s = std::min(k + j, padded_ - 1);
    (*lower)(j - 1) = box_lower_(s);
    (*upper)(j - 1) = box_upper_(s);
    (*rlower)(j - 1) += zref_(s);
    (*rupper)(j - 1) += zref_(s);
  }
}

QpProblem LqrTubeAxis::condensed_qp(int k, const Eigen::Vector3d& x) const {
  Eigen::VectorXd lo(N_), hi(N_);
  tightened_bounds(k, lo, hi);
  const Eigen::VectorXd e0 = x - ref_states_.row(k).transpose();
  return solver_.condensed(e0, lo, hi);
}

std::string LqrTubeAxis::describe_restriction(int k) const {
  (void)k;  // the tube's tightening is the same at every sample
  std::ostringstream os;
  os << "LQR tube: tightening at N = " << N_ << ": upper " << tight_up_(N_) << ", lower " << tight_lo_(N_)
     << " (the same at every sample), rho(Phi) = " << lqr_.spectral_radius << (options_.restriction ? "" : "; restriction off");
  return os.str();
}

}  // namespace tubempc
