// The tubempc subcommands sets, run, qp-solve and walk-qps: a scenario's sets, its closed loop, one QP, a walk's QPs (commands.hpp).
#include "commands.hpp"

#include <algorithm>
#include <iostream>
#include <optional>

#include "tubempc/common/errors.hpp"
#include "tubempc/exact/qp_oracle.hpp"
#include "tubempc/experiment/gait_experiment.hpp"
#include "tubempc/io/files.hpp"
#include "tubempc/io/gait_scenario.hpp"
#include "tubempc/io/qp_json.hpp"
#include "tubempc/io/scenario.hpp"
#include "tubempc/mpc/is_mpc.hpp"
#include "tubempc/qp/dense_qp_solver.hpp"
#include "tubempc/qp/proximal_qp_solver.hpp"
#include "tubempc/report/gait_run_artifacts.hpp"
#include "tubempc/report/gait_sets.hpp"
#include "tubempc/report/lti_sets.hpp"
#include "tubempc/report/walk_qps.hpp"
#include "tubempc/sim/closed_loop.hpp"

namespace tubempc::cli {

namespace {

int cmd_gait_sets(const SetsCommand& c) {
  std::cout << gait_sets_report(gait_scenario_of(c.scenario, c.limits, c.formulation, false), c.sample);
  return 0;
}

int cmd_gait_run(const RunCommand& c) {
  GaitScenario s = gait_scenario_of(c.scenario, c.limits, c.formulation, c.nominal);
  if (!c.disturbance.empty()) check_draws_scenario_disturbance(s, "--disturbance " + c.disturbance);
  if (!c.disturbance.empty())
    for (auto& a : s.axis) a.generator.kind = parse_disturbance_kind(c.disturbance);
  if (c.terminal) throw InvalidValueError("--terminal: the gait's LQR tube has no terminal tail");
  if (c.steps >= 0) throw InvalidValueError("--steps " + std::to_string(c.steps) + ": a gait scenario runs every sample of its plan (--steps is for LTI scenarios)");
  OutputDirectory out(c.out_dir, "-o");
  std::optional<OutputDirectory> dump;
  if (!c.dump_dir.empty()) {
    check_distinct_outputs(c.out_dir, "-o", c.dump_dir, "--dump-qp");
    dump.emplace(c.dump_dir, "--dump-qp");
  }
  GaitExperiment g = build_gait_experiment(s);
  if (g.plan.samples > c.max_steps) {
    throw ResourceLimitError("the plan has " + std::to_string(g.plan.samples) + " samples, above the limit of " +
                             std::to_string(c.max_steps) + " (--max-steps)");
  }
  if (s.plan.has_height_changes())
    std::cout << "note: the plan's contacts change height (z); the constant-height LIP runs it in the plane\n";
  const GaitRunResult r = g.run();
  if (dump) {
    for (size_t k = 0; k < r.log.size(); ++k) {
      for (int a = 0; a < 2; ++a) {
        const Eigen::Vector3d& x = r.log[k].x[a];
        const QpProblem qp = g.axis(a).condensed_qp(int(k), x);
        dump->write(std::string("qp_") + (a == 0 ? "x_" : "y_") + std::to_string(k) + ".json", qp_to_json(qp));
      }
    }
  }
  const std::string text = write_gait_run_artifacts(out, s.name, g, r);
  if (dump) dump->commit();
  out.commit();
  std::cout << text;
  return 0;
}

}  // namespace

int execute(const SetsCommand& c) {
  if (is_gait(c)) return cmd_gait_sets(c);
  std::cout << lti_sets_report(load(c));
  return 0;
}

int execute(const RunCommand& c) {
  if (is_gait(c)) return cmd_gait_run(c);
  Scenario s = load(c);
  if (!c.disturbance.empty()) s.simulation_disturbance.kind = parse_disturbance_kind(c.disturbance);
  if (c.steps >= 0) s.steps = int(std::min<long>(c.steps, 1000000000L));
  if (s.steps < 1) throw InvalidValueError("simulation.steps: " + std::to_string(s.steps) + " steps; a run needs at least 1");
  if (s.steps > c.max_steps) {
    throw ResourceLimitError((c.steps >= 0 ? "--steps" : "simulation.steps") + std::string(": ") + std::to_string(s.steps) +
                             " steps, above the limit of " + std::to_string(c.max_steps) + " (--max-steps)");
  }
  // Every output folder is checked before any work, and all appear together at the end.
  OutputDirectory out(c.out_dir, "-o");
  std::optional<OutputDirectory> dump;
  if (!c.dump_dir.empty()) {
    check_distinct_outputs(c.out_dir, "-o", c.dump_dir, "--dump-qp");
    dump.emplace(c.dump_dir, "--dump-qp");
  }
  RestrictedConstraintMpc mpc = scenario_mpc(s, c.nominal ? std::optional<bool>(false) : std::nullopt,
                                             c.terminal ? std::optional<bool>(true) : std::nullopt);
  // The log keeps x, y, u, c_0, w and five numbers per step; the CSV about 25 bytes a number.
  const double per_step = double(s.system.state_dim() + s.system.output_dim() + 2 * s.system.input_dim() +
                                 s.system.disturbance_dim() + 6);
  check_memory_estimate("simulation.steps = " + std::to_string(s.steps) + " (the trajectory log and its CSV)",
                        per_step * (8.0 + 25.0) * s.steps + 200.0 * s.steps, s.mpc.max_memory_bytes);
  DisturbanceGenerator gen(s.disturbance, s.simulation_disturbance);
  const ClosedLoopResult r = simulate_closed_loop(mpc, s.x0, s.steps, gen);
  if (dump) {
    for (const auto& step : r.log) dump->write("qp_" + std::to_string(step.k) + ".json", qp_to_json(mpc.qp_at(step.x)));
  }
  out.write("trajectory.csv", r.to_csv().to_string());
  out.write("summary.json", r.summary.to_json());
  if (dump) dump->commit();
  out.commit();
  std::cout << "wrote " << (out.target() / "trajectory.csv").string() << " and " << (out.target() / "summary.json").string()
            << ": " << r.summary.output_violations << " output and " << r.summary.input_violations << " input violations, "
            << r.summary.infeasible_steps << " infeasible QPs in " << r.summary.steps << " steps\n";
  if (r.summary.infeasible_initial_state) std::cout << "infeasible initial state: " << r.summary.first_infeasibility << "\n";
  return 0;
}

int execute(const QpSolveCommand& c) {
  const std::string text = read_input(c.qp_file, c.limits, "QP file ");
  const QpProblem qp = qp_from_json(text);
  // x with 17 significant digits (format_double), which read back as the same doubles.
  auto vector_text = [](const Eigen::VectorXd& x) {
    std::string t = "[";
    for (Eigen::Index i = 0; i < x.size(); ++i) t += (i ? ", " : "") + format_double(x(i));
    return t + "]";
  };
  if (c.solver == "exact") {
    ExactQpOptions exact;
    exact.max_work = c.exact_max_work;
    const ExactQpSolution ex = solve_qp_exact(qp, exact);
    std::cout << "status: " << to_string(ex.status) << "\nobjective: " << format_double(ex.objective)
              << "\nobjective_exact: " << ex.objective_exact << "\n";
    if (!ex.message.empty()) std::cout << "message: " << ex.message << "\n";
    if (ex.status == QpStatus::kOptimal) std::cout << "x: " << vector_text(ex.x) << "\n";
    return 0;
  }
  QpSettings settings;
  settings.max_memory_bytes = c.limits.max_memory_mb * kMiB;
  const QpResult r = solve_dense_qp(qp, settings);
  std::cout << "status: " << to_string(r.status) << "\nobjective: " << format_double(r.objective)
            << "\niterations: " << r.iterations << "\nprimal_residual: " << format_double(r.primal_residual)
            << "\ndual_residual: " << format_double(r.dual_residual) << "\nactive: " << r.active_set.size()
            << "\nsolve_time_us: " << r.solve_time * 1e6 << "\n";
  if (!r.message.empty()) std::cout << "message: " << r.message << "\n";
  if (r.status == QpStatus::kOptimal) std::cout << "x: " << vector_text(r.x) << "\n";
  if (r.status == QpStatus::kUnbounded) std::cout << "direction: " << vector_text(r.unbounded_direction) << "\n";
  return 0;
}

int execute(const WalkQpsCommand& c) {
  OutputDirectory out(c.out_dir, "-o");
  WalkQpsOptions o;
  o.horizon = c.horizon;
  o.delta = c.delta;
  o.zmp_tracking_weight = c.beta;
  o.com_height = c.com_height;
  o.tail = c.tail == "truncated" ? IsMpcTail::kTruncated : c.tail == "periodic" ? IsMpcTail::kPeriodic : IsMpcTail::kAnticipative;
  o.max_memory_bytes = std::uint64_t(c.limits.max_memory_mb) * kMiB;
  const WalkQpsSummary w = write_walk_qps(o, out);
  out.commit();
  std::cout << "wrote " << w.qps << " IS-MPC QPs and walk.csv to " << out.target().string() << " (" << w.infeasible
            << " infeasible, " << w.fallbacks << " answered by the dense fallback)\n";
  return 0;
}

}  // namespace tubempc::cli
