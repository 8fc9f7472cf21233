// The tubempc subcommands reproduce, margins, robot-report, compare, sweep, merge and standard-plans: the reports (commands.hpp).
#include "commands.hpp"

#include <unistd.h>
#include <algorithm>
#include <filesystem>
#include <iostream>

#include "tubempc/common/errors.hpp"
#include "tubempc/io/files.hpp"
#include "tubempc/io/gait_scenario.hpp"
#include "tubempc/io/plan.hpp"
#include "tubempc/io/report_builder.hpp"
#include "tubempc/report/compare.hpp"
#include "tubempc/report/margins.hpp"
#include "tubempc/report/reproduce.hpp"
#include "tubempc/report/robot_report.hpp"
#include "tubempc/report/sweep.hpp"

namespace tubempc::cli {

namespace fs = std::filesystem;

int execute(const ReproduceCommand& c) {
  reproduce(c.out_dir, c.section, !c.no_figures);
  std::cout << "wrote " << (fs::path(c.out_dir) / "report.md").string() << "\n";
  return 0;
}

int execute(const MarginsCommand& c) {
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

int execute(const RobotReportCommand& c) {
  if (!is_gait(c)) throw ScenarioError("robot-report: " + c.scenario + " is not a gait scenario (kind: gait)");
  check_threads(c.threads);
  const GaitScenario s = load_gait_scenario(c.scenario, c.limits.max_input_mb * kMiB);
  RobotReportOptions o = c.quick ? RobotReportOptions::Quick() : RobotReportOptions();
  o.plans_dir = c.plans_hrp4.empty() ? fs::path(c.scenario).parent_path() / ".." / "plans" / "lwc-hrp4" : fs::path(c.plans_hrp4);
  if (!c.push_plans.empty()) o.push_plans = c.push_plans;
  if (!c.held_out_plans.empty()) o.held_out_plans = c.held_out_plans;
  o.threads = c.threads;
  o.figures = !c.no_figures;
  o.progress = ::isatty(2) != 0;
  const RobotReportTimes t = write_robot_report(s, c.out_dir, o);
  std::cout << "wrote " << (fs::path(c.out_dir) / "report.md").string() << ": the push-margin table's " << t.push_cells << " cells in "
            << format_double(t.push_seconds) << " s on " << t.threads << " threads, the whole report in " << format_double(t.seconds) << " s\n";
  return 0;
}

int execute(const CompareCommand& c) {
  if (!is_gait(c)) throw ScenarioError("compare: " + c.scenario + " is not a gait scenario (kind: gait)");
  const GaitScenario base = load_gait_scenario(c.scenario, c.limits.max_input_mb * kMiB);
  std::string bench_table;  // checked before any work
  if (!c.bench_json.empty()) {
    bench_table = benchmark_table_markdown(read_input(c.bench_json, c.limits, "--bench: "), c.bench_json);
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

int execute(const SweepCommand& c) {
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

int execute(const MergeCommand& c) {
  std::vector<fs::path> dirs(c.merge_dirs.begin(), c.merge_dirs.end());
  merge_sweeps(dirs, c.out_dir);
  std::cout << "wrote " << (fs::path(c.out_dir) / "sweep.csv").string() << "\n";
  return 0;
}

int execute(const StandardPlansCommand& c) {
  OutputDirectory out(c.out_dir, "-o");
  for (const PlanePlan& p : standard_plans()) out.write(p.name + ".yaml", plan_to_yaml(p));
  out.commit();
  std::cout << "wrote " << standard_plans().size() << " plans to " << out.target().string() << "\n";
  return 0;
}

}  // namespace tubempc::cli
