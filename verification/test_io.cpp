// io: strict scenario parsing (errors carry the key's path), the QP exchange format round trip
// (exact), atomic writes.
#include <gtest/gtest.h>

#include <rapidcheck/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>

#include "tubempc/common/errors.hpp"
#include "tubempc/io/files.hpp"
#include "tubempc/io/qp_json.hpp"
#include "tubempc/io/scenario.hpp"
#include "tubempc/qp/random_qp.hpp"

using namespace tubempc;

namespace {
const char* kBase = R"(
system: {A: [[1.1, 1], [0, 1.3]], B: [[1], [1]], C: [[1, 0]], D: [[1, 0], [0, 1]], time: discrete}
constraints: {output: {lower: [0.05], upper: [2]}, input: {lower: [-1], upper: [1]}}
disturbance: {lower: [-0.2, -0.2], upper: [0.2, 0.2]}
lqr: {Q: [[1, 0], [0, 1]], R: [[0.01]]}
mpc: {horizon: 20, restriction: true, rinf_epsilon: 1.0e-6}
simulation: {x0: [1, -0.5], steps: 100, disturbance: random, seed: 1}
)";

std::string error_of(const std::string& text) {
  try {
    parse_scenario(text);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const size_t p = s.find(from);
  if (p == std::string::npos) ADD_FAILURE() << "no '" << from << "' in the base scenario";
  else s.replace(p, from.size(), to);
  return s;
}
}  // namespace

TEST(Scenario, ParsesTheBase) {
  const Scenario s = parse_scenario(kBase);
  EXPECT_EQ(s.mpc.horizon, 20);
  EXPECT_EQ(s.system.state_dim(), 2);
  EXPECT_EQ(s.x0(1), -0.5);
  EXPECT_EQ(s.simulation_disturbance.kind, DisturbanceKind::kRandom);
  EXPECT_EQ(s.disturbance.upper()(1), 0.2);
}

TEST(Scenario, BadKeysAndValuesNameThePath) {
  struct Bad {
    std::string from, to, expect;
  };
  const std::vector<Bad> cases{
      {"horizon: 20", "horizon: -3", "mpc.horizon"},
      {"horizon: 20", "horizon: twenty", "mpc.horizon"},
      {"horizon: 20", "horizn: 20", "mpc.horizn: unknown key"},
      {"restriction: true", "restriction: maybe", "mpc.restriction"},
      {"lower: [0.05], upper: [2]", "lower: [3], upper: [2]", "constraints.output"},
      {"B: [[1], [1]]", "B: [[1], [1], [1]]", "system.B"},
      {"C: [[1, 0]]", "C: [[1, 0, 0]]", "system.C[0]"},
      {"x0: [1, -0.5]", "x0: [1]", "simulation.x0"},
      {"disturbance: random", "disturbance: gaussian", "simulation.disturbance"},
      {"lower: [-0.2, -0.2], upper: [0.2, 0.2]", "lower: [0.2, -0.2], upper: [-0.2, 0.2]", "disturbance: inverted"},
      {"R: [[0.01]]", "R: [[nan]]", "lqr.R[0][0]"},
      {"time: discrete", "time: sometimes", "system.time"},
      {"time: discrete", "time: continuous", "system.sample_time"},
  };
  for (const Bad& b : cases) {
    const std::string msg = error_of(replace(kBase, b.from, b.to));
    EXPECT_EQ(msg.rfind(b.expect, 0), 0u) << b.to << " gave: '" << msg << "'";
  }
  EXPECT_NE(error_of("system: [").find("not valid YAML"), std::string::npos);
  EXPECT_NE(error_of(std::string(kBase) + "extra: 1\n").find("extra: unknown key"), std::string::npos);
}

