// The formulation registry and the one definition of balance (issue 17):
// - every registered formulation, and an eighth one added here as one entry, runs through
//   compare, margins, sweep and reproduce with no other edit;
// - every tool's "balanced" is is_balanced: one closed-loop summary per failure clause is fed to
//   margins, compare, sweep and summary.json, and their verdicts are checked against the truth
//   table of DESIGN §7 written out here;
// - the DCM check uses the plant's omega* and each axis's own limit (recomputed from the log);
// - the linearly shrinking box is t(n) = 0.02 n / N exactly;
// - a discriminating case: on the Section 4 scenario the restricted tracking IS-MPC balances and
//   its nominal version does not.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "tubempc/common/errors.hpp"
#include "tubempc/fit/gait_log.hpp"
#include "tubempc/qp/random_qp.hpp"
#include "tubempc/embedded_scenarios.hpp"
#include "tubempc/experiment/amplitude_search.hpp"
#include "tubempc/experiment/gait_experiment.hpp"
#include "tubempc/experiment/plant_identity.hpp"
#include "tubempc/plant/plant_kind.hpp"
#include "tubempc/experiment/push.hpp"
#include "tubempc/gait/balance.hpp"
#include "tubempc/gait/lip_residual.hpp"
#include "tubempc/gait/lip_walking_plant.hpp"
#include "tubempc/model/lti_system.hpp"
#include "tubempc/io/plan.hpp"
#include "tubempc/report/compare.hpp"
#include "tubempc/report/margins.hpp"
#include "tubempc/report/reproduce.hpp"
#include "tubempc/report/sweep.hpp"
#include "tubempc/sim/disturbance_registry.hpp"

using namespace tubempc;
namespace fs = std::filesystem;

