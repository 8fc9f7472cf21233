#include "tubempc/report/sweep.hpp"

#include "parallel.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>
#include <cctype>
#include <cmath>
#include <cstdlib>

#include "tubempc/io/yaml_strict.hpp"
#include "tubempc/common/errors.hpp"
#include "tubempc/common/fingerprint.hpp"
#include "tubempc/common/number_text.hpp"
#include "tubempc/experiment/plant_identity.hpp"
#include "tubempc/experiment/push.hpp"
#include "tubempc/gait/balance.hpp"
#include "tubempc/gait/push_timing.hpp"
#include "tubempc/io/plan.hpp"

namespace tubempc {

namespace {

using namespace yaml_strict;
namespace fs = std::filesystem;


template <typename T, typename F>
std::vector<T> list(const YAML::Node& n, const std::string& path, F&& one) {
  if (!n.IsSequence() || n.size() == 0) fail(path, "expected a non-empty list");
  std::vector<T> out;
  for (size_t i = 0; i < n.size(); ++i) out.push_back(one(n[i], path + "[" + std::to_string(i) + "]"));
  return out;
}

struct Cell {
  size_t plan, formulation, direction, generator, horizon, delta, omega_error, wbar, push_direction, push_phase;
};

Cell cell_at(const SweepGrid& g, size_t index) {
  Cell c{};
  size_t i = index;
  auto take = [&](size_t n) {
    const size_t v = i % n;
    i /= n;
    return v;
  };
  c.push_phase = take(g.push_phase.size());
  c.push_direction = take(g.push_direction.size());
  c.wbar = take(g.wbar.size());
  c.omega_error = take(g.omega_error.size());
  c.delta = take(g.delta.size());
  c.horizon = take(g.horizon.size());
  c.generator = take(g.generator.size());
  c.direction = take(g.direction.size());
  c.formulation = take(g.formulation.size());
  c.plan = take(g.plans.size());
  return c;
}

const char* kHeader =
    "index,plan,formulation,direction,generator,wbar,omega_error,horizon,delta,built,balanced,polygon_violations,"
    "min_polygon_margin,max_dcm_error,infeasible_qps,samples,fallen_at";
constexpr int kKeyFields = 9, kResultFields = 8;

const char* kPushHeader =
    "index,plan,formulation,push_direction,push_phase,horizon,delta,walks_unpushed,margin,unbounded,grid_failure,"
    "failing_impulse,runs,lip_margin,lip_unbounded,lip_runs";

// The shape of a row: its key fields, result fields, the numeric key fields and the 0/1 field.
struct RowLayout {
  const char* header;
  int key_fields, result_fields;
  std::vector<int> numeric_keys;
  int flag;  // the field that is 0 or 1 (built / walks_unpushed)
  const char* flag_name;
};

const RowLayout& layout(SweepMeasure m) {
  static const RowLayout run{kHeader, kKeyFields, kResultFields, {5, 6, 7, 8}, 9, "built"};
  static const RowLayout push{kPushHeader, 7, 9, {5, 6}, 7, "walks_unpushed"};
  return m == SweepMeasure::kRun ? run : push;
}

const char* measure_name(SweepMeasure m) { return m == SweepMeasure::kRun ? "run" : "robot-push-margin"; }

// The cell's key: its index and grid coordinates, the first nine fields of its row.
std::string cell_key(const SweepGrid& g, size_t index) {
  const Cell c = cell_at(g, index);
  std::ostringstream os;
  os.precision(17);
  if (g.measure == SweepMeasure::kRobotPushMargin) {
    os << index << "," << g.plan_names[c.plan] << "," << g.formulation[c.formulation] << "," << g.push_direction[c.push_direction]
       << "," << g.push_phase[c.push_phase] << "," << g.horizon[c.horizon] << "," << g.delta[c.delta] << ",";
    return os.str();
  }
  os << index << "," << g.plan_names[c.plan] << "," << g.formulation[c.formulation] << ","
     << g.direction[c.direction] << "," << g.generator[c.generator] << "," << g.wbar[c.wbar] << ","
     << g.omega_error[c.omega_error] << "," << g.horizon[c.horizon] << "," << g.delta[c.delta] << ",";
  return os.str();
}

}  // namespace

GaitScenario sweep_cell_scenario(const SweepGrid& g, size_t index) {
  if (index >= g.size()) throw InvalidValueError("sweep cell " + std::to_string(index) + ": the grid has " + std::to_string(g.size()) + " cells");
  const Cell c = cell_at(g, index);
  GaitScenario s = g.plan_names[c.plan] == "(scenario)" ? g.base : scenario_on_plan(g.base, g.plans[c.plan], g.plan_names[c.plan]);
  s.formulation = g.formulation[c.formulation];
  s.horizon = g.horizon[c.horizon];
  s.lqr.horizon = s.horizon;
  s.is_mpc.horizon = s.horizon;
  s.delta = g.delta[c.delta];
  if (g.measure == SweepMeasure::kRobotPushMargin) {
    s.plan.name = g.plan_names[c.plan] == "(scenario)" ? g.base.plan.name : g.plan_names[c.plan];
    return s;
  }
  s = with_push(s, g.direction[c.direction], g.generator[c.generator], g.wbar[c.wbar], 1);
  s.plant_omega_scale = 1.0 + g.omega_error[c.omega_error];
  return s;
}

std::string sweep_result_fields(const GaitSummary& m) {
  std::ostringstream os;
  os.precision(17);
  os << 1 << "," << (is_balanced(m) ? 1 : 0) << "," << m.polygon_violations << "," << m.min_polygon_margin << ","
     << m.max_dcm_error << "," << m.infeasible_steps[0] + m.infeasible_steps[1] << "," << m.steps << "," << m.fallen_at;
  return os.str();
}

std::string sweep_header(SweepMeasure measure) { return layout(measure).header; }

std::string sweep_cell_row(const SweepGrid& g, size_t index) {
  const GaitScenario s = sweep_cell_scenario(g, index);
  std::ostringstream os;
  os.precision(17);
  os << cell_key(g, index);
  if (g.measure == SweepMeasure::kRobotPushMargin) {
    const Cell at = cell_at(g, index);
    RobotPushOptions o = g.push;
    o.threads = 1;
    o.progress = false;
    const RobotPushCell c = robot_push_cell(s, g.push_direction[at.push_direction], g.push_phase[at.push_phase], o, *g.registry);
    os << int(c.walks_unpushed) << "," << c.margin << "," << int(c.unbounded) << "," << c.grid_failure << "," << c.failing_impulse
       << "," << c.runs << "," << c.lip_margin << "," << int(c.lip_unbounded) << "," << c.lip_runs << "\n";
    return os.str();
  }
  try {
    GaitExperiment e = build_gait_experiment(s, *g.registry, *g.plants);
    os << sweep_result_fields(e.run().summary);
  } catch (const DegenerateSetError&) {
    os << "0,0,0,0,0,0,0,-1";  // the restriction is empty: the formulation does not exist here
  } catch (const IllConditionedError&) {
    os << "0,0,0,0,0,0,0,-1";  // the horizon's QP is beyond double precision (LqrTubeOptions::max_row_condition)
  }
  os << "\n";
  return os.str();
}

namespace {

// An output folder that cannot be made (a file in its path, no permission) is an IoError naming it.
void make_folder(const fs::path& dir, const char* option) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw IoError(std::string(option) + ": cannot create the folder " + dir.string() + ": " + ec.message());
}

fs::path cell_file(const fs::path& dir, size_t index) { return dir / "cells" / ("cell_" + std::to_string(index) + ".csv"); }

// A cell file: "# tubempc sweep cell INDEX grid IDENTITY" and the cell's row.
std::string cell_content(const std::string& identity, size_t index, const std::string& row) {
  return "# tubempc sweep cell " + std::to_string(index) + " grid " + identity + "\n" + row;
}

bool is_number(const std::string& f) {
  if (f.empty() || f.size() > 40) return false;
  for (char ch : f)
    if (!(std::isdigit(static_cast<unsigned char>(ch)) || ch == '-' || ch == '+' || ch == '.' || ch == 'e' || ch == 'E'))
      return false;
  char* end = nullptr;
  const double v = std::strtod(f.c_str(), &end);
  return end == f.c_str() + f.size() && std::isfinite(v);
}

// The row of a cell file, or "" with *why set when the file is not this grid's cell `index`
// (another grid, another index, a truncated or corrupt row). `key` (may be empty) is the
// expected key; merge, which has no grid, checks the index and the shape only.
std::string checked_row(const std::string& content, const std::string& identity, size_t index, const std::string& key,
                        std::string* why, SweepMeasure measure) {
  const RowLayout& L = layout(measure);
  std::string scratch;
  if (!why) why = &scratch;
  const std::string head = "# tubempc sweep cell " + std::to_string(index) + " grid " + identity + "\n";
  if (content.compare(0, head.size(), head) != 0) {
    *why = content.rfind("# tubempc sweep cell ", 0) == 0 ? "its header names another cell or grid" : "no cell header";
    return "";
  }
  const std::string row = content.substr(head.size());
  if (row.empty() || row.back() != '\n' || std::count(row.begin(), row.end(), '\n') != 1) {
    *why = "not exactly one row";
    return "";
  }
  std::vector<std::string> fields;
  std::string cur;
  for (char ch : row.substr(0, row.size() - 1)) {
    if (ch == ',') {
      fields.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  fields.push_back(cur);
  if (fields.size() != size_t(L.key_fields + L.result_fields)) {
    *why = "the row has " + std::to_string(fields.size()) + " fields, not " + std::to_string(L.key_fields + L.result_fields);
    return "";
  }
  if (fields[0] != std::to_string(index)) {
    *why = "the row is cell " + fields[0].substr(0, 40) + "'s";
    return "";
  }
  if (!key.empty() && row.compare(0, key.size(), key) != 0) {
    *why = "the row's grid coordinates are not this cell's";
    return "";
  }
  for (int i : L.numeric_keys)
    if (!is_number(fields[size_t(i)])) {
      *why = "field " + std::to_string(i + 1) + " is not a number";
      return "";
    }
  for (int i = L.key_fields; i < L.key_fields + L.result_fields; ++i)
    if (!is_number(fields[size_t(i)])) {
      *why = "field " + std::to_string(i + 1) + " is not a number";
      return "";
    }
  if (fields[size_t(L.flag)] != "0" && fields[size_t(L.flag)] != "1") {
    *why = "field " + std::to_string(L.flag + 1) + " (" + L.flag_name + ") is neither 0 nor 1";
    return "";
  }
  return row;
}

std::string read_all(const fs::path& p) { return read_file(p, 1 << 20); }

// Every input a cell's result depends on, written out: the parsed scenario (so that an edited
// scenario, plan or included file changes it, whichever file it came from).
void write_scenario(std::ostream& os, const GaitScenario& s, const PlantKindRegistry& plants) {
  os.precision(17);
  os << "name " << s.name << "\ncom_height " << s.com_height << " from_plan " << s.com_height_from_plan << " gravity "
     << s.gravity << " delta " << s.delta << " horizon " << s.horizon << " formulation " << s.formulation << "\nlqr "
     << s.lqr.horizon << " " << s.lqr.psi << " " << s.lqr.state_weight << " " << s.lqr.input_weight << "\nis_mpc "
     << s.is_mpc.horizon << " " << s.is_mpc.input_weight << " " << s.is_mpc.zmp_tracking_weight << " " << int(s.is_mpc.tail)
     << "\nD " << s.D.transpose()
     << " continuous " << s.continuous_disturbance << "\n";
  for (const auto& a : s.axis)
    os << "axis " << a.lower << " " << a.upper << " " << a.generator.kind.name << " " << a.generator.seed << " "
       << a.generator.vertex << " " << a.generator.pulse_start << " " << a.generator.pulse_samples << " " << a.generator.square_period << "\n";
  os << plant_identity(s, plants) << "plan " << s.plan_source << "\n"
     << plan_to_yaml(s.plan) << "\n";
  // The files' text too: every field, the ones listed above and the ones they miss (observer:,
  // tube.deviation, future keys), changes the identity (issue 34 item 7).
  os << "source " << s.source_text.size() << "\n" << s.source_text << "\n";
}

}  // namespace

std::size_t SweepGrid::size() const {
  return plans.size() * formulation.size() * direction.size() * generator.size() * horizon.size() * delta.size() *
         omega_error.size() * wbar.size() * push_direction.size() * push_phase.size();
}

bool SweepOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (shards < 1 || shard < 0 || shard >= shards)
    return fail("--shard " + std::to_string(shard) + "/" + std::to_string(shards) + ": need 0 <= i < n");
  if (threads < 0) return fail("--threads = " + std::to_string(threads) + " must be >= 0 (0: the machine's cores)");
  if (!(max_work > 0)) return fail("--max-work = " + format_double(max_work) + " must be positive");
  return true;
}

SweepGrid parse_sweep_grid(const std::string& text, const fs::path& base_dir, const FormulationRegistry& registry,
                           const PlantKindRegistry& plants) {
  const YAML::Node root = load_one_document(text, "sweep grid");
  if (!root || !root.IsMap()) throw ScenarioError("sweep grid: expected a mapping at the top level");
  only_keys(root, "", {"kind", "scenario", "grid", "measure", "push"});
  if (!root["kind"] || word(root["kind"], "kind") != "sweep") fail("kind", "expected 'sweep'");
  if (!root["scenario"] || !root["scenario"].IsScalar()) fail("scenario", "expected the base gait scenario's file");
  SweepGrid g;
  g.registry = &registry;
  g.plants = &plants;
  fs::path sc = root["scenario"].Scalar();
  if (sc.is_relative()) sc = base_dir / sc;
  try {
    g.base = load_gait_scenario(sc);
  } catch (const ScenarioError& e) {
    fail("scenario", e.what());
  }
  g.plan_names = {"(scenario)"};
  g.plans = {g.base.plan};
  if (root["measure"]) {
    const std::string m = word(root["measure"], "measure");
    if (m == "robot-push-margin") g.measure = SweepMeasure::kRobotPushMargin;
    else if (m != "run") fail("measure", "expected run or robot-push-margin, got '" + m + "'");
  }
  const bool push = g.measure == SweepMeasure::kRobotPushMargin;
  if (push && !g.base.robot) fail("measure", "robot-push-margin needs a base scenario on the robot (plant.kind: mujoco)");
  if (const YAML::Node p = root["push"]) {
    if (!push) fail("push", "only for measure: robot-push-margin");
    only_keys(p, "push", {"step", "duration", "precision", "max_impulse", "lip_counterpart"});
    if (p["step"]) g.push.step = int(integer(p["step"], "push.step", 1, 1000));
    if (p["duration"]) g.push.duration = number(p["duration"], "push.duration");
    if (p["precision"]) g.push.relative_precision = number(p["precision"], "push.precision");
    if (p["max_impulse"]) g.push.max_impulse = number(p["max_impulse"], "push.max_impulse");
    if (p["lip_counterpart"]) g.push.lip_counterpart = boolean(p["lip_counterpart"], "push.lip_counterpart");
    std::string why;
    if (!g.push.IsValid(&why)) fail("push", why);
  }
  if (const YAML::Node gr = root["grid"]) {
    only_keys(gr, "grid", {"wbar", "omega_error", "horizon", "delta", "formulation", "plan", "direction", "generator",
                           "push_direction", "push_phase"});
    for (const char* k : {"wbar", "omega_error", "direction", "generator"})
      if (push && gr[k]) fail(std::string("grid.") + k, "not a key of measure: robot-push-margin (the push is the disturbance)");
    for (const char* k : {"push_direction", "push_phase"})
      if (!push && gr[k]) fail(std::string("grid.") + k, "only for measure: robot-push-margin");
    const std::string& own = plants.at(g.base.plant_kind).own_disturbance;
    for (const char* k : {"omega_error", "generator"})
      if (!push && !own.empty() && gr[k])
        fail(std::string("grid.") + k, "not a key of a grid on plant.kind: " + g.base.plant_kind + ": " + own +
                                       " (grid.wbar and grid.direction set the tube's W)");
    if (gr["push_direction"]) g.push_direction = list<std::string>(gr["push_direction"], "grid.push_direction", [](const YAML::Node& n, const std::string& p) {
      const std::string d = word(n, p);
      try {
        robot_push_unit(d, p);
      } catch (const InvalidValueError& e) {
        throw ScenarioError(e.what());
      }
      return d;
    });
    if (gr["push_phase"]) g.push_phase = list<std::string>(gr["push_phase"], "grid.push_phase", [](const YAML::Node& n, const std::string& p) {
      const std::string d = word(n, p);
      try {
        parse_push_phase(d, p);
      } catch (const InvalidValueError& e) {
        throw ScenarioError(e.what());
      }
      return d;
    });
    if (gr["wbar"]) g.wbar = list<double>(gr["wbar"], "grid.wbar", [](const YAML::Node& n, const std::string& p) {
      const double v = number(n, p);
      if (!(v >= 0) || !std::isfinite(v)) fail(p, "expected a finite number >= 0");
      return v;
    });
    if (gr["omega_error"]) g.omega_error = list<double>(gr["omega_error"], "grid.omega_error", [](const YAML::Node& n, const std::string& p) {
      const double v = number(n, p);
      if (!(v > -1 && v < 1)) fail(p, "expected a relative error in (-1, 1)");
      return v;
    });
    if (gr["delta"]) g.delta = list<double>(gr["delta"], "grid.delta", [](const YAML::Node& n, const std::string& p) {
      const double v = number(n, p);
      if (!(v > 0 && v <= 0.5)) fail(p, "expected 0 < delta <= 0.5");
      return v;
    });
    if (gr["horizon"]) g.horizon = list<int>(gr["horizon"], "grid.horizon", [](const YAML::Node& n, const std::string& p) {
      return int(integer(n, p, 1, 5000));
    });
    if (gr["formulation"]) g.formulation = list<std::string>(gr["formulation"], "grid.formulation", [&](const YAML::Node& n, const std::string& p) {
      const std::string key = word(n, p);
      registry.at(key, p);
      return key;
    });
    if (gr["direction"]) g.direction = list<std::string>(gr["direction"], "grid.direction", [](const YAML::Node& n, const std::string& p) {
      const std::string d = word(n, p);
      try {
        push_direction(d, p);
      } catch (const InvalidValueError& e) {
        throw ScenarioError(e.what());
      }
      return d;
    });
    if (gr["generator"]) g.generator = list<std::string>(gr["generator"], "grid.generator", [](const YAML::Node& n, const std::string& p) {
      const std::string d = word(n, p);
      try {
        push_generator(d, p);
      } catch (const InvalidValueError& e) {
        throw ScenarioError(e.what());
      }
      return d;
    });
    if (gr["plan"]) {
      g.plan_names.clear();
      g.plans.clear();
      const YAML::Node pl = gr["plan"];
      if (!pl.IsSequence() || pl.size() == 0) fail("grid.plan", "expected a non-empty list");
      for (size_t i = 0; i < pl.size(); ++i) {
        const std::string path = "grid.plan[" + std::to_string(i) + "]";
        if (!pl[i].IsScalar()) fail(path, "expected a standard plan's name or a plan file");
        const std::string name = pl[i].Scalar();
        bool found = false;
        for (const PlanePlan& p : standard_plans()) {
          if (p.name == name) {
            g.plans.push_back(p);
            found = true;
          }
        }
        if (!found) {
          fs::path f = name;
          if (f.is_relative()) f = base_dir / f;
          try {
            g.plans.push_back(load_plan(f));
          } catch (const ScenarioError& e) {
            fail(path, e.what());
          }
        }
        g.plan_names.push_back(name);
      }
    }
  }
  for (size_t i = 0; i < g.plans.size(); ++i)
    for (double d : g.delta)
      for (int n : g.horizon) {
        try {
          check_plan_samples(g.plans[i], d, n);
        } catch (const ResourceLimitError& e) {
          fail("grid.delta", std::string("plan ") + g.plan_names[i] + ": " + e.what());
        }
      }
  for (size_t i = 0; i < g.plans.size(); ++i) {
    if (g.plan_names[i] == "(scenario)") continue;
    const GaitScenario cell = scenario_on_plan(g.base, g.plans[i], g.plan_names[i]);
    if (cell.com_height != g.plans[i].com_height) {
      g.notes.push_back("plan " + g.plan_names[i] + " states com_height " + number_text(g.plans[i].com_height) +
                        " m; the scenario's model.com_height " + number_text(cell.com_height) + " m is used");
    }
  }
  // The identity: the grid's text and everything a cell's result depends on (the parsed base
  // scenario with its plan and included files, every plan of the grid, the program's version).
  std::ostringstream all;
  all << "tubempc " << TUBEMPC_VERSION << "\n" << text << "\n";
  write_scenario(all, g.base, *g.plants);
  for (size_t i = 0; i < g.plans.size(); ++i) all << "grid plan " << g.plan_names[i] << "\n" << plan_to_yaml(g.plans[i]) << "\n";
  std::ostringstream h;
  h << std::hex << fnv1a(all.str());
  g.identity = h.str();
  return g;
}

SweepGrid load_sweep_grid(const fs::path& path, const FormulationRegistry& registry, const PlantKindRegistry& plants) {
  std::string text;
  try {
    text = read_file(path, kDefaultMaxInputBytes);
  } catch (const InputFileError& e) {
    throw ScenarioError(std::string("sweep grid file ") + e.what());
  }
  return parse_sweep_grid(text, path.parent_path().empty() ? fs::path(".") : path.parent_path(), registry, plants);
}

std::string check_sweep_cell(const std::string& content, const std::string& identity, std::size_t index, std::string* why,
                             SweepMeasure measure) {
  return checked_row(content, identity, index, "", why, measure);
}

double SweepGrid::estimated_work() const {
  // Per cell: samples x (horizon + 1) stage evaluations, the cost unit of one closed loop.
  double work = 0.0;
  const double cells_per_plan_delta_horizon = double(formulation.size() * direction.size() * generator.size() *
                                                     omega_error.size() * wbar.size());
  // A robot push-margin cell: about 15 closed loops on the robot, each some 10 times a LIP loop's cost.
  const double factor = measure == SweepMeasure::kRobotPushMargin ? 150.0 * double(push_direction.size() * push_phase.size()) : 1.0;
  for (const PlanePlan& p : plans)
    for (double d : delta)
      for (int n : horizon) work += factor * cells_per_plan_delta_horizon * std::ceil(p.duration() / d) * double(n + 1);
  return work;
}

SweepRun run_sweep(const SweepGrid& g, const fs::path& dir, const SweepOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InvalidValueError(why);
  check_output_folder(dir, "sweep -o");
  const double work = g.estimated_work() / double(o.shards);
  if (work > o.max_work) {
    std::ostringstream os;
    os << "sweep: the shard's " << (g.size() + size_t(o.shards) - 1 - size_t(o.shard)) / size_t(o.shards) << " cells are estimated at " << format_double(work)
       << " stage evaluations (samples x (N + 1) per cell), above --max-work " << format_double(o.max_work)
       << " (about " << format_double(o.max_work * 1e-7 / 3600) << " h on one core): raise --max-work or shard the grid";
    throw InvalidValueError(os.str());
  }
  const auto t0 = std::chrono::steady_clock::now();
  make_folder(dir / "cells", "sweep -o");
  // The grid's identity: a folder of another grid (or of an edited scenario) is refused, not mixed.
  const fs::path id = dir / "grid.id";
  // The identity and cell count (and the measure, when it is not a closed loop per cell).
  const std::string want = g.identity + " " + std::to_string(g.size()) +
                           (g.measure == SweepMeasure::kRun ? std::string() : std::string(" ") + measure_name(g.measure)) + "\n";
  if (fs::exists(id)) {
    const std::string have = read_all(id);
    if (have != want) {
      throw InvalidValueError("sweep: " + dir.string() + " holds cells of another grid or scenario (grid.id " +
                              have.substr(0, std::min<size_t>(64, have.find('\n'))) + ", this grid " + g.identity + ")");
    }
  } else {
    write_file_atomic(id, want);
  }
  SweepRun run;
  run.cells_total = g.size();
  std::vector<size_t> todo, mine;
  for (size_t i = size_t(o.shard); i < run.cells_total; i += size_t(o.shards)) {
    mine.push_back(i);
    const fs::path f = cell_file(dir, i);
    if (!fs::exists(f)) {
      todo.push_back(i);
      continue;
    }
    std::string why;
    std::string content;
    try {
      content = read_all(f);
    } catch (const InputFileError& e) {
      why = e.what();
    }
    if (why.empty() && !checked_row(content, g.identity, i, cell_key(g, i), &why, g.measure).empty()) {
      ++run.cells_skipped;
    } else {
      run.redone.push_back(f.string() + ": " + why);
      todo.push_back(i);
    }
  }
  run.cells_in_shard = mine.size();
  run.threads = report_detail::worker_threads(o.threads, todo.size());
  const std::exception_ptr error = report_detail::parallel_for(
      todo.size(), run.threads,
      [&](size_t t) {
        const std::string row = sweep_cell_row(g, todo[t]);
        write_file_atomic(cell_file(dir, todo[t]), cell_content(g.identity, todo[t], row));  // whole or not at all
      },
      [&](size_t d) {
        if (!o.progress) return;
        const int width = 30, bar = int(width * double(d) / double(todo.size()));
        std::fprintf(stderr, "\rsweep [%s%s] %zu/%zu cells", std::string(size_t(bar), '#').c_str(),
                     std::string(size_t(width - bar), ' ').c_str(), d, todo.size());
        if (d == todo.size()) std::fprintf(stderr, "\n");
        std::fflush(stderr);
      });
  if (error) std::rethrow_exception(error);
  run.cells_run = todo.size();
  std::string table = std::string(layout(g.measure).header) + "\n";
  for (size_t i : mine) {
    std::string why;
    const std::string row = checked_row(read_all(cell_file(dir, i)), g.identity, i, cell_key(g, i), &why, g.measure);
    if (row.empty()) throw InvalidValueError("sweep: " + cell_file(dir, i).string() + ": " + why + " (changed during the run)");
    table += row;
  }
  const std::string name = o.shards == 1 ? "sweep.csv"
                                         : "sweep_shard_" + std::to_string(o.shard) + "_of_" + std::to_string(o.shards) + ".csv";
  write_file_atomic(dir / name, table);
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return run;
}

void merge_sweeps(const std::vector<fs::path>& dirs, const fs::path& out) {
  if (dirs.empty()) throw InvalidValueError("merge: no folders");
  check_output_folder(out, "merge -o");
  const auto all_digits = [](const std::string& t) {
    return !t.empty() && std::all_of(t.begin(), t.end(), [](char ch) { return std::isdigit(static_cast<unsigned char>(ch)); });
  };
  std::string id, identity;  // grid.id as read, and its IDENTITY part
  SweepMeasure measure = SweepMeasure::kRun;
  size_t count = 0;          // its CELLS part
  std::map<size_t, std::pair<std::string, fs::path>> rows;  // index -> (row, folder)
  std::set<fs::path> seen;
  for (const fs::path& d : dirs) {
    std::error_code ec;
    const fs::path canon = fs::weakly_canonical(d, ec);
    if (!seen.insert(ec ? d : canon).second) throw InvalidValueError("merge: " + d.string() + " is named twice");
    if (!fs::exists(d / "grid.id")) throw InvalidValueError("merge: " + d.string() + " is not a sweep folder (no grid.id)");
    const std::string this_id = read_all(d / "grid.id");
    const size_t space = this_id.find(' ');
    const std::string push_suffix = std::string(" ") + measure_name(SweepMeasure::kRobotPushMargin) + "\n";
    const bool push = this_id.size() > push_suffix.size() &&
                      this_id.compare(this_id.size() - push_suffix.size(), push_suffix.size(), push_suffix) == 0;
    const size_t end = push ? this_id.size() - push_suffix.size() : this_id.size() - 1;  // the CELLS part ends here
    if (space == std::string::npos || space >= end || this_id.back() != '\n' || !all_digits(this_id.substr(space + 1, end - space - 1)) ||
        end - space - 1 > 18) {
      throw InvalidValueError("merge: " + (d / "grid.id").string() + " is not 'IDENTITY CELLS' or 'IDENTITY CELLS robot-push-margin'");
    }
    if (id.empty()) {
      id = this_id;
      identity = id.substr(0, space);
      count = std::stoul(id.substr(space + 1, end - space - 1));
      measure = push ? SweepMeasure::kRobotPushMargin : SweepMeasure::kRun;
    }
    if (this_id != id) throw InvalidValueError("merge: " + d.string() + " holds another grid's cells (or an edited scenario's)");
    if (!fs::is_directory(d / "cells")) throw InvalidValueError("merge: " + d.string() + " has no cells folder");
    for (const auto& e : fs::directory_iterator(d / "cells")) {
      const std::string fname = e.path().filename().string();
      if (fname.rfind("cell_", 0) != 0 || e.path().extension() != ".csv") continue;
      const std::string digits = fname.substr(5, fname.size() - 9);
      if (!all_digits(digits) || digits.size() > 18 || (digits.size() > 1 && digits[0] == '0')) {
        throw InvalidValueError("merge: " + e.path().string() + " is not named cell_INDEX.csv");
      }
      const size_t index = std::stoul(digits);
      if (index >= count) throw InvalidValueError("merge: " + e.path().string() + " is outside the grid of " + std::to_string(count) + " cells");
      std::string why;
      std::string content;
      try {
        content = read_all(e.path());
      } catch (const InputFileError& err) {
        why = err.what();
      }
      const std::string row = why.empty() ? checked_row(content, identity, index, "", &why, measure) : "";
      if (row.empty()) throw InvalidValueError("merge: " + e.path().string() + ": " + why + " (resume that sweep to redo it)");
      auto [it, inserted] = rows.emplace(index, std::make_pair(row, d));
      if (!inserted) {
        throw InvalidValueError("merge: cell " + std::to_string(index) + " is in both " + it->second.second.string() + " and " +
                                d.string() + " (shards overlap: every cell must come exactly once)");
      }
    }
  }
  // Complete: every index 0..C-1 of the grid's C cells (grid.id: "IDENTITY C").
  std::string missing;
  int nmiss = 0;
  for (size_t i = 0; i < count; ++i) {
    if (!rows.count(i)) {
      if (nmiss < 10) missing += (nmiss ? ", " : "") + std::to_string(i);
      ++nmiss;
    }
  }
  if (nmiss) throw InvalidValueError("merge: " + std::to_string(nmiss) + " cells missing (" + missing + (nmiss > 10 ? ", ..." : "") + ")");
  std::string table = std::string(layout(measure).header) + "\n";
  for (const auto& [i, row] : rows) table += row.first;
  make_folder(out, "merge -o");
  write_file_atomic(out / "sweep.csv", table);
}

}  // namespace tubempc
