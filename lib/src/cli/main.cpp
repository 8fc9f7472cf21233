// The tubempc program: subcommands only parse their arguments and dispatch to the library.
// Bad input: one line "tubempc: error: ..." on stderr and exit code 2; other failures exit 1.
#include <CLI/CLI.hpp>

#include <cmath>

#include <filesystem>
#include <iostream>
#include <sstream>

#include "tubempc/common/errors.hpp"
#include "tubempc/exact/qp_oracle.hpp"
#include "tubempc/gait/footstep_plan.hpp"
#include "tubempc/model/lti_system.hpp"
#include "tubempc/mpc/is_mpc.hpp"
#include "tubempc/io/files.hpp"
#include "tubempc/io/scenario.hpp"
#include "tubempc/qp/dense_qp_solver.hpp"
#include "tubempc/report/reproduce.hpp"
#include "tubempc/sets/reachable_sets.hpp"
#include "tubempc/sim/closed_loop.hpp"

using namespace tubempc;
namespace fs = std::filesystem;

namespace {

int cmd_sets(const std::string& file) {
  const Scenario s = load_scenario(file);
  RestrictedConstraintMpc mpc = scenario_mpc(s, true, false);
  const RestrictedBounds& y = mpc.output_bounds();
  const RestrictedBounds& u = mpc.input_bounds();
  CsvTable t;
  t.header.push_back("n");
  for (Eigen::Index i = 0; i < y.lower.cols(); ++i) {
    t.header.push_back("y" + std::to_string(i) + "_lower");
    t.header.push_back("y" + std::to_string(i) + "_upper");
  }
  for (Eigen::Index i = 0; i < u.lower.cols(); ++i) {
    t.header.push_back("u" + std::to_string(i) + "_lower");
    t.header.push_back("u" + std::to_string(i) + "_upper");
  }
  for (int n = 0; n <= s.mpc.horizon; ++n) {
    std::vector<double> r{double(n)};
    for (Eigen::Index i = 0; i < y.lower.cols(); ++i) {
      r.push_back(y.lower(n, i));
      r.push_back(y.upper(n, i));
    }
    for (Eigen::Index i = 0; i < u.lower.cols(); ++i) {
      r.push_back(u.lower(n, i));
      r.push_back(u.upper(n, i));
    }
    t.rows.push_back(r);
  }
  std::cout << t.to_string();
  const LqrSolution& l = mpc.lqr();
  const RinfApproximation F = approximate_minimal_rpi(l.Phi, s.system.D(), s.disturbance, {s.rinf_epsilon});
  std::cout << "# rinf: s = " << F.s << ", alpha = " << format_double(F.alpha) << ", epsilon = " << format_double(F.epsilon)
            << ", eta = " << format_double(F.eta) << ", rho(Phi) = " << format_double(l.spectral_radius) << "\n";
  for (Eigen::Index i = 0; i < s.system.output_dim() && !s.output.empty(); ++i) {
    const Eigen::VectorXd c = s.system.C().row(i).transpose();
    std::cout << "# limit y" << i << ": [" << format_double(s.output.lower(i) + F.set.support(-c)) << ", "
              << format_double(s.output.upper(i) - F.set.support(c)) << "]\n";
  }
  for (Eigen::Index i = 0; i < s.system.input_dim() && !s.input.empty(); ++i) {
    const Eigen::VectorXd f = l.F.row(i).transpose();
    std::cout << "# limit u" << i << ": [" << format_double(s.input.lower(i) + F.set.support(-f)) << ", "
              << format_double(s.input.upper(i) - F.set.support(f)) << "]\n";
  }
  return 0;
}

int cmd_run(const std::string& file, const fs::path& out, bool nominal, bool terminal, const std::string& disturbance,
            int steps, const std::string& dump_dir) {
  Scenario s = load_scenario(file);
  if (!disturbance.empty()) s.simulation_disturbance.kind = parse_disturbance_kind(disturbance);
  if (steps >= 0) s.steps = steps;
  RestrictedConstraintMpc mpc = scenario_mpc(s, nominal ? std::optional<bool>(false) : std::nullopt,
                                             terminal ? std::optional<bool>(true) : std::nullopt);
  DisturbanceGenerator gen(s.disturbance, s.simulation_disturbance);
  const ClosedLoopResult r = simulate_closed_loop(mpc, s.x0, s.steps, gen);
  if (!dump_dir.empty()) {
    for (const auto& step : r.log) {
      write_file_atomic(fs::path(dump_dir) / ("qp_" + std::to_string(step.k) + ".json"), qp_to_json(mpc.qp_at(step.x)));
    }
  }
  write_file_atomic(out / "trajectory.csv", r.to_csv().to_string());
  write_file_atomic(out / "summary.json", r.summary.to_json());
  std::cout << "wrote " << (out / "trajectory.csv").string() << " and " << (out / "summary.json").string() << ": "
            << r.summary.output_violations << " output and " << r.summary.input_violations << " input violations, "
            << r.summary.infeasible_steps << " infeasible QPs in " << r.summary.steps << " steps\n";
  if (r.summary.infeasible_initial_state) {
    std::cout << "infeasible initial state: " << r.summary.first_infeasibility << "\n";
  }
  return 0;
}

int cmd_qp_solve(const std::string& file, const std::string& solver) {
  const QpProblem qp = qp_from_json(read_file(file));
  Eigen::IOFormat fmt(Eigen::FullPrecision, Eigen::DontAlignCols, ", ", ", ", "", "", "[", "]");
  if (solver == "exact") {
    const ExactQpSolution ex = solve_qp_exact(qp);
    std::cout << "status: " << to_string(ex.status) << "\nobjective: " << format_double(ex.objective)
              << "\nobjective_exact: " << ex.objective_exact << "\n";
    if (ex.status == QpStatus::kOptimal) std::cout << "x: " << ex.x.transpose().format(fmt) << "\n";
    return 0;
  }
  DenseQpSolver s;
  s.setup(qp);
  const QpResult& r = s.solve();
  std::cout << "status: " << to_string(r.status) << "\nobjective: " << format_double(r.objective)
            << "\niterations: " << r.iterations << "\nprimal_residual: " << format_double(r.primal_residual)
            << "\ndual_residual: " << format_double(r.dual_residual) << "\nactive: " << r.active_set.size()
            << "\nsolve_time_us: " << r.solve_time * 1e6 << "\n";
  if (r.status == QpStatus::kOptimal) std::cout << "x: " << r.x.transpose().format(fmt) << "\n";
  return 0;
}

int cmd_walk_qps(const fs::path& out, int horizon, double delta, double beta, double com_height, const std::string& tail) {
  const FootstepPlan plan = straight_walk();
  const Eigen::Index K = static_cast<Eigen::Index>(std::ceil(plan.duration() / delta)) + 1;
  IsMpcOptions o;
  o.omega = lip_omega(9.81, com_height);
  o.delta = delta;
  o.horizon = horizon;
  o.input_weight = 10.0;
  o.zmp_tracking_weight = beta;
  o.tail = tail == "truncated" ? IsMpcTail::kTruncated : tail == "periodic" ? IsMpcTail::kPeriodic : IsMpcTail::kAnticipative;
  const IsMpcQp qp(o, sample_zmp_bounds(plan, delta, K));
  const IsMpcWalk walk = simulate_is_mpc_nominal(qp, Eigen::Vector3d::Zero(), K - 1);
  CsvTable t;
  t.header = {"k", "x_c", "xdot_c", "x_z", "status", "iterations", "solve_time_us", "cost"};
  for (Eigen::Index k = 0; k + 1 < static_cast<Eigen::Index>(walk.states.size()); ++k) {
    const Eigen::Vector3d& x = walk.states[size_t(k)];
    write_file_atomic(out / ("qp_" + std::to_string(k) + ".json"), qp_to_json(qp.dense(x, k)));
    const auto& st = walk.steps[size_t(k)];
    t.rows.push_back({double(k), x(0), x(1), x(2), double(static_cast<int>(st.status)), double(st.iterations),
                      st.solve_time * 1e6, st.cost});
  }
  write_file_atomic(out / "walk.csv", t.to_string());
  std::cout << "wrote " << walk.steps.size() << " IS-MPC QPs and walk.csv to " << out.string() << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tubempc: robust MPC by constraint restriction (tube MPC)"};
  app.require_subcommand(1);
  std::string scenario, out_dir, disturbance, dump_dir, qp_file, solver = "dense", only;
  bool nominal = false, terminal = false, no_figures = false;
  int steps = -1;

  auto* sets = app.add_subcommand("sets", "restricted output/input bounds per prediction step (CSV) and the R_inf summary");
  sets->add_option("scenario", scenario, "scenario YAML")->required();

  auto* run = app.add_subcommand("run", "simulate the closed loop; writes DIR/trajectory.csv and DIR/summary.json");
  run->add_option("scenario", scenario, "scenario YAML")->required();
  run->add_option("-o,--output", out_dir, "output folder")->required();
  run->add_flag("--nominal", nominal, "no restriction (the nominal MPC)");
  run->add_flag("--terminal", terminal, "impose the terminal tail (Gilbert-Tan)");
  run->add_option("--disturbance", disturbance, "zero | constant | alternating | random | adversarial");
  run->add_option("--steps", steps, "number of steps (default: the scenario's)");
  run->add_option("--dump-qp", dump_dir, "write every step's QP as JSON into this folder");

  auto* rep = app.add_subcommand("reproduce", "the paper's experiments on the embedded scenarios, figures and report.md");
  out_dir = "reports/paper";
  rep->add_option("-o,--output", out_dir, "output folder (default reports/paper)");
  rep->add_option("--section", only, "only this section (e.g. section2)");
  rep->add_flag("--no-figures", no_figures, "write CSV and gnuplot scripts but do not run gnuplot");

  auto* qps = app.add_subcommand("qp-solve", "re-solve a QP file (format: datasets/README.md)");
  qps->add_option("file", qp_file, "QP JSON file")->required();
  qps->add_option("--solver", solver, "dense (Goldfarb-Idnani) or exact (CGAL rationals)")->check(CLI::IsMember({"dense", "exact"}));

  auto* walkq = app.add_subcommand("walk-qps", "dump the receding-horizon IS-MPC QPs along the straight walk (the QP benchmark's problems)");
  int horizon = 100;
  double delta = 0.01, beta = 100.0, com_height = 0.8;
  std::string tail = "anticipative";
  walkq->add_option("-o,--output", out_dir, "output folder")->required();
  walkq->add_option("--horizon", horizon, "N (default 100)")->check(CLI::Range(1, 100000));
  walkq->add_option("--delta", delta, "sampling time in s (default 0.01)")->check(CLI::PositiveNumber);
  walkq->add_option("--tracking", beta, "ZMP tracking weight beta (default 100; 0: the paper's cost)")->check(CLI::NonNegativeNumber);
  walkq->add_option("--com-height", com_height, "h_CoM in m (default 0.8)")->check(CLI::PositiveNumber);
  walkq->add_option("--tail", tail, "anticipative | periodic | truncated")->check(CLI::IsMember({"anticipative", "periodic", "truncated"}));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (*sets) return cmd_sets(scenario);
    if (*run) return cmd_run(scenario, out_dir, nominal, terminal, disturbance, steps, dump_dir);
    if (*rep) {
      reproduce(out_dir, only, !no_figures);
      std::cout << "wrote " << (fs::path(out_dir) / "report.md").string() << "\n";
      return 0;
    }
    if (*qps) return cmd_qp_solve(qp_file, solver);
    if (*walkq) return cmd_walk_qps(out_dir, horizon, delta, beta, com_height, tail);
  } catch (const tubempc::Error& e) {  // bad input, including ScenarioError
    std::cerr << "tubempc: error: " << e.what() << "\n";
    return 2;
  } catch (const IoError& e) {
    std::cerr << "tubempc: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "tubempc: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