TEST(Scenario, ContinuousSystemsSayHowTheDisturbanceIsGiven) {
  std::string s = replace(kBase, "time: discrete", "time: continuous, sample_time: 0.1");
  EXPECT_EQ(error_of(s).rfind("system.disturbance_time", 0), 0u);
  s = replace(kBase, "time: discrete", "time: continuous, sample_time: 0.1, disturbance_time: discrete");
  const Scenario sc = parse_scenario(s);
  EXPECT_EQ(sc.system.D(), Eigen::MatrixXd::Identity(2, 2));  // used as is
  EXPECT_GT(sc.system.A()(0, 0), 1.0);                          // exp(0.1 A)
}

TEST(QpFile, RoundTripIsExact) {
  for (std::uint32_t seed = 1; seed <= 30; ++seed) {
    const QpProblem qp = random_qp(seed).problem;
    const QpProblem back = qp_from_json(qp_to_json(qp));
    EXPECT_EQ(back.H, qp.H);
    EXPECT_EQ(back.f, qp.f);
    EXPECT_EQ(back.E, qp.E);
    EXPECT_EQ(back.A, qp.A);
    EXPECT_EQ(back.l, qp.l);  // includes -inf
    EXPECT_EQ(back.u, qp.u);
  }
  try {
    qp_from_json(R"({"format": "tubempc-qp", "version": 1, "n": 2, "H": [[1, 0], [0, 1]], "f": [1, "x"]})");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("qp.f[1]"), std::string::npos) << e.what();
  }
}

TEST(Files, AtomicWriteReplacesWholeAndLeavesNoTemporary) {
  const auto dir = std::filesystem::temp_directory_path() / ("tubempc_io_test_" + std::to_string(::getpid()));
  write_file_atomic(dir / "a.txt", "first");
  write_file_atomic(dir / "a.txt", "second");
  EXPECT_EQ(read_file(dir / "a.txt"), "second");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1);
  EXPECT_THROW(read_file(dir / "missing.txt"), InputFileError);
  std::filesystem::remove_all(dir);
}

TEST(Scenario, StrictYamlRejectsWhatWouldBeSilentlyMisread) {
  struct Bad {
    std::string from, to, expect;
  };
  const std::vector<Bad> cases{
      {"horizon: 20", "horizon: 20, horizon: 3", "mpc.horizon: duplicate key"},
      {"simulation: {", "mpc: {horizon: 3}\nsimulation: {", "mpc: duplicate key"},
      {"horizon: 20", "horizon: \"20\"", "mpc.horizon: expected an integer, got a quoted string"},
      {"horizon: 20", "horizon: 0x14", "mpc.horizon"},
      {"horizon: 20", "horizon: !!binary 20", "mpc.horizon: expected an integer, got a value tagged"},
      {"restriction: true", "restriction: \"true\"", "mpc.restriction: expected true or false, got a quoted string"},
      {"rinf_epsilon: 1.0e-6", "rinf_epsilon: 0x1p-20", "mpc.rinf_epsilon: expected a decimal number"},
      {"rinf_epsilon: 1.0e-6", "rinf_epsilon: 1e300", "mpc.rinf_epsilon"},
      {"steps: 100", "steps: 1e2", "simulation.steps"},
      {"x0: [1, -0.5]", "x0: [1, 1e999]", "simulation.x0[1]: '1e999' is out of the range of a double"},
  };
  for (const Bad& b : cases) {
    const std::string err = error_of(replace(kBase, b.from, b.to));
    EXPECT_NE(err.find(b.expect), std::string::npos) << b.to << " gave: '" << err << "'";
  }
  EXPECT_NE(error_of(std::string(kBase) + "---\nname: second\n").find("more than one YAML document"), std::string::npos);
  // The stray closing brackets of a truncated file made yaml-cpp's LoadAll loop forever (fuzzer).
  EXPECT_FALSE(error_of("# comment\n, 1]], R: [[0.01]]}\nmpc: {horizon: 20}\n").empty());
}