namespace {

GaitScenario short_walk() {
  GaitScenario s;
  s.plan = straight_plan(3, 0.2);
  s.com_height = s.plan.com_height;
  s.delta = 0.04;
  s.horizon = 25;
  for (auto& a : s.axis) {
    a.lower = -0.05;
    a.upper = 0.05;
    a.generator.kind = DisturbanceKind::kConstantVertex;
    a.generator.vertex = 1;
  }
  return s;
}

// The test's own formulation, one entry: the LQR tube with a cost ten times heavier.
Formulation heavy_tube_formulation() {
  Formulation f;
  f.key = "test-heavy-lqr-tube";
  f.label = "heavy LQR tube (test)";
  f.description = "the LQR tube with Psi x 10, registered by the test";
  f.source = "verification/test_formulations.cpp";
  f.restricted = true;
  f.make_axis = [](const FormulationInputs& in) -> std::unique_ptr<GaitAxisController> {
    LqrTubeOptions o = in.lqr;
    o.horizon = in.plan.horizon;
    o.restriction = true;
    o.psi *= 10;
    return std::make_unique<LqrTubeAxis>(in.plan, in.axis, in.omega, in.disturbance, o);
  };
  return f;
}

FormulationRegistry with_test_formulation() {
  FormulationRegistry r = default_formulations();
  r.add(heavy_tube_formulation());
  return r;
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("tubempc_formulations_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

TEST(FormulationRegistry, RefusesBadAndDuplicateEntriesByName) {
  FormulationRegistry r = default_formulations();
  EXPECT_EQ(r.size(), 11u);
  Formulation dup = heavy_tube_formulation();
  dup.key = "lqr-tube";
  try {
    r.add(dup);
    FAIL() << "a duplicate key was accepted";
  } catch (const InvalidValueError& e) {
    EXPECT_NE(std::string(e.what()).find("'lqr-tube'"), std::string::npos) << e.what();
  }
  Formulation bad = heavy_tube_formulation();
  bad.key = "Bad Key";
  EXPECT_THROW(r.add(bad), InvalidValueError);
  Formulation no_factory = heavy_tube_formulation();
  no_factory.make_axis = nullptr;
  EXPECT_THROW(r.add(no_factory), InvalidValueError);
  try {
    (void)r.at("no-such-formulation");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("formulation: 'no-such-formulation' is not one of nominal-mpc, lqr-tube"), std::string::npos)
        << e.what();
  }
  // The scenario's key is checked when the experiment is built, naming the field.
  GaitScenario s = short_walk();
  s.formulation = "no-such-formulation";
  EXPECT_THROW(build_gait_experiment(s), ScenarioError);
}

TEST(FormulationRegistry, EveryEntryAndAnAddedOneRunThroughCompareMarginsSweepAndReproduce) {
  const FormulationRegistry registry = with_test_formulation();
  const GaitScenario s = short_walk();
  // compare: one row per entry, in order, each built and run.
  CompareOptions co;
  co.feasible_grid = 3;
  const ComparisonReport cr = compare_formulations(s, co, registry);
  ASSERT_EQ(cr.rows.size(), registry.size());
  for (size_t i = 0; i < registry.size(); ++i) {
    EXPECT_EQ(cr.rows[i].formulation, registry.all()[i].key);
    EXPECT_TRUE(cr.rows[i].built) << cr.rows[i].formulation << ": " << cr.rows[i].why_not;
    EXPECT_EQ(cr.rows[i].run.steps, cr.rows[i].run.planned_steps) << cr.rows[i].formulation;
  }
  EXPECT_NE(cr.to_markdown().find("heavy LQR tube (test)"), std::string::npos);
  EXPECT_NE(cr.to_latex().find("verification/test\\_formulations.cpp"), std::string::npos) << cr.to_latex();
  // margins: one short cell each.
  MarginOptions mo;
  mo.relative_precision = 0.2;
  mo.grid_points = 0;
  mo.max_amplitude = 0.1;
  for (const Formulation& f : registry.all()) {
    const MarginCell c = margin_cell(s, f.key, "eq19", "constant+", mo, registry);
    EXPECT_EQ(c.formulation, f.key);
    EXPECT_EQ(c.label, f.label);
    EXPECT_GT(c.runs, 0) << f.key;
  }
  // sweep: a grid naming every key.
  const fs::path dir = temp_dir("sweep");
  {
    std::ofstream(dir / "base.yaml") << "kind: gait\nplan: {generator: straight, steps: 3, step_length: 0.2}\n"
                                        "sampling: {delta: 0.04, horizon: 25}\n";
    std::ofstream grid(dir / "grid.yaml");
    grid << "kind: sweep\nscenario: base.yaml\ngrid:\n  formulation: [" << registry.keys() << "]\n  wbar: [0.05]\n";
  }
  EXPECT_THROW(load_sweep_grid(dir / "grid.yaml"), ScenarioError);  // the built-in registry lacks the test's key
  const SweepGrid g = load_sweep_grid(dir / "grid.yaml", registry);
  ASSERT_EQ(g.size(), registry.size());
  SweepOptions so;
  so.threads = 1;
  const SweepRun run = run_sweep(g, dir / "out", so);
  EXPECT_EQ(run.cells_run, registry.size());
  const std::string table = slurp(dir / "out" / "sweep.csv");
  for (const Formulation& f : registry.all()) EXPECT_NE(table.find("," + f.key + ","), std::string::npos) << f.key;
  // reproduce: the formulations section lists every entry.
  reproduce(dir / "paper", "formulations", false, &registry);
  const std::string md = slurp(dir / "paper" / "report.md");
  for (const Formulation& f : registry.all()) EXPECT_NE(md.find("| " + f.label + " |"), std::string::npos) << f.key;
  fs::remove_all(dir);
}

// A generator added outside the library, in this file (README "Disturbance generators: adding
// one"): a ramp to the vertex, w_k = vertex * min(1, k / 10). It is then a name like the
// built-in ones in the YAML (and its error text), run, margins (its push-table row) and sweep.
const DisturbanceKindSpec& test_ramp_generator() {
  if (!disturbance_registry().find("test-ramp")) {
    DisturbanceKindSpec g;
    g.name = "test-ramp";
    g.description = "a ramp to the vertex over 10 samples (test)";
    g.push_rows = {{"test-ramp", 1}};
    // The return type stated: an Eigen product expression would outlive the vertex it refers to.
    g.next = [](const DisturbanceDraw& d) -> Eigen::VectorXd { return d.vertex(d.options.vertex) * std::min(1.0, d.k / 10.0); };
    disturbance_registry().add(g);
  }
  return disturbance_registry().at("test-ramp");
}

TEST(DisturbanceRegistry, AGeneratorAddedInTheTestRunsThroughRunMarginsAndSweep) {
  const DisturbanceKindSpec& ramp = test_ramp_generator();
  EXPECT_THROW(disturbance_registry().add(ramp), InvalidValueError);  // the name is taken
  DisturbanceKindSpec bad;
  bad.name = "has space";
  bad.next = ramp.next;
  EXPECT_THROW(disturbance_registry().add(bad), InvalidValueError);
  // The YAML takes the name; an unknown one lists it among the valid names.
  const std::string base = "kind: gait\nplan: {generator: straight, steps: 3, step_length: 0.2}\nsampling: {delta: 0.04, horizon: 25}\n";
  const GaitScenario s = parse_gait_scenario(base + "disturbance:\n  x: {lower: -0.05, upper: 0.05, generator: test-ramp, vertex: 1}\n"
                                                    "  y: {lower: -0.05, upper: 0.05, generator: test-ramp, vertex: 0}\n");
  EXPECT_EQ(s.axis[0].generator.kind.name, "test-ramp");
  try {
    parse_gait_scenario(base + "disturbance:\n  x: {lower: -0.05, upper: 0.05, generator: nosuch}\n");
    ADD_FAILURE() << "an unknown generator was accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("disturbance.x.generator"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("test-ramp"), std::string::npos) << e.what();
  }
  // run: the log's w is the ramp, sample by sample (x: the upper vertex, y: the lower).
  GaitExperiment g = build_gait_experiment(s);
  const GaitRunResult r = g.run();
  ASSERT_GT(r.log.size(), 20u);
  for (size_t k = 0; k < r.log.size(); ++k) {
    const double ramp_k = std::min(1.0, double(k) / 10.0);
    ASSERT_DOUBLE_EQ(r.log[k].w[0], 0.05 * ramp_k) << "sample " << k;
    ASSERT_DOUBLE_EQ(r.log[k].w[1], -0.05 * ramp_k) << "sample " << k;
  }
  // margins: its push-table row is a generator name of margin_cell.
  EXPECT_NE(push_generator_names().find("test-ramp"), std::string::npos) << push_generator_names();
  MarginOptions mo;
  mo.relative_precision = 0.2;
  mo.grid_points = 0;
  mo.max_amplitude = 0.1;
  const MarginCell c = margin_cell(s, "lqr-tube", "eq19", "test-ramp", mo);
  EXPECT_EQ(c.generator, "test-ramp");
  EXPECT_GT(c.runs, 0);
  // sweep: a grid naming it.
  const fs::path dir = temp_dir("ramp_sweep");
  {
    std::ofstream(dir / "base.yaml") << base;
    std::ofstream(dir / "grid.yaml") << "kind: sweep\nscenario: base.yaml\ngrid:\n  formulation: [lqr-tube]\n  generator: [test-ramp, constant+]\n  wbar: [0.05]\n";
  }
  SweepOptions so;
  so.threads = 1;
  const SweepRun run = run_sweep(load_sweep_grid(dir / "grid.yaml"), dir / "out", so);
  EXPECT_EQ(run.cells_run, 2u);
  EXPECT_NE(slurp(dir / "out" / "sweep.csv").find(",test-ramp,"), std::string::npos);
  fs::remove_all(dir);
}

// A plant outside the library (README "Plants: one interface, one loop"): the LIP wrapped, with
// a fall verdict and a divergence of its own at chosen samples, through the library's one loop.
class WrappedLipPlant final : public WalkingPlant {
 public:
  WrappedLipPlant(const SampledPlan& plan, const GaitPlant& p, int fall_at, int diverge_at)
      : inner_(plan, p), fall_at_(fall_at), diverge_at_(diverge_at) {}
  double omega() const override { return inner_.omega(); }
  double dcm_limit(int a) const override { return inner_.dcm_limit(a); }
  double fall_distance() const override { return inner_.fall_distance(); }
  double outside_tolerance() const override { return inner_.outside_tolerance(); }
  void reset(GaitAxisController& ax, GaitAxisController& ay) override { inner_.reset(ax, ay); }
  void measure(int k, WalkingPlantSample* s) override {
    inner_.measure(k, s);
    s->fallen = k == fall_at_;
    if (k == diverge_at_) s->divergence = "the test's divergence at sample " + std::to_string(k);
  }
  double disturbance(int k, int a, const Eigen::Vector3d& x, double u, const GaitAxisController& c) override {
    return inner_.disturbance(k, a, x, u, c);
  }
  void record(int k, const GaitStepLog& L) override {
    EXPECT_EQ(k, recorded);  // once per logged sample, in order
    EXPECT_DOUBLE_EQ(L.t, k * 0.04);
    ++recorded;
  }
  void advance(int k, const double u[2], const double w[2]) override { inner_.advance(k, u, w); }
  void finish(int samples, GaitSummary*) override { finished = samples; }
  int recorded = 0, finished = -1;

 private:
  LipWalkingPlant inner_;
  int fall_at_, diverge_at_;
};

TEST(WalkingPlant, APlantOutsideTheLibraryRunsThroughTheOneLoop) {
  GaitScenario s = short_walk();
  for (auto& a : s.axis) a.generator.kind = DisturbanceKind::kRandom;
  GaitExperiment reference = build_gait_experiment(s);
  const GaitRunResult lip = reference.run();
  // The wrapper, never falling: the same run, number for number (inputs, disturbances, judgement).
  GaitExperiment g = build_gait_experiment(s);
  WrappedLipPlant same(g.plan, g.plant, -1, -1);
  const GaitRunResult r = run_gait_loop(g.plan, *g.x, *g.y, same);
  ASSERT_EQ(r.log.size(), lip.log.size());
  for (size_t k = 0; k < r.log.size(); ++k)
    for (int a = 0; a < 2; ++a) {
      ASSERT_EQ(r.log[k].x[a], lip.log[k].x[a]) << k;
      ASSERT_EQ(r.log[k].u[a], lip.log[k].u[a]) << k;
      ASSERT_EQ(r.log[k].w[a], lip.log[k].w[a]) << k;
    }
  EXPECT_EQ(r.summary.min_polygon_margin, lip.summary.min_polygon_margin);
  EXPECT_EQ(same.recorded, int(r.log.size()));
  EXPECT_EQ(same.finished, int(r.log.size()));
  // Its fall verdict at sample 7: logged and judged, then the run stops.
  GaitExperiment g2 = build_gait_experiment(s);
  WrappedLipPlant falls(g2.plan, g2.plant, 7, -1);
  const GaitRunResult f = run_gait_loop(g2.plan, *g2.x, *g2.y, falls);
  EXPECT_EQ(f.summary.fallen_at, 7);
  EXPECT_EQ(f.log.size(), 8u);
  EXPECT_FALSE(is_balanced(f.summary));
  // Its divergence at sample 5: the run stops before sample 5 is logged.
  GaitExperiment g3 = build_gait_experiment(s);
  WrappedLipPlant diverges(g3.plan, g3.plant, -1, 5);
  const GaitRunResult d = run_gait_loop(g3.plan, *g3.x, *g3.y, diverges);
  EXPECT_EQ(d.summary.diverged_at, 5);
  EXPECT_EQ(d.log.size(), 5u);
  EXPECT_EQ(d.summary.divergence, "the test's divergence at sample 5");
  EXPECT_EQ(diverges.finished, 5);
  EXPECT_FALSE(is_balanced(d.summary));
}

// A plant kind added outside the library (plant/plant_kind.hpp): "test-falling-lip", the LIP
// wrapped to fall at the sample its own key `fall_at` names (read from the scenario's plant: block,
// GaitScenario::plant_yaml), registered in a copy of the built-in kinds.
class FallingLipModel final : public PlantModel {
 public:
  FallingLipModel(double omega, int fall_at) : omega_(omega), fall_at_(fall_at) {}
  const std::string& kind() const override { return kind_; }
  bool can_fall() const override { return false; }
  double model_omega() const override { return omega_; }
  std::unique_ptr<PlantRun> start(const SampledPlan& plan, const PlanePlan&, const GaitPlant& lip) override {
    struct Run final : PlantRun {
      Run(const SampledPlan& plan, const GaitPlant& lip, int fall_at) : plant_(plan, lip, fall_at, -1) {}
      WalkingPlant& plant() override { return plant_; }
      std::string summary_json(const GaitSummary& m) const override { return "{\"test-falling-lip\": " + std::to_string(m.fallen_at) + "}"; }
      WrappedLipPlant plant_;
    };
    return std::make_unique<Run>(plan, lip, fall_at_);
  }

 private:
  std::string kind_ = "test-falling-lip";
  double omega_;
  int fall_at_;
};

int fall_at_of(const GaitScenario& s) {
  const YAML::Node n = YAML::Load(s.plant_yaml);
  if (!n["fall_at"]) throw ScenarioError("plant.fall_at: missing (plant.kind: test-falling-lip)");
  return n["fall_at"].as<int>();
}

PlantKind falling_lip_kind() {
  PlantKind k;
  k.key = "test-falling-lip";
  k.description = "the LIP, falling at plant.fall_at (registered by the test)";
  k.identity = [](const GaitScenario& s) { return "test-falling-lip fall_at " + std::to_string(fall_at_of(s)) + "\n"; };
  k.make = [](const GaitScenario& s) {
    PlantSetup setup;
    setup.plan = s.plan;
    setup.model = std::make_shared<FallingLipModel>(s.omega(), fall_at_of(s));
    return setup;
  };
  return k;
}

// A scenario on the test's kind, falling at sample 7.
const char* const kFallingLipScenario = R"(
kind: gait
model: {com_height: 0.8, gravity: 9.81}
sampling: {delta: 0.04, horizon: 25}
plan: {standard: straight_10}
formulation: lqr-tube
disturbance:
  x: {lower: -0.05, upper: 0.05, generator: constant, vertex: 1}
  y: {lower: -0.05, upper: 0.05, generator: constant, vertex: 1}
plant: {kind: test-falling-lip, fall_at: 7}
)";

TEST(PlantKinds, AKindAddedOutsideTheLibraryIsNamedInTheScenarioMadeAndRunByTheOneLoop) {
  const std::string text = kFallingLipScenario;
  const GaitScenario s = parse_gait_scenario(text, TUBEMPC_SOURCE_DIR "/datasets/scenarios");
  EXPECT_EQ(s.plant_kind, "test-falling-lip");
  PlantKindRegistry kinds = default_plant_kinds();
  kinds.add(falling_lip_kind());
  // The built-in registry refuses the key, naming the field and the keys it has.
  try {
    build_gait_experiment(s);
    ADD_FAILURE() << "built a plant kind the registry lacks";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()), "plant.kind: 'test-falling-lip' is not one of lip, mujoco");
  }
  GaitExperiment g = build_gait_experiment(s, default_formulations(), kinds);
  EXPECT_EQ(g.plant_model->kind(), "test-falling-lip");
  const GaitRunResult r = g.run();
  EXPECT_EQ(r.summary.fallen_at, 7);
  EXPECT_EQ(r.log.size(), 8u);
  EXPECT_EQ(run_summary_json(r.summary, g), "{\"test-falling-lip\": 7}");
  // Its identity is the kind's, and its own key changes it.
  const std::string id = plant_identity(s, kinds);
  EXPECT_NE(id.find("test-falling-lip fall_at 7\n"), std::string::npos) << id;
  GaitScenario other = parse_gait_scenario(std::string(text).replace(text.find("fall_at: 7"), 10, "fall_at: 9"),
                                           TUBEMPC_SOURCE_DIR "/datasets/scenarios");
  EXPECT_NE(plant_identity(other, kinds), id);
  GaitExperiment g9 = build_gait_experiment(other, default_formulations(), kinds);
  EXPECT_EQ(g9.run().summary.fallen_at, 9);
  // The built-in LIP kind on the same scenario runs the whole plan, as the LIP plant does.
  GaitScenario lip = s;
  lip.plant_kind = "lip";
  GaitExperiment gl = build_gait_experiment(lip);
  EXPECT_EQ(gl.run().summary.fallen_at, -1);
  EXPECT_EQ(gl.plant_model->kind(), "lip");
}

