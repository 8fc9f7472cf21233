// The tubempc subcommands reproduce, margins, robot-report, compare, sweep, merge and standard-plans: the reports (commands.hpp).
#include "commands.hpp"

#include <unistd.h>
#include <algorithm>
#include <filesystem>
#include <iostream>

#include "tubempc/common/errors.hpp"
#include "tubempc/common/number_text.hpp"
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

namespace {
// The runs of one scenario of `compare`: its own plan, or every plan of plans_dir. With label
// set (more than one scenario), each run's plan is named "<scenario name>/<plan name>" in the
// report and the notes name the scenario.
struct CompareRuns {
  std::vector<GaitScenario> runs;
  std::string skipped, height_notes;
};

CompareRuns compare_runs(const GaitScenario& base, const std::string& plans_dir, bool label) {
  CompareRuns r;
  const std::string prefix = label ? base.name + "/" : std::string();
  if (plans_dir.empty()) {
    r.runs.push_back(base);
    r.runs.back().plan.name = prefix + base.plan.name;
    return r;
  }
  std::vector<fs::path> files;
  if (!fs::is_directory(plans_dir)) throw InvalidValueError("--plans: '" + plans_dir + "' is not a folder");
  for (const auto& e : fs::directory_iterator(plans_dir))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    const std::string file = prefix + f.filename().string();
    try {
      const PlanePlan plan = load_plan(f);
      GaitScenario s = scenario_on_plan(base, plan, "file " + f.filename().string());
      s.plan.name = prefix + s.plan.name;
      if (s.com_height != plan.com_height) {
        r.height_notes += "- " + file + ": the plan states com_height " + number_text(plan.com_height) +
                          " m; the scenario's model.com_height " + number_text(s.com_height) + " m is used\n";
      }
      r.runs.push_back(s);
    } catch (const ScenarioError& e) {
      r.skipped += "- " + file + ": " + e.what() + "\n";
    }
  }
  if (r.runs.empty()) {
    throw InvalidValueError("--plans: '" + plans_dir + "' holds no readable plan (*.yaml)" +
                            (r.skipped.empty() ? std::string() : "; refused: " + r.skipped.substr(2, r.skipped.find('\n') - 2) + " ..."));
  }
  return r;
}
}  // namespace

int execute(const CompareCommand& c) {
  const size_t n = c.scenarios.size();
  if (c.plans_dirs.size() > 1 && c.plans_dirs.size() != n) {
    throw InvalidValueError("--plans: given " + std::to_string(c.plans_dirs.size()) + " times for " + std::to_string(n) +
                            " scenarios (give it once for all of them, or once per scenario in their order)");
  }
  // Every scenario is read and every folder listed before any run.
  std::vector<GaitScenario> bases;
  for (const std::string& file : c.scenarios) {
    if (!is_gait_scenario_text(read_input(file, c.limits, "scenario file ")))
      throw ScenarioError("compare: " + file + " is not a gait scenario (kind: gait)");
    bases.push_back(load_gait_scenario(file, c.limits.max_input_mb * kMiB));
  }
  std::string bench_table;  // checked before any work
  if (!c.bench_json.empty()) {
    bench_table = benchmark_table_markdown(read_input(c.bench_json, c.limits, "--bench: "), c.bench_json);
  }
  auto plans_of = [&](size_t i) { return c.plans_dirs.empty() ? std::string() : c.plans_dirs[c.plans_dirs.size() == 1 ? 0 : i]; };
  std::vector<GaitScenario> runs;
  std::string skipped, height_notes, scenario_list, command = "tubempc compare";
  for (size_t i = 0; i < n; ++i) {
    CompareRuns r = compare_runs(bases[i], plans_of(i), n > 1);
    for (const GaitScenario& s : r.runs) {
      for (const GaitScenario& earlier : runs)
        if (earlier.plan.name == s.plan.name)
          throw InvalidValueError("compare: the run '" + s.plan.name + "' is given twice (a scenario name and a plan name repeated)");
    }
    runs.insert(runs.end(), r.runs.begin(), r.runs.end());
    skipped += r.skipped;
    height_notes += r.height_notes;
    command += " " + c.scenarios[i];
    if (c.plans_dirs.size() == n || (i + 1 == n && c.plans_dirs.size() == 1)) command += plans_of(i).empty() ? "" : " --plans " + plans_of(i);
    if (n > 1) {
      scenario_list += "- `" + bases[i].name + "/`: " + c.scenarios[i] + " (" + comparison_scenario_text(bases[i]) + "), " +
                       (plans_of(i).empty() ? std::string("its own plan") : "the plans of " + plans_of(i)) + ": " +
                       std::to_string(r.runs.size()) + " run" + (r.runs.size() == 1 ? "" : "s") + "\n";
    }
  }
  OutputDirectory out(c.out_dir, "-o");
  CompareOptions o;
  o.margins = c.with_margins;
  std::vector<ComparisonReport> reports;
  for (const GaitScenario& s : runs) {
    reports.push_back(compare_formulations(s, o));
    if (::isatty(2)) std::cerr << "\rcompare: " << reports.size() << "/" << runs.size() << " plans" << std::flush;
  }
  if (::isatty(2)) std::cerr << "\n";
  std::string head = comparison_preamble(command, bases[0], skipped, height_notes, o);
  if (n > 1) head += "Scenarios (each run is named scenario/plan):\n" + scenario_list + "\n";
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
