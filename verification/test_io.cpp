// io: strict scenario parsing (errors carry the key's path), the QP exchange format round trip
// (exact), atomic writes.
#include <gtest/gtest.h>

#include <filesystem>

#include "tubempc/common/errors.hpp"
#include "tubempc/io/files.hpp"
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