// The tools take any kind: compare, margins and sweep run the test's kind from the registry they
// are given (its fall at sample 7 in every row, cell and sweep line), and the sweep identity
// carries the kind's own key, so that editing it redoes a resumed sweep's cells.
TEST(PlantKinds, CompareMarginsAndSweepRunAKindAddedOutsideTheLibrary) {
  const fs::path dir = temp_dir("plant_kind_tools");
  const std::string scenario = kFallingLipScenario;
  std::ofstream(dir / "falls.yaml") << scenario;
  const GaitScenario s = parse_gait_scenario(scenario, dir);
  PlantKindRegistry kinds = default_plant_kinds();
  kinds.add(falling_lip_kind());
  GaitScenario lip = s;
  lip.plant_kind = "lip";

  CompareOptions co;
  co.feasible_grid = 3;
  const ComparisonReport falls = compare_formulations(s, co, default_formulations(), kinds);
  const ComparisonReport walks = compare_formulations(lip, co, default_formulations(), kinds);
  ASSERT_EQ(falls.rows.size(), walks.rows.size());
  int built = 0;
  for (size_t i = 0; i < falls.rows.size(); ++i) {
    if (!falls.rows[i].built) continue;
    ++built;
    EXPECT_EQ(falls.rows[i].run.fallen_at, 7) << falls.rows[i].formulation;
    EXPECT_EQ(walks.rows[i].run.fallen_at, -1) << walks.rows[i].formulation;
  }
  EXPECT_GE(built, 2);
  EXPECT_THROW(compare_formulations(s, co), ScenarioError);  // the built-in kinds lack it

  MarginOptions mo;
  mo.threads = 1;
  const MarginCell mf = margin_cell(s, "lqr-tube", "eq19", "constant+", mo, default_formulations(), kinds);
  const MarginCell ml = margin_cell(lip, "lqr-tube", "eq19", "constant+", mo, default_formulations(), kinds);
  EXPECT_EQ(mf.margin, 0.0);  // it falls at every amplitude
  EXPECT_NE(mf.first_failure.find("fell"), std::string::npos) << mf.first_failure;
  EXPECT_GT(ml.margin, 0.0);

  const std::string grid = "kind: sweep\nscenario: falls.yaml\ngrid: {formulation: [lqr-tube], wbar: [0.05], delta: [0.04], horizon: [25]}\n";
  EXPECT_THROW(parse_sweep_grid(grid, dir), ScenarioError);
  const SweepGrid g = parse_sweep_grid(grid, dir, default_formulations(), kinds);
  const std::string row = sweep_cell_row(g, 0);
  GaitExperiment direct = build_gait_experiment(sweep_cell_scenario(g, 0), default_formulations(), kinds);
  EXPECT_NE(row.find(sweep_result_fields(direct.run().summary)), std::string::npos) << row;
  EXPECT_EQ(direct.run().summary.fallen_at, 7);
  std::ofstream(dir / "falls.yaml") << std::string(scenario).replace(scenario.find("fall_at: 7"), 10, "fall_at: 9");
  EXPECT_NE(parse_sweep_grid(grid, dir, default_formulations(), kinds).identity, g.identity);
  fs::remove_all(dir);
}

