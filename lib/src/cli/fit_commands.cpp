// The tubempc subcommands fit and simulate-log: identification from a log, and a synthetic log (commands.hpp).
#include "commands.hpp"

#include <filesystem>
#include <iostream>
#include <sstream>

#include "tubempc/common/errors.hpp"
#include "tubempc/experiment/gait_experiment.hpp"
#include "tubempc/experiment/log_deviation.hpp"
#include "tubempc/experiment/synthetic_log.hpp"
#include "tubempc/fit/gait_log.hpp"
#include "tubempc/fit/lip_fit.hpp"
#include "tubempc/io/files.hpp"
#include "tubempc/io/gait_scenario.hpp"
#include "tubempc/report/sweep.hpp"

namespace tubempc::cli {

namespace fs = std::filesystem;

int execute(const FitCommand& c) {
  check_output_file(c.out_dir, "-o", {fs::path(c.log_file)});
  GaitLogOptions lo;
  lo.columns = GaitLogColumns::parse_mapping(c.columns);
  const GaitLog log = load_gait_log(c.log_file, lo, c.limits.max_input_mb * kMiB);
  LipFitOptions o;
  o.loss = c.loss == "huber" ? LipFitOptions::Loss::kHuber : c.loss == "none" ? LipFitOptions::Loss::kNone : LipFitOptions::Loss::kCauchy;
  o.window = c.window;
  o.confidence = c.confidence;
  o.push_window = c.push_window;
  o.known_omega = c.omega;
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

int execute(const SimulateLogCommand& c) {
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

}  // namespace tubempc::cli
