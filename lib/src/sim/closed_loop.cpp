#include "tubempc/sim/closed_loop.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <sstream>

#include "tubempc/common/errors.hpp"
#include "tubempc/mpc/shifted_plan.hpp"

namespace tubempc {

double bounds_margin(const Bounds& b, const Eigen::VectorXd& v) {
  double m = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < b.size(); ++i) m = std::min({m, v(i) - b.lower(i), b.upper(i) - v(i)});
  return m;
}

std::function<double(const Eigen::VectorXd&)> lti_badness(const LtiSystem& sys, const Eigen::VectorXd& x,
                                                          const Eigen::VectorXd& u, const Bounds& output, const Bounds& state) {
  const Eigen::VectorXd nominal = sys.A() * x + sys.B() * u;
  return [C = sys.C(), D = sys.D(), nominal, output, state](const Eigen::VectorXd& w) {
    const Eigen::VectorXd xn = nominal + D * w;
    return -std::min(bounds_margin(output, C * xn), bounds_margin(state, xn));
  };
}

std::string ClosedLoopSummary::to_json() const {
  // Infinite margins (no constraint of that kind) are written as null.
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::ordered_json j;
  j["steps"] = steps;
  j["output_violations"] = output_violations;
  j["input_violations"] = input_violations;
  j["state_violations"] = state_violations;
  j["infeasible_steps"] = infeasible_steps;
  j["infeasible_initial_state"] = infeasible_initial_state;
  j["first_infeasibility"] = first_infeasibility;
  j["worst_output_margin"] = num(worst_output_margin);
  j["worst_input_margin"] = num(worst_input_margin);
  j["worst_state_margin"] = num(worst_state_margin);
  j["final_output"] = num(final_output);
  return j.dump(2) + "\n";
}

CsvTable ClosedLoopResult::to_csv() const {
  CsvTable t;
  if (log.empty()) return t;
  const auto& s0 = log.front();
  t.header.push_back("k");
  for (Eigen::Index i = 0; i < s0.x.size(); ++i) t.header.push_back("x" + std::to_string(i));
  for (Eigen::Index i = 0; i < s0.y.size(); ++i) t.header.push_back("y" + std::to_string(i));
  for (Eigen::Index i = 0; i < s0.u.size(); ++i) t.header.push_back("u" + std::to_string(i));
  for (Eigen::Index i = 0; i < s0.c0.size(); ++i) t.header.push_back("c" + std::to_string(i));
  for (Eigen::Index i = 0; i < s0.w.size(); ++i) t.header.push_back("w" + std::to_string(i));
  for (const char* h : {"qp_status", "iterations", "solve_time_us", "output_margin", "input_margin"}) t.header.push_back(h);
  for (const auto& s : log) {
    std::vector<double> r{double(s.k)};
    for (const Eigen::VectorXd* v : {&s.x, &s.y, &s.u, &s.c0, &s.w}) r.insert(r.end(), v->data(), v->data() + v->size());
    r.push_back(static_cast<double>(static_cast<int>(s.status)));
    r.push_back(s.iterations);
    r.push_back(s.solve_time * 1e6);
    r.push_back(s.output_margin);
    r.push_back(s.input_margin);
    t.rows.push_back(std::move(r));
  }
  return t;
}

ClosedLoopResult simulate_closed_loop(RestrictedConstraintMpc& mpc, const Eigen::VectorXd& x0, int steps,
                                      DisturbanceGenerator& disturbance) {
  const LtiSystem& sys = mpc.system();
  const Eigen::Index m = sys.input_dim();
  const int N = mpc.options().horizon;
  // The original (unrestricted) constraints, for the margins of the true system.
  const Bounds Y{mpc.output_bounds().lower.row(0).transpose(), mpc.output_bounds().upper.row(0).transpose()};
  const Bounds U{mpc.input_bounds().lower.row(0).transpose(), mpc.input_bounds().upper.row(0).transpose()};
  const Bounds X{mpc.state_bounds().lower.row(0).transpose(), mpc.state_bounds().upper.row(0).transpose()};
  ClosedLoopResult res;
  ClosedLoopSummary& sum = res.summary;
  sum.worst_output_margin = sum.worst_input_margin = sum.worst_state_margin = std::numeric_limits<double>::infinity();
  Eigen::VectorXd x = x0;
  ShiftedPlan plan(N, m);  // the fallback (mpc/shifted_plan.hpp)
  for (int k = 0; k < steps; ++k) {
    ClosedLoopStep s;
    s.k = k;
    s.x = x;
    s.y = sys.C() * x;
    const MpcSolution& sol = mpc.solve(x);
    s.status = sol.status;
    s.iterations = sol.qp.iterations;
    s.solve_time = sol.qp.solve_time;
    if (sol.status == MpcStatus::kOptimal) {
      plan.accept(sol.c);
    } else {
      // Documented rule: the previous plan shifted by one step (zeros enter at the end).
      plan.shift();
      ++sum.infeasible_steps;
      if (sum.first_infeasibility.empty()) sum.first_infeasibility = "step " + std::to_string(k) + ": " + sol.message;
      if (k == 0) {
        sum.infeasible_initial_state = true;
        s.status = MpcStatus::kInfeasibleInitialState;
      }
    }
    s.c0 = plan.first_block();
    s.u = mpc.lqr().F * (x - mpc.target().state) + mpc.target().input + s.c0;
    s.output_margin = bounds_margin(Y, s.y);
    s.input_margin = bounds_margin(U, s.u);
    const double state_margin = bounds_margin(X, x);
    s.w = disturbance.next(k, lti_badness(sys, x, s.u, Y, X));
    sum.worst_state_margin = std::min(sum.worst_state_margin, state_margin);
    if (state_margin < -1e-9) ++sum.state_violations;
    sum.worst_output_margin = std::min(sum.worst_output_margin, s.output_margin);
    sum.worst_input_margin = std::min(sum.worst_input_margin, s.input_margin);
    if (s.output_margin < -1e-9) ++sum.output_violations;
    if (s.input_margin < -1e-9) ++sum.input_violations;
    x = sys.A() * x + sys.B() * s.u + sys.D() * s.w;
    res.log.push_back(std::move(s));
  }
  sum.steps = steps;
  sum.final_output = res.log.empty() ? 0.0 : res.log.back().y(0);
  return res;
}

}  // namespace tubempc