// DESIGN §7, clause by clause: each summary fails exactly one clause (or none).
TEST(Balance, EveryToolGivesTheSameVerdictOnTheSameRun) {
  struct Case {
    const char* what;
    GaitSummary m;
    bool balanced;
  };
  GaitSummary ok;
  ok.steps = ok.planned_steps = 100;
  ok.min_polygon_margin = 0.01;
  std::vector<Case> cases{{"clean", ok, true}};
  GaitSummary m = ok;
  m.infeasible_steps[1] = 1;
  cases.push_back({"one infeasible QP", m, false});
  m = ok;
  m.polygon_violations = 1;
  cases.push_back({"one sample outside the polygon", m, false});
  m = ok;
  m.first_dcm_violation = 40;
  cases.push_back({"DCM above its limit", m, false});
  m = ok;
  m.steps = 60;
  m.fallen_at = 59;
  cases.push_back({"fell", m, false});
  m = ok;
  m.steps = 99;
  cases.push_back({"stopped early", m, false});
  for (const Case& c : cases) {
    EXPECT_EQ(is_balanced(c.m), c.balanced) << c.what;
    EXPECT_EQ(balance_failure(c.m).empty(), c.balanced) << c.what;
    std::string why;
    EXPECT_EQ(margin_run_passes(c.m, &why), c.balanced) << c.what << ": " << why;
    EXPECT_EQ(comparison_balanced_cell(c.m) == "yes", c.balanced) << c.what;
    EXPECT_EQ(sweep_result_fields(c.m).rfind(c.balanced ? "1,1," : "1,0,", 0), 0u) << c.what << ": " << sweep_result_fields(c.m);
    EXPECT_NE(c.m.to_json().find(c.balanced ? "\"balanced\": true" : "\"balanced\": false"), std::string::npos) << c.what;
  }
}

