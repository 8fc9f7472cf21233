// The tubempc program: subcommands only parse their arguments and dispatch to the library.
// Bad input (arguments, files, values, limits): one line "tubempc: error: ..." on stderr and
// exit code 2; an output that cannot be written: exit 1. Outputs appear all together or not at
// all (OutputDirectory).
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <variant>
#include <sstream>
#include <thread>

#include "command_line.hpp"
#include "tubempc/common/errors.hpp"
#include "tubempc/exact/certificates.hpp"
#include "tubempc/formulations/is_mpc_certificate.hpp"
#include "tubempc/exact/qp_oracle.hpp"
#include "tubempc/experiment/gait_experiment.hpp"
#include "tubempc/experiment/synthetic_log.hpp"
#include "tubempc/fit/gait_log.hpp"
#include "tubempc/gait/balance.hpp"
#include "tubempc/gait/lip_residual.hpp"
#include "tubempc/io/report_builder.hpp"
#include "tubempc/robot/robot_filmstrip.hpp"
#include "tubempc/report/robot_report.hpp"
#include "tubempc/report/robot_studies.hpp"
#include "tubempc/fit/lip_fit.hpp"
#include "tubempc/experiment/log_deviation.hpp"
#include "tubempc/report/bench_compare.hpp"
#include "tubempc/report/history_page.hpp"
#include "tubempc/report/history_store.hpp"
#include "tubempc/gait/footstep_plan.hpp"
#include "tubempc/io/files.hpp"
#include "tubempc/io/qp_json.hpp"
#include "tubempc/io/gait_scenario.hpp"
#include "tubempc/io/plan.hpp"
#include "tubempc/io/text_limits.hpp"
#include "tubempc/io/scenario.hpp"
#include "tubempc/model/lti_system.hpp"
#include "tubempc/mpc/is_mpc.hpp"
#include "tubempc/qp/dense_qp_solver.hpp"
#include "tubempc/qp/proximal_qp_solver.hpp"
#include "tubempc/report/compare.hpp"
#include "tubempc/report/gait_run_artifacts.hpp"
#include "tubempc/report/gait_sets.hpp"
#include "tubempc/report/lti_sets.hpp"
#include "tubempc/report/walk_qps.hpp"
#include "tubempc/report/margins.hpp"
#include "tubempc/report/reproduce.hpp"
#include "tubempc/report/sweep.hpp"
#include "tubempc/sets/reachable_sets.hpp"
#include "tubempc/sim/closed_loop.hpp"

using namespace tubempc;
namespace fs = std::filesystem;

