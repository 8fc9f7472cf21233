#include "tubempc/gait/lqr_tube_gait.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tubempc/common/checks.hpp"
#include "tubempc/common/errors.hpp"
#include "tubempc/gait/balance.hpp"
#include "tubempc/gait/lip_reference.hpp"

namespace tubempc {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
using Clock = std::chrono::steady_clock;

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const size_t i = std::min(v.size() - 1, size_t(q * double(v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(i), v.end());
  return v[i];
}
}  // namespace

void check_plan_samples(const PlanePlan& plan, double dt, int horizon) {
  const double samples = plan.duration() / dt + double(horizon) + 2.0;
  if (!(samples <= double(kMaxPlanSamples))) {
    std::ostringstream os;
    os.precision(6);
    os << "sampling.delta = " << dt << " s: the plan's " << plan.duration() << " s and the horizon " << horizon << " need " << samples
       << " samples, above the limit of " << kMaxPlanSamples << " (about 1 kB each in the closed loop's log)";
    throw ResourceLimitError(os.str());
  }
}

SampledPlan sample_plan(const PlanePlan& plan, double dt, int horizon) {
  if (!(dt > 0) || !std::isfinite(dt)) throw InvalidValueError("sample_plan: dt = " + std::to_string(dt) + " must be positive");
  if (horizon < 1) throw InvalidValueError("sample_plan: horizon = " + std::to_string(horizon) + " must be >= 1");
  validate_plan(plan);
  check_plan_samples(plan, dt, horizon);
  SampledPlan s;
  s.dt = dt;
  s.horizon = horizon;
  const double T = plan.duration();
  s.samples = int(std::floor(T / dt + 1e-9)) + 1;
  const int padded = s.samples + horizon + 1;
  s.box_lower.resize(padded, 2);
  s.box_upper.resize(padded, 2);
  s.zmp_reference.resize(padded, 2);
  s.sample_phase.resize(size_t(padded));
  const std::vector<PlanePhase> phases = plan.phases();
  for (const PlanePhase& p : phases) s.phase_polygons.push_back(support_polygon_at(plan, p.t_start + 0.5 * p.duration));
  size_t phase = 0;
  for (int k = 0; k < padded; ++k) {
    const double t = std::min(k * dt, T);  // beyond the plan: the final stance held
    while (phase + 1 < phases.size() && t >= phases[phase].t_start + phases[phase].duration) ++phase;
    s.sample_phase[size_t(k)] = int(phase);
    const AxisBox b = zmp_box_at(plan, t);
    for (int a = 0; a < 2; ++a) {
      s.box_lower(k, a) = b.center(a) - b.half(a);
      s.box_upper(k, a) = b.center(a) + b.half(a);
      s.zmp_reference(k, a) = b.center(a);
    }
  }
  return s;
}

bool LqrTubeOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (horizon < 1) return fail("horizon = " + std::to_string(horizon) + " must be >= 1");
  if (!(psi > 0) || !std::isfinite(psi)) return fail("psi = " + std::to_string(psi) + " must be positive");
  if (!(state_weight > 0) || !std::isfinite(state_weight))
    return fail("state_weight = " + std::to_string(state_weight) + " must be positive");
  if (!(input_weight > 0) || !std::isfinite(input_weight))
    return fail("input_weight = " + std::to_string(input_weight) + " must be positive");
  if (!(max_row_condition > 1)) return fail("max_row_condition = " + std::to_string(max_row_condition) + " must be > 1");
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

void LqrTubeAxis::fill_bounds(int k) {
  for (int j = 1; j <= N_; ++j) {
    const int s = std::min(k + j, padded_ - 1);
    lo_(j - 1) = box_lower_(s) - zref_(s) + tight_lo_(j);
    hi_(j - 1) = box_upper_(s) - zref_(s) - tight_up_(j);
  }
}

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
  for (int j = 1; j <= N_; ++j) {
    const int s = std::min(k + j, padded_ - 1);
    (*lower)(j - 1) = box_lower_(s);
    (*upper)(j - 1) = box_upper_(s);
    (*rlower)(j - 1) = box_lower_(s) + tight_lo_(j);
    (*rupper)(j - 1) = box_upper_(s) - tight_up_(j);
  }
}