// balance.hpp on a plant that can fall: each clause decides at its edge (a stand of exactly
// kStandAfterLastStep passes, 1 ms short fails; a CoM just below kRestSpeed passes, at it fails; its
// ground point on the polygon's edge passes, 1 mm outside fails), and what a LIP's verdict counts
// (the DCM above its limit, infeasible QPs, the ZMP outside) does not decide there: it is reported
// beside (balance_remarks). Every tool's verdict agrees (the cells of the test above).
TEST(Balance, OnAPlantThatCanFallEachClauseDecidesAtItsEdgeAndTheLipsClausesDoNot) {
  GaitSummary ok;
  ok.judged_by_fall = true;
  ok.steps = ok.planned_steps = 300;
  ok.sample_time = 0.01;
  ok.stand_time = kStandAfterLastStep;
  ok.final_com_speed = kRestSpeed - 1e-6;
  ok.final_com_margin = 0.0;
  struct Case {
    const char* what;
    GaitSummary m;
    const char* failure;  // nullptr: balanced
  };
  std::vector<Case> cases{{"at every edge", ok, nullptr}};
  GaitSummary m = ok;
  m.stand_time = kStandAfterLastStep - 1e-3;
  cases.push_back({"a stand 1 ms short", m, "stood 1.999 s after its last step, not 2 s"});
  m = ok;
  m.final_com_speed = kRestSpeed;
  cases.push_back({"the CoM at the rest speed", m, "not at rest after the stand: the CoM at 0.05 m/s"});
  m = ok;
  m.final_com_margin = -1e-3;
  cases.push_back({"the CoM 1 mm outside the polygon", m, "the CoM 0.001 m outside the support polygon after the stand"});
  m = ok;
  m.fallen_at = 120;
  m.fall_cause = "pelvis at 0.41 m, below 0.5 m";
  cases.push_back({"a fall", m, "fell at 1.2 s: pelvis at 0.41 m, below 0.5 m"});
  m = ok;
  m.first_dcm_violation = 40;
  m.max_dcm_error_axis[1] = 0.3;
  m.infeasible_steps[0] = 7;
  m.polygon_violations = 3;
  m.min_polygon_margin = -0.02;
  cases.push_back({"a LIP's failures, no fall", m, nullptr});
  for (const Case& c : cases) {
    EXPECT_EQ(is_balanced(c.m), c.failure == nullptr) << c.what << ": " << balance_failure(c.m);
    if (c.failure) {
      EXPECT_NE(balance_failure(c.m).find(c.failure), std::string::npos) << c.what << ": " << balance_failure(c.m);
    }
    std::string why;
    EXPECT_EQ(margin_run_passes(c.m, &why), c.failure == nullptr) << c.what << ": " << why;
    EXPECT_EQ(comparison_balanced_cell(c.m) == "yes", c.failure == nullptr) << c.what;
  }
  EXPECT_NE(balance_remarks(cases.back().m).find("7 infeasible QPs"), std::string::npos) << balance_remarks(cases.back().m);
  EXPECT_NE(balance_remarks(cases.back().m).find("above its limit from sample 40"), std::string::npos) << balance_remarks(cases.back().m);
}

// The DCM error is the true one: x_u = x_c + xdot_c / omega* with the plant's omega*, against
// each axis's own limit (twice the sole's half-length on x, half-width on y).
TEST(Balance, TheDcmUsesThePlantsOmegaAndEachAxisOwnLimit) {
  GaitScenario s = short_walk();
  s.plant_omega_scale = 1.1;
  GaitExperiment g = build_gait_experiment(s);
  EXPECT_DOUBLE_EQ(g.plant.dcm_limit[0], 2 * s.plan.sole.half_length);
  EXPECT_DOUBLE_EQ(g.plant.dcm_limit[1], 2 * s.plan.sole.half_width);
  const double om = g.plant.omega;
  ASSERT_NEAR(om, 1.1 * s.omega(), 1e-15);
  const GaitRunResult r = g.run();
  double worst[2] = {0, 0};
  for (const GaitStepLog& L : r.log) {
    for (int a = 0; a < 2; ++a) {
      const double e = std::abs((L.x[a](0) + L.x[a](1) / om) - (L.x_ref[a](0) + L.x_ref[a](1) / om));
      EXPECT_NEAR(L.dcm_error[a], e, 1e-12) << "t = " << L.t << " axis " << a;
      worst[a] = std::max(worst[a], e);
    }
  }
  EXPECT_NEAR(r.summary.max_dcm_error_axis[0], worst[0], 1e-12);
  EXPECT_NEAR(r.summary.max_dcm_error_axis[1], worst[1], 1e-12);
  // A y error between the y limit and the x limit is a violation on y only.
  GaitScenario t = s;
  t.dcm_limit[0] = 10.0;
  t.dcm_limit[1] = 0.5 * worst[1];
  GaitExperiment h = build_gait_experiment(t);
  EXPECT_GE(h.run().summary.first_dcm_violation, 0);
  t.dcm_limit[1] = 2 * worst[1];
  GaitExperiment h2 = build_gait_experiment(t);
  EXPECT_LT(h2.run().summary.first_dcm_violation, 0);
}

// is_mpc.on_infeasible reaches every IS-MPC formulation's controller: from a CoM running away at
// 3 m/s sideways the QP is infeasible, and the step applies the previous plan (default) or the
// nearest bounded plan, whose first ZMP is on the bound the CoM runs towards (tested exactly in
// test_qp_is_mpc).
TEST(IsMpcInfeasibleRule, EveryIsMpcFormulationAppliesTheScenariosRule) {
  const Eigen::Vector3d x(0.0, 3.0, 0.0);
  for (const char* key : {"nominal-is-mpc", "tracking-is-mpc", "restricted-is-mpc", "compensated-is-mpc"}) {
    for (const IsMpcInfeasibleRule rule : {IsMpcInfeasibleRule::kPreviousPlan, IsMpcInfeasibleRule::kNearestBounded}) {
      GaitScenario s = short_walk();
      s.formulation = key;
      s.is_mpc.on_infeasible = rule;
      GaitExperiment g = build_gait_experiment(s);
      const AxisStepResult& r = g.axis(1).step(0, x);
      EXPECT_EQ(r.status, QpStatus::kInfeasible) << key;
      const bool nearest = rule == IsMpcInfeasibleRule::kNearestBounded;
      EXPECT_EQ(r.used_previous_plan, !nearest) << key;
      Eigen::VectorXd lo, hi, rlo, rhi;
      g.axis(1).horizon_bounds(0, &lo, &hi, &rlo, &rhi);
      if (nearest) EXPECT_NEAR(x(2) + s.delta * r.input, rhi(0), 1e-9) << key;
      else EXPECT_EQ(r.input, 0.0) << key;
    }
  }
}