namespace {

constexpr std::uint64_t kMiB = std::uint64_t(1) << 20;

// --threads beyond the machine's cores only costs memory (each worker holds a closed loop).
void check_threads(int threads) {
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  if (threads > int(hw)) {
    throw InvalidValueError("--threads " + std::to_string(threads) + ": this machine has " + std::to_string(hw) +
                            " cores; more threads than cores do not run faster");
  }
}

template <class C>
Scenario load(const C& c) {
  Scenario s = load_scenario(c.scenario, c.limits.max_input_mb * kMiB);
  s.mpc.max_memory_bytes = c.limits.max_memory_mb * kMiB;
  return s;
}

template <class C>
bool is_gait(const C& c) {
  std::string text;
  try {
    text = read_file(c.scenario, c.limits.max_input_mb * kMiB);
  } catch (const InputFileError& e) {
    throw ScenarioError(std::string("scenario file ") + e.what());
  }
  return is_gait_scenario_text(text);
}

// The scenario with --formulation applied (a registry key) and, with --nominal, the formulation's
// nominal counterpart.
GaitScenario gait_scenario_of(const std::string& scenario, const cli::Limits& limits, const std::string& formulation, bool nominal) {
  GaitScenario s = load_gait_scenario(scenario, limits.max_input_mb * kMiB);
  if (!formulation.empty()) s.formulation = default_formulations().at(formulation, "--formulation").key;
  if (nominal) {
    s.formulation = default_formulations().nominal_of(s.formulation);
  }
  return s;
}

int cmd_gait_sets(const cli::SetsCommand& c) {
  std::cout << gait_sets_report(gait_scenario_of(c.scenario, c.limits, c.formulation, false), c.sample);
  return 0;
}

int cmd_gait_run(const cli::RunCommand& c) {
  GaitScenario s = gait_scenario_of(c.scenario, c.limits, c.formulation, c.nominal);
  if (!c.disturbance.empty() && s.robot)
    throw InvalidValueError("--disturbance " + c.disturbance + ": not for a scenario on the robot (plant.kind: mujoco): its "
                            "disturbance is its own; a push is plant.push");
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

int execute(const cli::SetsCommand& c) {
  if (is_gait(c)) return cmd_gait_sets(c);
  std::cout << lti_sets_report(load(c));
  return 0;
}

int execute(const cli::RunCommand& c) {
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

int execute(const cli::QpSolveCommand& c) {
  std::string text;
  try {
    text = read_file(c.qp_file, c.limits.max_input_mb * kMiB);
  } catch (const InputFileError& e) {
    throw ScenarioError(std::string("QP file ") + e.what());
  }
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

int execute(const cli::WalkQpsCommand& c) {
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

int execute(const cli::ReproduceCommand& c) {
  reproduce(c.out_dir, c.section, !c.no_figures);
  std::cout << "wrote " << (fs::path(c.out_dir) / "report.md").string() << "\n";
  return 0;
}

int execute(const cli::MarginsCommand& c) {
  if (!is_gait(c)) throw ScenarioError("margins: " + c.scenario + " is not a gait scenario (kind: gait)");
  check_threads(c.threads);
  const GaitScenario s = load_gait_scenario(c.scenario, c.limits.max_input_mb * kMiB);
  OutputDirectory out(c.out_dir, "-o");
  MarginOptions o;
  o.threads = c.threads;
  o.random_seeds = c.seeds;
  o.relative_precision = c.precision;
  o.progress = ::isatty(2) != 0;
  const MarginTable t = robustness_margins(s, o);
  const std::string md = t.to_markdown();
  out.write("margins.md", md);
  std::string codes;
  for (size_t i = 0; i < t.formulations.size(); ++i) codes += (i ? ", " : "") + std::to_string(i) + " " + t.formulations[i];
  out.write("margins.csv", "# formulation: " + codes + "; direction: 17, 18, 19 "
                           "(paper eqs.), 1 omega+, -1 omega-; generator: 1 constant+, 2 constant-, 3 flip, 4 random, "
                           "5 adversarial, 0 zero\n" + t.to_csv().to_string());
  out.write("margins.json", t.to_json());
  out.commit();
  std::cout << md << "(" << t.cells.size() << " cells in " << format_double(t.seconds) << " s on " << t.threads
            << " threads; wrote " << (out.target() / "margins.md").string() << ", .csv, .json)\n";
  return 0;
}

int execute(const cli::RobotReportCommand& c) {
  if (!is_gait(c)) throw ScenarioError("robot-report: " + c.scenario + " is not a gait scenario (kind: gait)");
  check_threads(c.threads);
  const GaitScenario s = load_gait_scenario(c.scenario, c.limits.max_input_mb * kMiB);
  RobotReportOptions o = c.quick ? RobotReportOptions::Quick() : RobotReportOptions();
  o.plans_dir = c.plans_hrp4.empty() ? fs::path(c.scenario).parent_path() / ".." / "plans" / "lwc-hrp4" : fs::path(c.plans_hrp4);
  o.threads = c.threads;
  o.figures = !c.no_figures;
  o.progress = ::isatty(2) != 0;
  const RobotReportTimes t = write_robot_report(s, c.out_dir, o);
  std::cout << "wrote " << (fs::path(c.out_dir) / "report.md").string() << ": the push-margin table's " << t.push_cells << " cells in "
            << format_double(t.push_seconds) << " s on " << t.threads << " threads, the whole report in " << format_double(t.seconds) << " s\n";
  return 0;
}

int execute(const cli::FitCommand& c) {
  check_output_file(c.out_dir, "-o", {fs::path(c.log_file)});
  GaitLogOptions lo;
  lo.columns = GaitLogColumns::parse_mapping(c.columns);
  const GaitLog log = load_gait_log(c.log_file, lo, c.limits.max_input_mb * kMiB);
  LipFitOptions o;
  o.loss = c.loss == "huber" ? LipFitOptions::Loss::kHuber : c.loss == "none" ? LipFitOptions::Loss::kNone : LipFitOptions::Loss::kCauchy;
  o.window = c.window;
  o.confidence = c.confidence;
  o.push_window = c.push_window;
  const LipFitResult r = fit_lip(log, o);
  std::cout << r.BriefReport();
  for (Eigen::Index g : log.gaps)
    std::cout << "gap: t = " << format_double(log.t(g)) << " .. " << format_double(log.t(g + 1)) << " s (not spanned by the fit)\n";
  // Only a checked result becomes a fragment: REFUSED, FAILED and NO_CONVERGENCE exit 2.
  if (r.status != LipFitResult::Status::kConverged) {
    throw InvalidValueError(std::string("fit ") +
                            (r.status == LipFitResult::Status::kRefused ? "refused" : r.status == LipFitResult::Status::kFailed ? "failed" : "did not converge") +
                            ", no fragment written: " + r.message);
  }
  LipFitResult out = r;
  if (c.deviation_horizon > 0) {
    for (const AxisLogDeviation& d : add_log_deviation(log, c.deviation_horizon, &out)) std::cout << d.describe() << "\n";
  }
  write_file_atomic(c.out_dir, out.to_yaml(c.log_file));
  std::cout << "wrote " << c.out_dir << "\n";
  return 0;
}

int execute(const cli::SimulateLogCommand& c) {
  check_output_file(c.out_dir, "-o", {fs::path(c.scenario)});
  const GaitScenario s = load_gait_scenario(c.scenario, c.limits.max_input_mb * kMiB);
  GaitExperiment g = build_gait_experiment(s);
  const GaitRunResult run = simulate_gait(g.plan, *g.x, *g.y, g.plant);
  LogNoise n;
  n.position_sigma = c.noise;
  n.velocity_sigma = c.velocity_noise;
  n.outlier_fraction = c.outliers;
  n.outlier_size = c.outlier_size;
  n.velocity = !c.no_velocity;
  n.seed = c.seed;
  const GaitLog log = make_gait_log(run, n);
  std::ostringstream head;
  head << "# tubempc simulate-log " << c.scenario << ": omega* = " << format_double(g.plant.omega) << " (h* = "
       << format_double(s.gravity / (g.plant.omega * g.plant.omega)) << " m), noise " << format_double(c.noise) << " m / "
       << format_double(c.velocity_noise) << " m/s, outliers " << format_double(c.outliers) << " x "
       << format_double(c.outlier_size) << " m, seed " << c.seed << "\n";
  write_file_atomic(c.out_dir, head.str() + log.to_csv());
  std::cout << "wrote " << c.out_dir << ": " << log.size() << " samples, omega* = " << format_double(g.plant.omega) << "\n";
  return 0;
}

int execute(const cli::CompareCommand& c) {
  if (!is_gait(c)) throw ScenarioError("compare: " + c.scenario + " is not a gait scenario (kind: gait)");
  const GaitScenario base = load_gait_scenario(c.scenario, c.limits.max_input_mb * kMiB);
  std::string bench_table;  // checked before any work
  if (!c.bench_json.empty()) {
    std::string text;
    try {
      text = read_file(c.bench_json, c.limits.max_input_mb * kMiB);
    } catch (const InputFileError& e) {
      throw ScenarioError(std::string("--bench: ") + e.what());
    }
    bench_table = benchmark_table_markdown(text, c.bench_json);
  }
  OutputDirectory out(c.out_dir, "-o");
  std::vector<GaitScenario> runs;
  std::string skipped, height_notes;
  if (c.plans_dir.empty()) {
    runs.push_back(base);
  } else {
    std::vector<fs::path> files;
    if (!fs::is_directory(c.plans_dir)) throw InvalidValueError("--plans: '" + c.plans_dir + "' is not a folder");
    for (const auto& e : fs::directory_iterator(c.plans_dir))
      if (e.path().extension() == ".yaml") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files) {
      try {
        const PlanePlan plan = load_plan(f);
        GaitScenario s = scenario_on_plan(base, plan, "file " + f.filename().string());
        if (s.com_height != plan.com_height) {
          height_notes += "- " + f.filename().string() + ": the plan states com_height " + format_double(plan.com_height) +
                          " m; the scenario's model.com_height " + format_double(s.com_height) + " m is used\n";
        }
        runs.push_back(s);
      } catch (const ScenarioError& e) {
        skipped += "- " + f.filename().string() + ": " + e.what() + "\n";
      }
    }
  }
  if (runs.empty()) {
    throw InvalidValueError("--plans: '" + c.plans_dir + "' holds no readable plan (*.yaml)" +
                            (skipped.empty() ? std::string() : "; refused: " + skipped.substr(2, skipped.find('\n') - 2) + " ..."));
  }
  CompareOptions o;
  o.margins = c.with_margins;
  std::vector<ComparisonReport> reports;
  for (const GaitScenario& s : runs) {
    reports.push_back(compare_formulations(s, o));
    if (::isatty(2)) std::cerr << "\rcompare: " << reports.size() << "/" << runs.size() << " plans" << std::flush;
  }
  if (::isatty(2)) std::cerr << "\n";
  const std::string head = comparison_preamble("tubempc compare " + c.scenario + (c.plans_dir.empty() ? std::string() : " --plans " + c.plans_dir),
                                                base, skipped, height_notes, o);
  std::string md = comparison_markdown(reports, head);
  if (!bench_table.empty()) md += "\n" + bench_table;
  out.write("compare.md", md);
  out.write("compare.tex", comparison_latex(reports));
  out.write("compare.csv", comparison_csv(reports).to_string());
  ReportBuilder rb;
  rb.output = &out;
  rb.figures = !c.no_figures;
  comparison_figures(reports, rb);
  out.commit();
  std::cout << md << "wrote " << (out.target() / "compare.md").string() << ", compare.tex, compare.csv\n";
  return 0;
}

int execute(const cli::SweepCommand& c) {
  check_threads(c.threads);
  const SweepGrid g = load_sweep_grid(c.grid);
  SweepOptions o;
  o.threads = c.threads;
  o.max_work = c.max_work;
  o.progress = ::isatty(2) != 0;
  if (!c.shard.empty()) {
    const size_t slash = c.shard.find('/');
    try {
      if (slash == std::string::npos) throw std::invalid_argument("no /");
      size_t used = 0;
      o.shard = std::stoi(c.shard.substr(0, slash), &used);
      if (used != slash) throw std::invalid_argument("i");
      const std::string n = c.shard.substr(slash + 1);
      o.shards = std::stoi(n, &used);
      if (used != n.size()) throw std::invalid_argument("n");
    } catch (const std::exception&) {
      throw InvalidValueError("--shard: '" + c.shard + "' is not i/n");
    }
  }
  for (const std::string& n : g.notes) std::cout << "sweep: note: " << n << "\n";
  const SweepRun r = run_sweep(g, c.out_dir, o);
  for (const std::string& n : r.redone) std::cout << "sweep: redone (the cell file was invalid): " << n << "\n";
  std::cout << "sweep: " << r.cells_total << " cells in the grid, " << r.cells_in_shard << " in this shard: " << r.cells_run
            << " run, " << r.cells_skipped << " already done; " << format_double(r.seconds) << " s; wrote "
            << (fs::path(c.out_dir) / (o.shards == 1 ? "sweep.csv" : "sweep_shard_" + std::to_string(o.shard) + "_of_" +
                                                                          std::to_string(o.shards) + ".csv")).string()
            << "\n";
  return 0;
}

int execute(const cli::MergeCommand& c) {
  std::vector<fs::path> dirs(c.merge_dirs.begin(), c.merge_dirs.end());
  merge_sweeps(dirs, c.out_dir);
  std::cout << "wrote " << (fs::path(c.out_dir) / "sweep.csv").string() << "\n";
  return 0;
}

int execute(const cli::StandardPlansCommand& c) {
  OutputDirectory out(c.out_dir, "-o");
  for (const PlanePlan& p : standard_plans()) out.write(p.name + ".yaml", plan_to_yaml(p));
  out.commit();
  std::cout << "wrote " << standard_plans().size() << " plans to " << out.target().string() << "\n";
  return 0;
}

int execute(const cli::BenchCompareCommand& c) {
  BenchCompareOptions o;
  o.threshold = c.threshold;
  o.alpha = c.alpha;
  o.any_machine = c.any_machine;
  const BenchComparison r = compare_benchmarks(read_file(c.old_file, c.limits.max_input_mb * kMiB), c.old_file,
                                               read_file(c.new_file, c.limits.max_input_mb * kMiB), c.new_file, o);
  std::cout << r.to_markdown();
  return r.regressions() > 0 ? 1 : 0;
}

int execute(const cli::HistoryCommand& c) {
  HistoryOptions o;
  o.threshold = c.threshold;
  o.alpha = c.alpha;
  std::string why;
  if (!o.IsValid(&why)) throw InvalidValueError("history: " + why);
  // The page may live inside the history folder (reports/history/example/page: the reader takes
  // only the folder's own *.json), never be it or hold it (the page's swap would move the records).
  const fs::path dir = fs::absolute(c.dir).lexically_normal(), page = fs::absolute(c.out_dir).lexically_normal();
  if (path_is_within(dir, page))
    throw InvalidValueError("-o: '" + page.string() + "' is or holds the history folder DIR '" + dir.string() +
                            "' (a subfolder of DIR is fine)");
  OutputDirectory out(c.out_dir, "-o");
  const HistoryAnalysis a = analyse_history(read_history(c.dir, c.limits.max_input_mb * kMiB), o);
  write_history_page(a, out);
  out.commit();
  std::cout << a.summary() << "\nwrote " << (out.target() / "index.html").string() << " and " << a.benchmarks.size()
            << " benchmark figure(s)\n";
  return 0;
}

int execute(const cli::HistoryRecordCommand& c) {
  const HistoryRunKind kind = c.kind == "verify" ? HistoryRunKind::kVerify
                              : c.kind == "bench" ? HistoryRunKind::kBench
                                                  : HistoryRunKind::kReproduce;
  const std::uintmax_t cap = c.limits.max_input_mb * kMiB;
  std::vector<std::pair<std::string, std::string>> inputs;
  for (const std::string& f : c.inputs) inputs.emplace_back(read_file(f, cap), f);
  const HistoryRecord r = make_history_record(kind, inputs, read_file(c.machine, cap), c.machine, c.commit, c.date);
  std::cout << "wrote " << append_history_record(c.dir, r).string() << "\n";
  return 0;
}

int fail(const std::string& message, int code) {
  std::string line = bounded_message(message, 1000);
  for (char& ch : line) {
    if (ch == '\n' || ch == '\r') ch = ' ';
  }
  std::cerr << "tubempc: error: " << line << "\n";
  return code;
}

int execute(std::monostate) { return fail("no subcommand", 2); }

}  // namespace

int main(int argc, char** argv) {
  // A write beyond a file-size limit fails with EFBIG (an IoError) instead of killing the
  // process, so that the staging folder is removed.
  ::signal(SIGXFSZ, SIG_IGN);
  cli::Command c;
  try {
    std::string help;
    c = cli::parse_command_line(std::vector<std::string>(argv + 1, argv + argc), &help, default_formulations().describe());
    if (std::holds_alternative<std::monostate>(c)) {
      std::cout << help;
      return 0;
    }
  } catch (const cli::ArgumentError& e) {
    return fail(e.message + " (tubempc --help)", 2);
  }
  // The subcommands: each options struct has its overload of execute (the parser chose the struct).
  try {
    return std::visit([](const auto& command) { return execute(command); }, c);
  } catch (const IoError& e) {  // an output that could not be written (an Error: caught first)
    return fail(e.what(), 1);
  } catch (const tubempc::Error& e) {  // bad input, refused limits, unreadable input files
    return fail(e.what(), 2);
  } catch (const std::bad_alloc&) {
    return fail("out of memory (the estimates let this through: please report the input)", 1);
  } catch (const std::exception& e) {
    return fail(e.what(), 1);
  }
}