QpProblem LqrTubeAxis::condensed_qp(int k, const Eigen::Vector3d& x) const {
  Eigen::VectorXd lo(N_), hi(N_);
  for (int j = 1; j <= N_; ++j) {
    const int s = std::min(k + j, padded_ - 1);
    lo(j - 1) = box_lower_(s) - zref_(s) + tight_lo_(j);
    hi(j - 1) = box_upper_(s) - zref_(s) - tight_up_(j);
  }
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

std::string GaitSummary::to_json() const {
  nlohmann::ordered_json j;
  j["steps"] = steps;
  j["infeasible_steps"] = {infeasible_steps[0], infeasible_steps[1]};
  j["polygon_violations"] = polygon_violations;
  j["min_polygon_margin"] = min_polygon_margin;
  j["max_dcm_error"] = max_dcm_error;
  j["max_dcm_error_axis"] = {max_dcm_error_axis[0], max_dcm_error_axis[1]};
  j["planned_steps"] = planned_steps;
  j["balanced"] = is_balanced(*this);
  j["why_not_balanced"] = balance_failure(*this);
  j["first_dcm_violation"] = first_dcm_violation;
  j["fallen_at"] = fallen_at;
  j["solve_median_us"] = solve_median_us;
  j["solve_p90_us"] = solve_p90_us;
  j["loop_ms"] = loop_ms;
  return j.dump(2) + "\n";
}

CsvTable GaitRunResult::to_csv() const {
  CsvTable t;
  t.header = {"t",        "com_x",   "com_vx",  "zmp_x",   "com_y",   "com_vy",   "zmp_y",    "ref_com_x", "ref_zmp_x",
              "ref_com_y", "ref_zmp_y", "box_x_lo", "box_x_hi", "box_y_lo", "box_y_hi", "w_x",      "w_y",       "u_x",
              "u_y",      "polygon_margin", "dcm_error_x", "dcm_error_y", "status_x", "status_y", "iterations_x",
              "iterations_y", "solve_us_x", "solve_us_y"};
  for (const GaitStepLog& s : log) {
    t.rows.push_back({s.t, s.x[0](0), s.x[0](1), s.x[0](2), s.x[1](0), s.x[1](1), s.x[1](2), s.x_ref[0](0), s.x_ref[0](2),
                      s.x_ref[1](0), s.x_ref[1](2), s.box_lower[0], s.box_upper[0], s.box_lower[1], s.box_upper[1], s.w[0],
                      s.w[1], s.u[0], s.u[1], s.polygon_margin, s.dcm_error[0], s.dcm_error[1], double(int(s.status[0])),
                      double(int(s.status[1])), double(s.iterations[0]), double(s.iterations[1]), s.solve_us[0],
                      s.solve_us[1]});
  }
  return t;
}

GaitRunResult simulate_gait(const SampledPlan& plan, GaitAxisController& ax, GaitAxisController& ay, const GaitPlant& plant) {
  if (!(plant.omega > 0)) throw InvalidValueError("GaitPlant: omega = " + std::to_string(plant.omega) + " must be positive");
  const auto t0 = Clock::now();
  GaitAxisController* axes[2] = {&ax, &ay};
  const LtiSystem P = lip_discrete_closed_form(plant.omega, plan.dt, Eigen::MatrixXd(plant.D));
  const Eigen::Matrix3d A = P.A();
  const Eigen::Vector3d B = P.B();
  DisturbanceGenerator sources[2] = {
      DisturbanceGenerator(Box(Eigen::VectorXd::Constant(1, plant.w_lower[0]), Eigen::VectorXd::Constant(1, plant.w_upper[0])),
                           plant.disturbance[0]),
      DisturbanceGenerator(Box(Eigen::VectorXd::Constant(1, plant.w_lower[1]), Eigen::VectorXd::Constant(1, plant.w_upper[1])),
                           plant.disturbance[1])};
  GaitRunResult out;
  out.log.resize(size_t(plan.samples));
  std::vector<double> times;
  times.reserve(size_t(2 * plan.samples));
  Eigen::Vector3d x[2];
  for (int a = 0; a < 2; ++a) x[a] = axes[a]->reference_states().row(0).transpose();
  GaitSummary& sum = out.summary;
  sum.min_polygon_margin = kInf;
  const double om = plant.omega;  // the true divergent component: the plant's omega* (DESIGN §7)
  for (int k = 0; k < plan.samples; ++k) {
    GaitStepLog& L = out.log[size_t(k)];
    L.t = k * plan.dt;
    for (int a = 0; a < 2; ++a) {
      GaitAxisController& ctl = *axes[a];
      L.x[a] = x[a];
      L.x_ref[a] = ctl.reference_states().row(k).transpose();
      L.box_lower[a] = plan.box_lower(k, a);
      L.box_upper[a] = plan.box_upper(k, a);
      L.dcm_error[a] = std::abs((x[a](0) + x[a](1) / om) - (L.x_ref[a](0) + L.x_ref[a](1) / om));
      const AxisStepResult& r = ctl.step(k, x[a]);
      L.u[a] = r.input;
      L.status[a] = r.status;
      L.iterations[a] = r.iterations;
      L.solve_us[a] = r.solve_time * 1e6;
      times.push_back(L.solve_us[a]);
      if (r.status != QpStatus::kOptimal) ++sum.infeasible_steps[a];
      // The disturbance: the axis's source on W = [lower, upper] (sim/disturbance_source.hpp); the
      // adversary looks one step ahead for the vertex that drives the divergent component
      // furthest from the reference's, plus the ZMP's excess over the next box.
      const double w = sources[a].next(k, [&](const Eigen::VectorXd& cand) {
        const Eigen::Vector3d xn = A * x[a] + B * r.input + plant.D * cand(0);
        const Eigen::Vector3d rn = ctl.reference_states().row(k + 1).transpose();
        return std::abs((xn(0) + xn(1) / om) - (rn(0) + rn(1) / om)) +
               std::max(plan.box_lower(k + 1, a) - xn(2), xn(2) - plan.box_upper(k + 1, a));
      })(0);
      L.w[a] = w;
    }
    L.polygon_margin = plan.polygon(k).signed_distance(Eigen::Vector2d(x[0](2), x[1](2)));
    sum.min_polygon_margin = std::min(sum.min_polygon_margin, L.polygon_margin);
    if (L.polygon_margin < -1e-9) ++sum.polygon_violations;
    const double dcm = std::max(L.dcm_error[0], L.dcm_error[1]);
    sum.max_dcm_error = std::max(sum.max_dcm_error, dcm);
    for (int a = 0; a < 2; ++a) {
      sum.max_dcm_error_axis[a] = std::max(sum.max_dcm_error_axis[a], L.dcm_error[a]);
      if (plant.dcm_limit[a] > 0 && L.dcm_error[a] > plant.dcm_limit[a] && sum.first_dcm_violation < 0) sum.first_dcm_violation = k;
    }
    if (plant.fall_distance > 0 && dcm > plant.fall_distance) {
      sum.fallen_at = k;
      out.log.resize(size_t(k) + 1);
      break;
    }
    for (int a = 0; a < 2; ++a) x[a] = A * x[a] + B * L.u[a] + plant.D * L.w[a];
  }
  sum.steps = int(out.log.size());
  sum.planned_steps = plan.samples;
  sum.solve_median_us = percentile(times, 0.5);
  sum.solve_p90_us = percentile(times, 0.9);
  sum.loop_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  return out;
}

CsvTable horizon_bounds_table(const GaitAxisController& ax, const GaitAxisController& ay, int k, double dt) {
  CsvTable t;
  t.header = {"j", "t", "x_lower", "x_upper", "x_restricted_lower", "x_restricted_upper",
              "y_lower", "y_upper", "y_restricted_lower", "y_restricted_upper"};
  Eigen::VectorXd l[2], u[2], rl[2], ru[2];
  ax.horizon_bounds(k, &l[0], &u[0], &rl[0], &ru[0]);
  ay.horizon_bounds(k, &l[1], &u[1], &rl[1], &ru[1]);
  for (Eigen::Index j = 0; j < l[0].size(); ++j) {
    t.rows.push_back({double(j + 1), (k + j + 1) * dt, l[0](j), u[0](j), rl[0](j), ru[0](j), l[1](j), u[1](j), rl[1](j), ru[1](j)});
  }
  return t;
}

OmegaUncertaintyBound omega_uncertainty_bound(const SampledPlan& plan, double omega, double e) {
  if (!(omega > 0) || !(e >= 0) || !(e < 1)) {
    std::ostringstream os;
    os << "omega_uncertainty_bound: omega = " << omega << ", relative_error = " << e << " (need omega > 0, 0 <= e < 1)";
    throw InvalidValueError(os.str());
  }
  OmegaUncertaintyBound b;
  b.omega = omega;
  b.relative_error = e;
  for (int a = 0; a < 2; ++a) {
    const LipReference ref = lip_reference(omega, plan.dt, plan.zmp_reference.col(a));
    b.max_com_zmp_distance = std::max(b.max_com_zmp_distance, (ref.states.col(0) - ref.states.col(2)).cwiseAbs().maxCoeff());
  }
  const double w2 = omega * omega;
  const double lo = omega * (1 - e), hi = omega * (1 + e);
  b.wbar_exact = std::max(std::abs(lo * lo - w2), std::abs(hi * hi - w2)) * b.max_com_zmp_distance;
  b.wbar_first_order = 2.0 * w2 * e * b.max_com_zmp_distance;
  // h = g / omega^2: h*/h = (omega / omega*)^2.
  b.height_relative_exact[0] = 1.0 / ((1 - e) * (1 - e)) - 1.0;
  b.height_relative_exact[1] = 1.0 / ((1 + e) * (1 + e)) - 1.0;
  b.height_relative_first_order = 2.0 * e;
  return b;
}


}  // namespace tubempc