// The shrinking box of the public robust IS-MPC: each bound moves in by 0.02 n / N.
TEST(ShrinkingBoxIsMpc, TheRestrictionIsLinearInThePredictionStep) {
  const GaitScenario base = short_walk();
  GaitScenario s = base;
  s.formulation = "shrinking-box-is-mpc";
  GaitExperiment g = build_gait_experiment(s);
  Eigen::VectorXd lo, hi, rlo, rhi;
  for (int k : {0, 7, 20}) {
    for (int a = 0; a < 2; ++a) {
      g.axis(a).horizon_bounds(k, &lo, &hi, &rlo, &rhi);
      ASSERT_EQ(lo.size(), s.horizon);
      for (int n = 1; n <= s.horizon; ++n) {
        const double t = 0.02 * n / s.horizon;
        EXPECT_NEAR(rlo(n - 1), lo(n - 1) + t, 1e-15) << "k " << k << " n " << n;
        EXPECT_NEAR(rhi(n - 1), hi(n - 1) - t, 1e-15) << "k " << k << " n " << n;
      }
    }
  }
  // Independent of the disturbance bound (not a reachable-set restriction).
  GaitScenario w = s;
  for (auto& a : w.axis) a.upper = 0.3;
  GaitExperiment gw = build_gait_experiment(w);
  Eigen::VectorXd lo2, hi2, rlo2, rhi2;
  gw.axis(1).horizon_bounds(7, &lo2, &hi2, &rlo2, &rhi2);
  g.axis(1).horizon_bounds(7, &lo, &hi, &rlo, &rhi);
  EXPECT_EQ((rlo2 - rlo).cwiseAbs().maxCoeff(), 0.0);
  // A box narrower than 2 x 0.02 empties it.
  GaitScenario narrow = s;
  narrow.plan.sole.half_width = 0.015;
  EXPECT_THROW(build_gait_experiment(narrow), DegenerateSetError);
}

// A comparison that discriminates: under the Section 4 push (eq. 18, constant 0.133) the
// tracking IS-MPC leaves the polygon and the same controller with the reachable-set restriction
// does not.
TEST(TrackingIsMpc, TheRestrictionIsWhatKeepsTheSectionFourWalkBalanced) {
  GaitScenario s = parse_gait_scenario(embedded::kSection4Scenario);
  s.formulation = "tracking-is-mpc";
  const GaitSummary nominal = build_gait_experiment(s).run().summary;
  s.formulation = "restricted-tracking-is-mpc";
  const GaitSummary restricted = build_gait_experiment(s).run().summary;
  EXPECT_FALSE(is_balanced(nominal)) << nominal.to_json();
  EXPECT_GT(nominal.polygon_violations, 0);
  EXPECT_TRUE(is_balanced(restricted)) << restricted.to_json();
}

// The options structs say what is wrong, by name (Options::IsValid).
TEST(Options, BadValuesAreRefusedByName) {
  std::string why;
  IsMpcGaitOptions io;
  io.input_weight = 0;
  EXPECT_FALSE(io.IsValid(&why));
  EXPECT_NE(why.find("input_weight"), std::string::npos) << why;
  const SampledPlan sp = sample_plan(straight_plan(3, 0.2), 0.04, 25);
  io.horizon = 25;
  try {
    IsMpcAxis axis(sp, 0, 3.5, io, std::nullopt);
    FAIL() << "Psi = 0 was accepted";
  } catch (const InvalidValueError& e) {
    EXPECT_NE(std::string(e.what()).find("input_weight (Psi) = 0"), std::string::npos) << e.what();
  }
  CompareOptions co;
  co.feasible_grid = 1;
  EXPECT_FALSE(co.IsValid(&why));
  EXPECT_NE(why.find("feasible_grid = 1"), std::string::npos) << why;
  EXPECT_THROW(compare_formulations(short_walk(), co), InvalidValueError);
  SweepOptions so;
  so.shard = 2;
  so.shards = 2;
  EXPECT_FALSE(so.IsValid(&why));
  EXPECT_NE(why.find("--shard 2/2"), std::string::npos) << why;
  AmplitudeSearchOptions ao;
  ao.relative_precision = 0;
  EXPECT_FALSE(ao.IsValid(&why));
  EXPECT_NE(why.find("relative_precision"), std::string::npos) << why;
  DisturbanceOptions d;
  d.vertex = -1;
  EXPECT_FALSE(d.IsValid(&why));
  EXPECT_THROW(DisturbanceGenerator(Box(Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 1.0)), d), InvalidValueError);
  GaitLogOptions lo;
  lo.gap_factor = 1.0;
  EXPECT_FALSE(lo.IsValid(&why));
  EXPECT_NE(why.find("gap_factor"), std::string::npos) << why;
  EXPECT_THROW(parse_gait_log("t,com_x,com_y,zmp_x,zmp_y\n", lo), InvalidValueError);
  RandomQpOptions ro;
  ro.min_variables = 20;
  EXPECT_FALSE(ro.IsValid(&why));
  EXPECT_THROW(random_qp(1, ro), InvalidValueError);
}

