#include "command_line.hpp"

#include <CLI/CLI.hpp>

#include "tubempc/sim/disturbance_registry.hpp"

namespace tubempc::cli {

namespace {
// CLI11's messages may span lines; the program prints exactly one.
std::string one_line(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}
}  // namespace

Command parse_command_line(const std::vector<std::string>& args, std::string* help_out, const std::string& formulations) {
  SetsCommand sets_c;
  RunCommand run_c;
  ReproduceCommand rep_c;
  QpSolveCommand qps_c;
  WalkQpsCommand walkq_c;
  MarginsCommand marg_c;
  RobotReportCommand rrep_c;
  FitCommand fit_c;
  SimulateLogCommand slog_c;
  CompareCommand cmp_c;
  SweepCommand swp_c;
  MergeCommand mrg_c;
  StandardPlansCommand plans_c;
  BenchCompareCommand bcmp_c;
  HistoryCommand hist_c;
  HistoryRecordCommand hrec_c;
  CLI::App app{"tubempc: robust MPC by constraint restriction (tube MPC)", "tubempc"};
  const std::string registered = formulations.empty() ? std::string() : "\n\nGait formulations (registry keys):\n" + formulations;
  app.footer(registered);
  app.require_subcommand(1);
  auto nonempty = CLI::Validator(
      [](std::string& s) { return s.empty() ? std::string("must not be empty") : std::string(); }, "PATH");
  auto limits = [&](CLI::App* sub, Limits& l) {
    sub->add_option("--max-memory-mb", l.max_memory_mb, "refuse computations estimated above this memory (default 2048)")
        ->check(CLI::Range(std::uint64_t(1), std::uint64_t(1) << 40));
    sub->add_option("--max-input-mb", l.max_input_mb, "refuse input files larger than this (default 16)")
        ->check(CLI::Range(std::uint64_t(1), std::uint64_t(1) << 20));
  };

  auto* sets = app.add_subcommand("sets", "restricted output/input bounds per prediction step (CSV) and the R_inf summary");
  sets->add_option("scenario", sets_c.scenario, "scenario YAML")->required()->check(nonempty);
  sets->add_option("--formulation", sets_c.formulation, "gait scenarios: this registered formulation instead of the scenario's (see tubempc --help)")->check(nonempty);
  sets->add_option("--sample", sets_c.sample, "gait scenarios: the sample k whose horizon is printed (default 0)")
      ->check(CLI::Range(0L, 100000000L));
  sets->footer(registered);
  limits(sets, sets_c.limits);

  auto* run = app.add_subcommand("run", "simulate the closed loop; writes DIR/trajectory.csv and DIR/summary.json");
  run->add_option("scenario", run_c.scenario, "scenario YAML")->required()->check(nonempty);
  run->add_option("-o,--output", run_c.out_dir, "output folder")->required()->check(nonempty);
  run->add_flag("--nominal", run_c.nominal, "no restriction (the formulation's nominal counterpart)");
  run->add_option("--formulation", run_c.formulation, "gait scenarios: this registered formulation instead of the scenario's (see tubempc --help)")->check(nonempty);
  run->add_flag("--terminal", run_c.terminal, "impose the terminal tail (Gilbert-Tan)");
  // The registered generators (sim/disturbance_registry.hpp); their own keys (pulse_start, ...)
  // come from the scenario's axes.
  std::string generators;
  for (const tubempc::DisturbanceKindSpec& g : tubempc::disturbance_registry().all())
    generators += (generators.empty() ? "" : " | ") + g.name + " (" + g.description + ")";
  run->add_option("--disturbance", run_c.disturbance, "the generator of every axis: " + generators +
                                                      "; a generator's own keys (pulse_start, square_period, ...) are the scenario's")
      ->check(CLI::IsMember(tubempc::disturbance_registry().names()));
  run->footer(registered);
  run->add_option("--steps", run_c.steps, "number of steps, >= 1 (default: the scenario's)")->check(CLI::Range(1L, 1000000000L));
  run->add_option("--max-steps", run_c.max_steps, "refuse runs longer than this (default 1000000)")->check(CLI::Range(1L, 1000000000L));
  run->add_option("--dump-qp", run_c.dump_dir, "write every step's QP as JSON into this folder")->check(nonempty);
  limits(run, run_c.limits);

  auto* rep = app.add_subcommand("reproduce", "the paper's experiments on the embedded scenarios, figures and report.md");
  rep->add_option("-o,--output", rep_c.out_dir, "output folder (default reports/paper)")->check(nonempty);
  rep->add_option("--section", rep_c.section, "only this section (e.g. section2)");
  rep->add_flag("--no-figures", rep_c.no_figures, "write CSV and gnuplot scripts but do not run gnuplot");

  auto* qps = app.add_subcommand("qp-solve", "re-solve a QP file (format: datasets/README.md)");
  qps->add_option("file", qps_c.qp_file, "QP JSON file")->required()->check(nonempty);
  qps->add_option("--solver", qps_c.solver, "dense (Goldfarb-Idnani) or exact (CGAL rationals)")->check(CLI::IsMember({"dense", "exact"}));
  qps->add_option("--exact-max-work", qps_c.exact_max_work,
                  "exact solver: refuse above this work estimate n*(rows) (default 30000, about a minute)")
      ->check(CLI::PositiveNumber);
  limits(qps, qps_c.limits);

  auto* walkq = app.add_subcommand("walk-qps", "dump the receding-horizon IS-MPC QPs along the straight walk (the QP benchmark's problems)");
  walkq->add_option("-o,--output", walkq_c.out_dir, "output folder")->required()->check(nonempty);
  walkq->add_option("--horizon", walkq_c.horizon, "N (default 100)")->check(CLI::Range(1, 5000));
  walkq->add_option("--delta", walkq_c.delta, "sampling time in s (default 0.01)")->check(CLI::Range(1e-4, 1.0));
  walkq->add_option("--tracking", walkq_c.beta, "ZMP tracking weight beta (default 100; 0: the paper's cost)")->check(CLI::Range(0.0, 1e12));
  walkq->add_option("--com-height", walkq_c.com_height, "h_CoM in m (default 0.8)")->check(CLI::Range(0.05, 10.0));
  walkq->add_option("--tail", walkq_c.tail, "anticipative | periodic | truncated")->check(CLI::IsMember({"anticipative", "periodic", "truncated"}));

  auto* marg = app.add_subcommand("margins", "robustness margins of every registered gait formulation (DESIGN §7): table, DIR/margins.{csv,json,md}");
  marg->footer(registered);
  marg->add_option("scenario", marg_c.scenario, "gait scenario YAML")->required()->check(nonempty);
  marg->add_option("-o,--output", marg_c.out_dir, "output folder")->required()->check(nonempty);
  marg->add_option("--threads", marg_c.threads, "worker threads (default: the machine's cores; at most the cores)")->check(CLI::Range(1, 1024));
  marg->add_option("--seeds", marg_c.seeds, "seeds of the random generator per amplitude (default 20)")->check(CLI::Range(1, 100000));
  marg->add_option("--precision", marg_c.precision, "relative precision of the bisection (default 0.01)")->check(CLI::Range(1e-6, 0.5));
  limits(marg, marg_c.limits);

  auto* rrep = app.add_subcommand("robot-report", "the tubes on the multibody humanoid (pushes, CoM-height mismatch, log -> fit -> tube): DIR/report.md and its tables");
  rrep->add_option("scenario", rrep_c.scenario, "gait scenario YAML on the robot (plant.kind: mujoco)")->required()->check(nonempty);
  rrep->add_option("-o,--output", rrep_c.out_dir, "output folder")->required()->check(nonempty);
  rrep->add_option("--threads", rrep_c.threads, "worker threads (default: the machine's cores)")->check(CLI::Range(1, 1024));
  rrep->add_option("--plans-dir", rrep_c.plans_hrp4, "the plans' folder (default: ../plans/lwc-hrp4 beside the scenario's folder)")->check(nonempty);
  rrep->add_option("--push-plans", rrep_c.push_plans, "the push table's plans, names of --plans-dir's files without .yaml, comma-separated (default: forward_25cm_steps,backward_20cm_steps,curved_20cm_steps)")->delimiter(',');
  rrep->add_option("--held-out-plans", rrep_c.held_out_plans, "the fitted tube's held-out plans, as --push-plans (default: the same three)")->delimiter(',');
  rrep->add_flag("--quick", rrep_c.quick, "a small report (two formulations, one plan, push and phase, three heights: about a minute)");
  rrep->add_flag("--no-figures", rrep_c.no_figures, "CSV, Markdown and gnuplot scripts only (no gnuplot run)");
  limits(rrep, rrep_c.limits);

  auto* fit = app.add_subcommand("fit", "identify omega and the disturbance bound from a log (Ceres); writes a bounds.yaml fragment");
  fit->add_option("log", fit_c.log_file, "log CSV (format: datasets/README.md)")->required()->check(nonempty);
  fit->add_option("-o,--output", fit_c.out_dir, "the bounds YAML fragment to write")->required()->check(nonempty);
  fit->add_option("--columns", fit_c.columns, "column mapping, e.g. t=time,com_x=cx (default names: t, com_x, com_y, zmp_x, zmp_y, com_vx, com_vy)");
  fit->add_option("--loss", fit_c.loss, "cauchy (default) | huber | none")->check(CLI::IsMember({"cauchy", "huber", "none"}));
  fit->add_option("--window", fit_c.window, "multiple-shooting window in samples (default 25)")->check(CLI::Range(3, 100000));
  fit->add_option("--push-window", fit_c.push_window, "intervals per push estimate in the fragment (default: the shortest, 1 with velocity and 2 without, which covers fast pushes and noise; longer windows average the noise out and cover pushes steady over the window)")
      ->check(CLI::Range(1, 100000));
  fit->add_option("--confidence", fit_c.confidence, "of the omega interval (default 0.95)")->check(CLI::Range(0.5, 0.999999));
  fit->add_option("--deviation", fit_c.deviation_horizon, "also identify W~, the bound on w - d^ of the compensated formulations (DESIGN §9), for an MPC horizon of N samples; needs the CoM velocity and uniform sampling")->check(CLI::Range(1, 100000));
  fit->add_option("--omega", fit_c.omega, "omega [1/s] given, not fitted (e.g. the robot's sqrt(g / h*)): only the ZMP offsets and the bounds are identified (lip_fit.hpp)")
      ->check(CLI::Range(1e-3, 1e3));
  limits(fit, fit_c.limits);

  auto* slog = app.add_subcommand("simulate-log", "a synthetic log of a gait scenario's closed loop (its plant's omega*) with noise and outliers");
  slog->add_option("scenario", slog_c.scenario, "gait scenario YAML")->required()->check(nonempty);
  slog->add_option("-o,--output", slog_c.out_dir, "the log CSV to write")->required()->check(nonempty);
  slog->add_option("--noise", slog_c.noise, "position noise sigma in m (CoM and ZMP; default 0.001)")->check(CLI::Range(0.0, 1.0));
  slog->add_option("--velocity-noise", slog_c.velocity_noise, "velocity noise sigma in m/s (default 0.01)")->check(CLI::Range(0.0, 10.0));
  slog->add_option("--outliers", slog_c.outliers, "fraction of samples with an outlier (default 0)")->check(CLI::Range(0.0, 1.0));
  slog->add_option("--outlier-size", slog_c.outlier_size, "outlier displacement in m (default 0.1)")->check(CLI::Range(0.0, 10.0));
  slog->add_flag("--no-velocity", slog_c.no_velocity, "do not log the CoM velocity");
  slog->add_option("--seed", slog_c.seed, "noise seed (default 1)");
  limits(slog, slog_c.limits);

  auto* cmp = app.add_subcommand("compare", "every registered gait formulation on one or more scenarios, each on its plan or a folder of plans: DIR/compare.{md,tex,csv}");
  cmp->footer(registered);
  cmp->add_option("scenarios", cmp_c.scenarios, "gait scenario YAML (its plan, disturbance and parameters); several: one report, each run named scenario/plan")
      ->required()->check(nonempty);
  cmp->add_option("-o,--output", cmp_c.out_dir, "output folder")->required()->check(nonempty);
  cmp->add_option("--plans", cmp_c.plans_dirs, "run every plan file of this folder instead (each with its own CoM height); once for every scenario, or once per scenario in their order")
      ->check(nonempty)->expected(1)->allow_extra_args(false)->take_all();
  cmp->add_flag("--margins", cmp_c.with_margins, "add the constant-push margin of each formulation (slow)");
  cmp->add_flag("--no-figures", cmp_c.no_figures, "write the CSV and gnuplot scripts but do not run gnuplot");
  cmp->add_option("--bench", cmp_c.bench_json, "a Google Benchmark JSON file (reports/bench/bench_qp.json) whose table joins the report")->check(nonempty);
  limits(cmp, cmp_c.limits);

  auto* swp = app.add_subcommand("sweep", "closed loops over a grid (GRID.yaml), parallel, sharded, resumable: DIR/sweep.csv");
  swp->footer(registered);
  swp->add_option("grid", swp_c.grid, "sweep grid YAML (format: datasets/README.md)")->required()->check(nonempty);
  swp->add_option("-o,--output", swp_c.out_dir, "the sweep's folder (cells are kept there: re-running resumes)")->required()->check(nonempty);
  swp->add_option("--shard", swp_c.shard, "i/n: run the cells with index % n == i (0 <= i < n)")->check(nonempty);
  swp->add_option("--threads", swp_c.threads, "worker threads (default: the machine's cores; at most the cores)")->check(CLI::Range(1, 1024));
  swp->add_option("--max-work", swp_c.max_work, "refuse a shard estimated above this many stage evaluations, samples x (N + 1) per cell (default 3.6e10, about an hour)")
      ->check(CLI::Range(1.0, 1e18));
  limits(swp, swp_c.limits);

  auto* mrg = app.add_subcommand("merge", "join sweep shard folders into OUT/sweep.csv (identical to an unsharded run)");
  mrg->add_option("dirs", mrg_c.merge_dirs, "the shards' folders")->required()->check(nonempty);
  mrg->add_option("-o,--output", mrg_c.out_dir, "output folder")->required()->check(nonempty);

  auto* plans = app.add_subcommand("standard-plans", "write the four standard footstep plans (datasets/plans/) into a folder");
  plans->add_option("-o,--output", plans_c.out_dir, "output folder")->required()->check(nonempty);

  auto* bcmp = app.add_subcommand("bench-compare", "two Google Benchmark JSON files (>= 5 repetitions each) side by side: median change and U-test p per benchmark, Markdown on stdout; exit 1 on a significant slowdown");
  bcmp->add_option("old", bcmp_c.old_file, "the reference run's JSON")->required()->check(nonempty);
  bcmp->add_option("new", bcmp_c.new_file, "the run compared with it")->required()->check(nonempty);
  bcmp->add_option("--threshold", bcmp_c.threshold, "the relative change of the median a flag needs (default 0.05)")->check(CLI::Range(0.0, 10.0));
  bcmp->add_option("--alpha", bcmp_c.alpha, "the U test's significance level (default 0.01)")->check(CLI::Range(1e-12, 0.5));
  bcmp->add_flag("--any-machine", bcmp_c.any_machine, "compare files from different machines (the context's host, CPUs, MHz, caches)");
  limits(bcmp, bcmp_c.limits);

  auto* hist = app.add_subcommand("history", "a folder of run records (reports/history/) as one static page: OUT/index.html (verdict timeline, benchmark trends with flagged changes, paper numbers over commits), its SVG figures and OUT/summary.md");
  hist->add_option("dir", hist_c.dir, "the history folder (one record per run, written by history-record)")->required()->check(nonempty);
  hist->add_option("-o,--output", hist_c.out_dir, "output folder")->required()->check(nonempty);
  hist->add_option("--threshold", hist_c.threshold, "the relative change of a benchmark's median a flag needs (default 0.05)")->check(CLI::Range(0.0, 10.0));
  hist->add_option("--alpha", hist_c.alpha, "the U test's significance level (default 0.01)")->check(CLI::Range(1e-12, 0.5));
  limits(hist, hist_c.limits);

  auto* hrec = app.add_subcommand("history-record", "append one run's record to the history folder (never rewriting one): verify (verify.sh's verdict.json), bench (Google Benchmark JSON files, >= 5 repetitions), reproduce (reproduce's numbers.json)");
  hrec->add_option("--kind", hrec_c.kind, "verify, bench or reproduce")->required()->check(CLI::IsMember({"verify", "bench", "reproduce"}));
  hrec->add_option("--input", hrec_c.inputs, "the run's output file(s)")->required()->check(nonempty);
  hrec->add_option("--machine", hrec_c.machine, "the machine's facts, 'key: value' lines (reports/bench/machine.sh writes them)")->required()->check(nonempty);
  hrec->add_option("--commit", hrec_c.commit, "the commit the run measured (git rev-parse HEAD)")->required()->check(nonempty);
  hrec->add_option("--date", hrec_c.date, "the run's UTC date YYYY-MM-DDThh:mm:ssZ (default: now)");
  hrec->add_option("-d,--dir", hrec_c.dir, "the history folder (default reports/history)")->check(nonempty);
  limits(hrec, hrec_c.limits);

  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them reversed
  try {
    app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    std::string text = app.help();
    for (CLI::App* sub : {sets, run, rep, qps, walkq, marg, rrep, fit, slog, cmp, swp, mrg, plans, bcmp, hist, hrec}) {
      if (sub->parsed()) text = sub->help();
    }
    if (help_out) *help_out = text;
    return std::monostate{};
  } catch (const CLI::ParseError& e) {
    throw ArgumentError{one_line(e.what())};
  }
  if (sets->parsed()) return sets_c;
  if (run->parsed()) return run_c;
  if (rep->parsed()) return rep_c;
  if (qps->parsed()) return qps_c;
  if (walkq->parsed()) return walkq_c;
  if (marg->parsed()) return marg_c;
  if (rrep->parsed()) return rrep_c;
  if (fit->parsed()) return fit_c;
  if (slog->parsed()) return slog_c;
  if (cmp->parsed()) return cmp_c;
  if (swp->parsed()) return swp_c;
  if (mrg->parsed()) return mrg_c;
  if (plans->parsed()) return plans_c;
  if (bcmp->parsed()) return bcmp_c;
  if (hist->parsed()) return hist_c;
  if (hrec->parsed()) return hrec_c;
  return std::monostate{};  // require_subcommand(1) makes this unreachable
}

}  // namespace tubempc::cli