TEST(Scenario, ContinuousSystemsWhoseDiscretisationOverflowsNameTheSampleTime) {
  const std::string text = R"(
system: {A: [[1]], B: [[1]], C: [[1]], time: continuous, sample_time: 1e10, disturbance_time: continuous}
constraints: {output: {lower: [-1], upper: [1]}}
disturbance: {lower: [0], upper: [0.1]}
lqr: {}
)";
  EXPECT_NE(error_of(text).find("system.sample_time"), std::string::npos) << error_of(text);
}

TEST(Scenario, TargetOutsideTheRestrictedConstraintsIsRefused) {
  const Scenario far = parse_scenario(replace(kBase, "restriction: true,", "restriction: true, target_output: [1e10],"));
  try {
    scenario_mpc(far);
    FAIL() << "a target at 1e10 was accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("mpc.target_output"), std::string::npos) << e.what();
  }
  // A target inside Y (-) C R_inf is accepted: the limit interval is [0.45097, 1.599] (Figure 3).
  const Scenario inside = parse_scenario(replace(kBase, "restriction: true,", "restriction: true, target_output: [1.0],"));
  EXPECT_NO_THROW(scenario_mpc(inside));
}

TEST(QpFile, StrictJson) {
  const std::string head = R"({"format": "tubempc-qp", "version": 1, "n": 1, "H": [[1]], )";
  auto error = [](const std::string& text) {
    try {
      qp_from_json(text);
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error(head + R"("f": [0], "f": [1]})").find("qp.f: duplicate key"), std::string::npos);
  EXPECT_NE(error(R"({"format": "tubempc-qp", "version": 99, "n": 1, "H": [[1]], "f": [0]})").find("qp.version"), std::string::npos);
  EXPECT_NE(error(head + R"("f": [0], "[1]": 2})").find("qp.[1]: unknown key"), std::string::npos);
  EXPECT_NE(error(head + R"("f": [1e99999]})").find("qp: not valid JSON"), std::string::npos);  // fuzzer finding
  EXPECT_NE(error(head + R"("f": ["inf"]})").find("qp.f[0]"), std::string::npos);  // inf only in bounds
  EXPECT_NE(error(head + R"("f": [0]} {)").find("qp: not valid JSON"), std::string::npos);
}

// Arbitrary finite doubles (every exponent, subnormals, signed zero) and infinite bounds survive
// the exchange format bit for bit.
RC_GTEST_PROP(QpFile, RoundTripOfArbitraryDoublesIsBitExact, ()) {
  const int n = *rc::gen::inRange(1, 5);
  auto any_double = [] {
    for (;;) {
      const std::uint64_t bits = *rc::gen::arbitrary<std::uint64_t>();
      double v;
      std::memcpy(&v, &bits, sizeof v);
      if (std::isfinite(v)) return v;
    }
  };
  QpProblem qp;
  qp.H = Eigen::MatrixXd::Identity(n, n);
  qp.f.resize(n);
  for (int i = 0; i < n; ++i) qp.f(i) = any_double();
  qp.A.resize(2, n);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < n; ++j) qp.A(i, j) = any_double();
  qp.l = Eigen::Vector2d(-INFINITY, std::min(0.0, any_double()));
  qp.u = Eigen::Vector2d(any_double(), INFINITY);
  if (qp.l(1) > qp.u(1)) std::swap(qp.l(1), qp.u(1));
  qp.E.resize(0, n);
  qp.e.resize(0);
  const QpProblem back = qp_from_json(qp_to_json(qp));
  for (int i = 0; i < n; ++i) RC_ASSERT(std::signbit(back.f(i)) == std::signbit(qp.f(i)) && back.f(i) == qp.f(i));
  RC_ASSERT(back.A == qp.A);
  RC_ASSERT(back.l == qp.l);
  RC_ASSERT(back.u == qp.u);
}