namespace tubempc {
namespace {

// Signed distance of p to a convex polygon, computed here from its edges (not by
// ConvexPolygon::signed_distance): inside, the least distance to an edge line; outside, minus
// the distance to the nearest point of the boundary (edge segments).
double independent_signed_distance(const std::vector<Eigen::Vector2d>& v, const Eigen::Vector2d& p) {
  bool inside = true;
  double least_line = INFINITY, least_segment = INFINITY;
  for (size_t i = 0; i < v.size(); ++i) {
    const Eigen::Vector2d a = v[i], b = v[(i + 1) % v.size()];
    const Eigen::Vector2d e = b - a;
    const double cross = e.x() * (p - a).y() - e.y() * (p - a).x();  // > 0: left of the CCW edge
    if (cross < 0) inside = false;
    least_line = std::min(least_line, cross / e.norm());
    const double t = std::clamp((p - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
    least_segment = std::min(least_segment, (p - (a + t * e)).norm());
  }
  return inside ? least_line : -least_segment;
}

}  // namespace
}  // namespace tubempc

// Every number of a run's summary equals a recount from its log, and the log's margins and
// DCM errors equal an independent recomputation from the logged states (issue 18 item 3). The
// runs: every registered formulation under an eq. 18 push at amplitudes around its own
// polygon margin, so that the set includes clean runs, runs that leave the polygon by far
// less than a millimetre, slightly, and runs that fall.
TEST(Summary, EveryNumberEqualsARecountFromTheLog) {
  using namespace tubempc;
  const FormulationRegistry& reg = default_formulations();
  int runs = 0, tiny_violations = 0, clean = 0, falls = 0, not_optimal = 0;
  for (const Formulation& f : reg.all()) {
    const std::string& key = f.key;
    for (double wbar = 0.0; wbar < 6.0; wbar = wbar == 0.0 ? 0.02 : wbar * 1.12) {
      GaitScenario s = with_push(short_walk(), "eq18", "adversarial", wbar);
      s.formulation = key;
      std::optional<GaitExperiment> g;
      try {
        g.emplace(build_gait_experiment(s));
      } catch (const DegenerateSetError&) {
        continue;  // the restriction empties at this amplitude (tested elsewhere)
      }
      const GaitRunResult r = g->run();
      const GaitSummary& m = r.summary;
      const std::string what = key + " at wbar " + std::to_string(wbar);
      const double om = g->plant.omega;
      int violations = 0, infeasible[2] = {0, 0}, first_dcm = -1;
      double min_margin = INFINITY, max_dcm[2] = {0, 0};
      for (size_t k = 0; k < r.log.size(); ++k) {
        const GaitStepLog& L = r.log[k];
        const Eigen::Vector2d zmp(L.x[0](2), L.x[1](2));
        const double margin = independent_signed_distance(g->plan.polygon(int(k)).vertices, zmp);
        ASSERT_NEAR(L.polygon_margin, margin, 1e-12) << what << " sample " << k;
        EXPECT_EQ(L.polygon_margin < -1e-9, margin < -1e-9) << what << " sample " << k;
        min_margin = std::min(min_margin, L.polygon_margin);
        violations += L.polygon_margin < -1e-9;
        for (int a = 0; a < 2; ++a) {
          infeasible[a] += L.status[a] != QpStatus::kOptimal;
          const double e = std::abs((L.x[a](0) + L.x[a](1) / om) - (L.x_ref[a](0) + L.x_ref[a](1) / om));
          ASSERT_NEAR(L.dcm_error[a], e, 1e-12) << what << " sample " << k;
          max_dcm[a] = std::max(max_dcm[a], e);
          if (first_dcm < 0 && e > g->plant.dcm_limit[a]) first_dcm = int(k);
        }
      }
      EXPECT_EQ(m.steps, int(r.log.size())) << what;
      EXPECT_EQ(m.planned_steps, g->plan.samples) << what;
      EXPECT_EQ(m.polygon_violations, violations) << what;
      EXPECT_EQ(m.min_polygon_margin, min_margin) << what;
      EXPECT_EQ(m.infeasible_steps[0], infeasible[0]) << what;
      EXPECT_EQ(m.infeasible_steps[1], infeasible[1]) << what;
      EXPECT_EQ(m.max_dcm_error_axis[0], max_dcm[0]) << what;
      EXPECT_EQ(m.max_dcm_error_axis[1], max_dcm[1]) << what;
      EXPECT_EQ(m.max_dcm_error, std::max(max_dcm[0], max_dcm[1])) << what;
      EXPECT_EQ(m.first_dcm_violation, first_dcm) << what;
      const bool fell = std::max(max_dcm[0], max_dcm[1]) > g->plant.fall_distance;
      EXPECT_EQ(m.fallen_at >= 0, fell) << what;
      if (fell) {
        EXPECT_EQ(m.fallen_at, int(r.log.size()) - 1) << what << ": the run stops at the fall";
      }
      // Balance, recounted: the whole plan walked, ZMP inside, every QP optimal, DCM within limits.
      const bool balanced = !fell && int(r.log.size()) == g->plan.samples && violations == 0 && infeasible[0] == 0 &&
                            infeasible[1] == 0 && first_dcm < 0;
      EXPECT_EQ(is_balanced(m), balanced) << what << ": " << balance_failure(m);
      ++runs;
      clean += balanced;
      falls += fell;
      not_optimal += infeasible[0] + infeasible[1] > 0;
      tiny_violations += min_margin < -1e-9 && min_margin > -1e-3;
    }
  }
  std::printf("recounted %d runs: %d balanced, %d with a violation under 1 mm, %d with a non-optimal QP, %d fell\n", runs,
              clean, tiny_violations, not_optimal, falls);
  EXPECT_GE(runs, 200);
  EXPECT_GE(clean, 5);
  EXPECT_GE(tiny_violations, 1);
  EXPECT_GE(falls, 3);
}

// On the LIP plant the one-step residual of the log is exactly the injected disturbance,
// r_k = D w_k (gait/lip_residual.hpp): the measure of "the disturbance the LIP sees" is right
// where the answer is known.
TEST(LipResidual, OnTheLipPlantItIsTheInjectedDisturbance) {
  using namespace tubempc;
  GaitScenario s = with_push(short_walk(), "eq18", "random", 0.05);
  s.formulation = "lqr-tube";
  GaitExperiment g = build_gait_experiment(s);
  const GaitRunResult r = g.run();
  const LipResiduals res = lip_residuals(r, g.plant.omega, g.plan.dt);
  ASSERT_EQ(res.r[0].size(), r.log.size() - 1);
  double worst = 0.0, largest_w = 0.0;
  for (size_t k = 0; k + 1 < r.log.size(); ++k)
    for (int a = 0; a < 2; ++a) {
      worst = std::max(worst, (res.r[a][k] - g.plant.D * r.log[k].w[a]).cwiseAbs().maxCoeff());
      largest_w = std::max(largest_w, std::abs(r.log[k].w[a]));
    }
  EXPECT_LE(worst, 1e-12);
  EXPECT_GT(largest_w, 0.03);  // the disturbance is there to be found
  EXPECT_NEAR(res.stats[0].max_abs(1), (g.plant.D.cwiseAbs() * 0.05)(1), 0.2 * 0.05 * std::abs(g.plant.D(1)));
}

// The residual per gait phase: a log built here whose states step by the exact LIP plus a known
// excess e = 0.003 m/s on the CoM velocity in every single-support sample (t_k inside a single
// support of the plan's state machine), and by nothing in double support: the single-support
// statistics find e, the double-support ones zero, and the two partition the samples.
TEST(LipResidual, PerGaitPhaseItFindsAnExcessWhereThePlanIsInSingleSupport) {
  using namespace tubempc;
  const PlanePlan plan = straight_plan(4, 0.2);
  const double delta = 0.01, omega = std::sqrt(9.81 / plan.com_height), e = 0.003;
  const LtiSystem lip = lip_discrete_closed_form(omega, delta, Eigen::Vector3d::Zero());
  const int n = int(std::lround(plan.duration() / delta));
  GaitRunResult run;
  Eigen::Vector3d x[2] = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0.01, 0.02)};
  int singles = 0;
  for (int k = 0; k < n; ++k) {
    GaitStepLog L;
    L.t = k * delta;
    bool single = false;
    for (const PlanePhase& ph : plan.phases())
      single = single || (ph.kind == PlanePhase::Kind::kSingleSupport && L.t >= ph.t_start - 1e-9 && L.t < ph.t_start + ph.duration - 1e-9);
    for (int a = 0; a < 2; ++a) {
      L.x[a] = x[a];
      L.u[a] = 0.05 * std::sin(0.3 * k + a);
      x[a] = lip.A() * x[a] + lip.B() * L.u[a] + Eigen::Vector3d(0, single ? e : 0.0, 0);
    }
    if (k + 1 < n) singles += single;
    run.log.push_back(L);
  }
  const LipResiduals res = lip_residuals(run, omega, delta);
  const LipResidualPhases by = lip_residuals_by_phase(res, plan);
  for (int a = 0; a < 2; ++a) {
    EXPECT_EQ(by.stats[1][a].samples, singles);
    EXPECT_EQ(by.stats[0][a].samples + by.stats[1][a].samples, int(res.r[a].size()));
    EXPECT_NEAR(by.stats[1][a].max_abs(1), e, 1e-12);
    EXPECT_NEAR(by.stats[1][a].median(1), e, 1e-12);
    EXPECT_LE(by.stats[0][a].max_abs(1), 1e-12) << "double support has no excess";
    EXPECT_LE(by.stats[1][a].max_abs(0), 1e-12);
  }
  EXPECT_GT(singles, n / 2);
}

// Every formulation x plan cell of the committed standard-plans comparison equals a direct
// closed loop built here (the scenario on the plan, the formulation by its registry index):
// reports/compare/standard_plans/compare.csv is what the code computes, to the last digit.
TEST(Compare, TheCommittedStandardPlansTableEqualsDirectRuns) {
  using namespace tubempc;
  const std::string root = TUBEMPC_SOURCE_DIR;
  std::ifstream in(root + "/reports/compare/standard_plans/compare.csv");
  ASSERT_TRUE(in) << "the committed comparison is missing";
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) header.push_back(f);
  }
  auto col = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << name;
    return size_t(it - header.begin());
  };
  const std::vector<std::string> plans = {"side_step_8", "stop_and_go_10", "straight_10", "turning_12"};  // sorted, as compare reads a folder
  const GaitScenario base = load_gait_scenario(root + "/datasets/scenarios/section3_lqr_tube.yaml");
  const FormulationRegistry& reg = default_formulations();
  int cells = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<double> v;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) v.push_back(std::stod(f));
    const int p = int(v[col("plan_index")]), f = int(v[col("formulation")]);
    ASSERT_LT(size_t(p), plans.size());
    ASSERT_LT(size_t(f), reg.size());
    GaitScenario s = scenario_on_plan(base, load_plan(root + "/datasets/plans/" + plans[size_t(p)] + ".yaml"), plans[size_t(p)]);
    s.formulation = reg.all()[size_t(f)].key;
    const std::string what = plans[size_t(p)] + " x " + s.formulation;
    ASSERT_EQ(v[col("built")], 1.0) << what;
    const GaitSummary m = build_gait_experiment(s).run().summary;
    EXPECT_EQ(v[col("balanced")], is_balanced(m) ? 1.0 : 0.0) << what;
    EXPECT_EQ(v[col("polygon_violations")], double(m.polygon_violations)) << what;
    EXPECT_EQ(v[col("min_polygon_margin")], m.min_polygon_margin) << what;
    EXPECT_EQ(v[col("max_dcm_error")], m.max_dcm_error) << what;
    EXPECT_EQ(v[col("max_dcm_error_x")], m.max_dcm_error_axis[0]) << what;
    EXPECT_EQ(v[col("max_dcm_error_y")], m.max_dcm_error_axis[1]) << what;
    EXPECT_EQ(v[col("infeasible")], double(m.infeasible_steps[0] + m.infeasible_steps[1])) << what;
    ++cells;
  }
  EXPECT_EQ(cells, int(plans.size() * reg.size()));
}

// The registry's `nominal` of every formulation that names one is the same controller without its
// restriction: the formulation run with W = {0} (its restriction vanishes) walks exactly as its
// nominal counterpart run with the scenario's W (a nominal formulation ignores W). The shrinking
// box's restriction is a fixed fraction of the box, not W's reachable sets, so W = {0} does not
// remove it: for it the check is that the nominal counterpart is the IS-MPC it shrinks.
TEST(Registry, EveryNominalCounterpartIsTheSameControllerWithoutItsRestriction) {
  const FormulationRegistry& reg = default_formulations();
  int checked = 0;
  for (const Formulation& f : reg.all()) {
    if (f.nominal.empty()) {
      EXPECT_EQ(reg.nominal_of(f.key), f.key) << f.key;
      continue;
    }
    // Restricted by W's reachable sets, or (the shrinking box) by a fixed schedule.
    EXPECT_TRUE(f.restricted || f.key == "shrinking-box-is-mpc") << f.key << " names a nominal counterpart but restricts nothing";
    EXPECT_EQ(reg.nominal_of(f.key), f.nominal);
    const Formulation& n = reg.at(f.nominal);
    EXPECT_FALSE(n.restricted) << f.nominal;
    if (f.key == "shrinking-box-is-mpc") {
      EXPECT_EQ(f.nominal, "nominal-is-mpc");
      continue;
    }
    GaitScenario zero = short_walk();
    zero.formulation = f.key;
    for (auto& a : zero.axis) a.lower = a.upper = 0.0;
    GaitScenario nominal = short_walk();
    nominal.formulation = f.nominal;
    // The same plant in both: the scenario's disturbance drawn (the W = {0} run's plant draws the push too).
    GaitExperiment gz = build_gait_experiment(zero), gn = build_gait_experiment(nominal);
    gz.plant = gn.plant;
    const GaitRunResult rz = gz.run(), rn = gn.run();
    ASSERT_EQ(rz.log.size(), rn.log.size()) << f.key;
    for (size_t k = 0; k < rz.log.size(); ++k)
      for (int a = 0; a < 2; ++a) ASSERT_NEAR(rz.log[k].u[a], rn.log[k].u[a], 1e-9) << f.key << " vs " << f.nominal << " at sample " << k;
    ++checked;
  }
  // lqr-tube, restricted-is-mpc, restricted-tracking-is-mpc, compensated-lqr-tube and
  // compensated-restricted-is-mpc (W = {0} and no rate: the derived W~ is {0} too, DESIGN §9).
  EXPECT_EQ(checked, 5);
}