TEST(Files, InputFilesAreBoundedAndRegular) {
  EXPECT_THROW(read_file("/dev/zero"), InputFileError);
  EXPECT_THROW(read_file("/"), InputFileError);
  const auto dir = std::filesystem::temp_directory_path() / ("tubempc_io_limit_" + std::to_string(::getpid()));
  write_file_atomic(dir / "big.txt", std::string(2000, 'x'));
  EXPECT_EQ(read_file(dir / "big.txt", 2000).size(), 2000u);
  try {
    read_file(dir / "big.txt", 1999);
    FAIL();
  } catch (const InputFileError& e) {
    EXPECT_NE(std::string(e.what()).find("2000 bytes, above the input limit of 1999"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(Files, OutputDirectoryIsAllOrNothing) {
  namespace fs = std::filesystem;
  const fs::path root = fs::temp_directory_path() / ("tubempc_outdir_" + std::to_string(::getpid()));
  fs::remove_all(root);
  const fs::path target = root / "out";
  {
    OutputDirectory out(target);
    out.write("a.csv", "1");
    out.write("b.json", "{}");
    EXPECT_FALSE(fs::exists(target));  // nothing visible before commit
    out.commit();
  }
  EXPECT_EQ(read_file(target / "a.csv"), "1");
  write_file_atomic(target / "notes.txt", "mine");
  {
    OutputDirectory out(target);
    out.write("a.csv", "2");
    // No commit (an exception on the way): the old set stays, and the staging folder goes.
  }
  EXPECT_EQ(read_file(target / "a.csv"), "1");
  {
    OutputDirectory out(target);
    out.write("a.csv", "3");
    out.commit();
  }
  EXPECT_EQ(read_file(target / "a.csv"), "3");
  EXPECT_EQ(read_file(target / "notes.txt"), "mine");  // the files of others are kept
  EXPECT_EQ(read_file(target / "b.json"), "{}");        // and so are earlier outputs not rewritten
  // A staging folder of a process that no longer exists is removed by the next command.
  const fs::path stale = root / ".out.staging-999999999";
  fs::create_directories(stale);
  { OutputDirectory out(target); }
  EXPECT_FALSE(fs::exists(stale));
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(root)) ++entries;
  EXPECT_EQ(entries, 1);  // only out/
  EXPECT_THROW(OutputDirectory(target / "a.csv"), InvalidValueError);
  EXPECT_THROW(OutputDirectory(""), InvalidValueError);
  fs::remove_all(root);
}

#include "tubempc/experiment/gait_experiment.hpp"

namespace {
const char* kGait = R"(
kind: gait
model: {com_height: 0.8, gravity: 9.81}
sampling: {delta: 0.01, horizon: 100}
plan: {standard: straight_10}
lqr: {state_weight: 1, input_weight: 0.01, psi: 10}
restriction: true
disturbance:
  D: [0, 0.01, 0]
  time: discrete
  x: {lower: -0.12, upper: 0.12, generator: constant, vertex: 1}
  y: {lower: -0.12, upper: 0.12, generator: random, seed: 4}
plant: {omega_scale: 1.0}
)";

std::string gait_error_of(const std::string& text) {
  try {
    parse_gait_scenario(text, TUBEMPC_SOURCE_DIR "/datasets/scenarios");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(GaitScenario, ParsesAndBuilds) {
  const GaitScenario s = parse_gait_scenario(kGait);
  EXPECT_TRUE(is_gait_scenario_text(kGait));
  EXPECT_FALSE(is_gait_scenario_text(kBase));
  EXPECT_EQ(s.horizon, 100);
  EXPECT_EQ(s.plan.name, "straight_10");
  EXPECT_EQ(s.axis[1].generator.kind, DisturbanceKind::kRandom);
  EXPECT_EQ(s.axis[1].generator.seed, 4u);
  const GaitExperiment g = build_gait_experiment(s);
  EXPECT_EQ(g.plan.samples, int(std::floor(s.plan.duration() / 0.01 + 1e-9)) + 1);
  EXPECT_NEAR(g.plant.omega, std::sqrt(9.81 / 0.8), 1e-15);
  // plant.com_height: omega* = sqrt(g / h*), i.e. omega_scale = sqrt(h / h*).
  const GaitScenario h = parse_gait_scenario(replace(kGait, "plant: {omega_scale: 1.0}", "plant: {com_height: 0.9}"));
  EXPECT_NEAR(h.omega() * h.plant_omega_scale, std::sqrt(9.81 / 0.9), 1e-14);
  // is_mpc.on_infeasible (DESIGN §4): the previous plan unless stated.
  EXPECT_EQ(s.is_mpc.on_infeasible, IsMpcInfeasibleRule::kPreviousPlan);
  EXPECT_EQ(parse_gait_scenario(kGait + std::string("is_mpc: {on_infeasible: nearest-bounded}\n")).is_mpc.on_infeasible,
            IsMpcInfeasibleRule::kNearestBounded);
  EXPECT_EQ(parse_gait_scenario(kGait + std::string("is_mpc: {on_infeasible: previous-plan}\n")).is_mpc.on_infeasible,
            IsMpcInfeasibleRule::kPreviousPlan);
  // sampling.zmp_box_y_weight: 1 (the largest area) unless stated, and the stated k reaches the
  // experiment's sampled plan: on soles turned by 0.5 rad the first sample's box (the initial
  // stance's right sole) is the half-width row's own maximum, hx = b / ((k + 1) sin),
  // hy = k b / ((k + 1) cos).
  EXPECT_EQ(s.zmp_box_y_weight, 1.0);
  const GaitScenario w = parse_gait_scenario(replace(kGait, "horizon: 100", "horizon: 100, zmp_box_y_weight: 2"));
  EXPECT_EQ(w.zmp_box_y_weight, 2.0);
  {
    GaitScenario turned = w;
    for (Contact& c : turned.plan.contacts) c.yaw = 0.5;
    const GaitExperiment g = build_gait_experiment(turned);
    const double b = turned.plan.sole.half_width;
    EXPECT_NEAR(g.plan.box_upper(0, 0) - g.plan.box_lower(0, 0), 2 * b / (3 * std::sin(0.5)), 1e-12);
    EXPECT_NEAR(g.plan.box_upper(0, 1) - g.plan.box_lower(0, 1), 2 * 2 * b / (3 * std::cos(0.5)), 1e-12);
  }
  // Every committed gait scenario parses and builds (the plan file resolves from the scenario's folder).
  for (const char* f : {"section3_lqr_tube.yaml", "section3_omega.yaml", "hrp4_forward_30cm.yaml"}) {
    const GaitScenario c = load_gait_scenario(std::filesystem::path(TUBEMPC_SOURCE_DIR) / "datasets/scenarios" / f);
    EXPECT_NO_THROW(build_gait_experiment(c)) << f;
  }
}

TEST(GaitScenario, BadKeysAndValuesNameThePath) {
  struct Bad {
    std::string from, to, expect;
  };
  const std::vector<Bad> cases{
      {"horizon: 100", "horizon: 0", "sampling.horizon"},
      {"delta: 0.01", "delta: -0.01", "sampling.delta"},
      {"delta: 0.01", "delta: nan", "sampling.delta"},
      {"com_height: 0.8", "com_height: 0", "model.com_height"},
      {"standard: straight_10", "standard: zigzag", "plan.standard"},
      {"plan: {standard: straight_10}", "plan: {file: nothere.yaml}", "plan.file"},
      {"plan: {standard: straight_10}", "plan: {generator: straight, steps: 4}", "plan.step_length"},
      {"plan: {standard: straight_10}", "plan: {generator: hop, steps: 4}", "plan.generator"},
      {"psi: 10", "psi: -1", "lqr.psi"},
      {"D: [0, 0.01, 0]", "D: [0, 0.01]", "disturbance.D"},
      {"time: discrete", "time: sometimes", "disturbance.time"},
      {"lower: -0.12, upper: 0.12, generator: constant", "lower: 0.2, upper: 0.12, generator: constant", "disturbance.x"},
      {"generator: constant", "generator: gusty", "disturbance.x.generator"},
      {"vertex: 1", "vertex: 3", "disturbance.x.vertex"},
      {"omega_scale: 1.0", "omega_scale: 0", "plant.omega_scale"},
      {"kind: gait", "kind: gait\nsurprise: 1", "surprise"},
      {"restriction: true", "restriction: maybe", "restriction"},
      {"kind: gait", "kind: gait\nis_mpc: {on_infeasible: retry}", "is_mpc.on_infeasible"},
      {"horizon: 100", "horizon: 100, zmp_box_y_weight: 0", "sampling.zmp_box_y_weight: expected a positive finite number, got 0"},
      {"horizon: 100", "horizon: 100, zmp_box_y_weight: 101", "sampling.zmp_box_y_weight: expected at most 100, got 101"},
  };
  for (const Bad& b : cases) {
    const std::string e = gait_error_of(replace(kGait, b.from, b.to));
    EXPECT_NE(e.find(b.expect), std::string::npos) << b.to << " -> '" << e << "'";
  }
  // A plan file that is refused names the file's own error too.
  const std::string e = gait_error_of(replace(kGait, "plan: {standard: straight_10}", "plan: {file: ../plans/lwc-hrp4/custom_forward.yaml}"));
  EXPECT_NE(e.find("plan.file"), std::string::npos) << e;
  // The restriction that empties is reported with the time and the prediction step.
  try {
    build_gait_experiment(parse_gait_scenario(
        replace(kGait, "lower: -0.12, upper: 0.12, generator: constant", "lower: -1.5, upper: 1.5, generator: constant")));
    FAIL() << "an empty restriction was accepted";
  } catch (const DegenerateSetError& x) {
    EXPECT_NE(std::string(x.what()).find("prediction step"), std::string::npos) << x.what();
  }
}

// The one seeding rule (sim/disturbance_source.hpp, axis_seed): a scenario that states no seeds
// draws its two axes from seeds 1 and 1001, so that `run --disturbance random` on it (which
// keeps the file's seeds) gives two independent sequences, as with_push and sweeps do.
TEST(GaitScenario, RandomDrawsOfTheTwoAxesAreIndependent) {
  const std::string text = replace(replace(kGait, "generator: constant, vertex: 1", "generator: random"),
                                   "generator: random, seed: 4", "generator: random");
  const GaitScenario s = parse_gait_scenario(text);
  EXPECT_EQ(s.axis[0].generator.seed, 1u);
  EXPECT_EQ(s.axis[1].generator.seed, 1001u);
  GaitExperiment g = build_gait_experiment(s);
  const GaitRunResult r = g.run();
  ASSERT_GT(r.log.size(), 100u);
  int same = 0;
  double sxy = 0, sxx = 0, syy = 0;
  for (const GaitStepLog& l : r.log) {
    same += l.w[0] == l.w[1];
    sxy += l.w[0] * l.w[1];
    sxx += l.w[0] * l.w[0];
    syy += l.w[1] * l.w[1];
  }
  EXPECT_EQ(same, 0) << "the two axes drew the same value at " << same << " of " << r.log.size() << " samples";
  // Independent uniform draws: |correlation| ~ 1/sqrt(n) (about 0.03 here); 0.15 is 5 sigma.
  EXPECT_LT(std::abs(sxy / std::sqrt(sxx * syy)), 0.15);
  // A seed stated for an axis is that axis's own (even when it equals the other's).
  const GaitScenario t = parse_gait_scenario(replace(text, "generator: random}\n  y:", "generator: random, seed: 9}\n  y:"));
  EXPECT_EQ(t.axis[0].generator.seed, 9u);
  EXPECT_EQ(t.axis[1].generator.seed, 1001u);
  EXPECT_EQ(axis_seed(4294967295u, 1), 999u);  // mod 2^32
}
