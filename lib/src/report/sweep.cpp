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

#include "../io/yaml_strict.hpp"
#include "tubempc/common/errors.hpp"
#include "tubempc/io/plan.hpp"

namespace tubempc {

namespace {

using namespace yaml_strict;
namespace fs = std::filesystem;

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

GaitFormulation parse_formulation(const std::string& s, const std::string& path) {
  if (s == "nominal-mpc") return GaitFormulation::kNominalMpc;
  if (s == "lqr-tube") return GaitFormulation::kLqrTube;
  if (s == "nominal-is-mpc") return GaitFormulation::kNominalIsMpc;
  if (s == "restricted-is-mpc") return GaitFormulation::kRestrictedIsMpc;
  fail(path, "'" + s + "' is not one of nominal-mpc, lqr-tube, nominal-is-mpc, restricted-is-mpc");
}

const char* formulation_key(GaitFormulation f) {
  switch (f) {
    case GaitFormulation::kNominalMpc: return "nominal-mpc";
    case GaitFormulation::kLqrTube: return "lqr-tube";
    case GaitFormulation::kNominalIsMpc: return "nominal-is-mpc";
    case GaitFormulation::kRestrictedIsMpc: return "restricted-is-mpc";
  }
  return "?";
}

template <typename T, typename F>
std::vector<T> list(const YAML::Node& n, const std::string& path, F&& one) {
  if (!n.IsSequence() || n.size() == 0) fail(path, "expected a non-empty list");
  std::vector<T> out;
  for (size_t i = 0; i < n.size(); ++i) out.push_back(one(n[i], path + "[" + std::to_string(i) + "]"));
  return out;
}

struct Cell {
  size_t plan, formulation, direction, generator, horizon, delta, omega_error, wbar;
};

Cell cell_at(const SweepGrid& g, size_t index) {
  Cell c{};
  size_t i = index;
  auto take = [&](size_t n) {
    const size_t v = i % n;
    i /= n;
    return v;
  };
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

std::string run_cell(const SweepGrid& g, size_t index) {
  const Cell c = cell_at(g, index);
  GaitScenario s = g.base;
  s.plan = g.plans[c.plan];
  if (g.plan_names[c.plan] != "(scenario)") s.com_height = s.plan.com_height;
  const GaitFormulation f = g.formulation[c.formulation];
  const bool is_mpc = f == GaitFormulation::kNominalIsMpc || f == GaitFormulation::kRestrictedIsMpc;
  const bool restricted = f == GaitFormulation::kLqrTube || f == GaitFormulation::kRestrictedIsMpc;
  s.formulation = is_mpc ? "is-mpc" : "lqr-tube";
  s.lqr.restriction = restricted;
  s.is_mpc.restriction = restricted;
  s.horizon = g.horizon[c.horizon];
  s.lqr.horizon = s.horizon;
  s.is_mpc.horizon = s.horizon;
  s.delta = g.delta[c.delta];
  const std::string& dir = g.direction[c.direction];
  s.D = dir == "eq19" ? Eigen::Vector3d(0, 0.01, 0) : dir == "eq17" ? Eigen::Vector3d(0, 1, 0) : Eigen::Vector3d(0, 1, 1);
  s.continuous_disturbance = dir != "eq19";
  const std::string& gen = g.generator[c.generator];
  for (auto& a : s.axis) {
    a.lower = -g.wbar[c.wbar];
    a.upper = g.wbar[c.wbar];
    a.generator.kind = gen == "alternating" ? DisturbanceKind::kAlternatingVertices
                       : gen == "random"    ? DisturbanceKind::kRandom
                       : gen == "adversarial" ? DisturbanceKind::kAdversarial
                                            : DisturbanceKind::kConstantVertex;
    a.generator.vertex = gen == "constant-" ? 0 : 1;
  }
  s.axis[1].generator.seed = 2;
  s.plant_omega_scale = 1.0 + g.omega_error[c.omega_error];
  std::ostringstream os;
  os.precision(17);
  os << index << "," << g.plan_names[c.plan] << "," << formulation_key(f) << "," << dir << "," << gen << "," << g.wbar[c.wbar]
     << "," << g.omega_error[c.omega_error] << "," << s.horizon << "," << s.delta << ",";
  try {
    GaitExperiment e = build_gait_experiment(s);
    const GaitSummary m = simulate_gait(e.plan, *e.x, *e.y, e.plant).summary;
    os << 1 << "," << (m.balanced ? 1 : 0) << "," << m.polygon_violations << "," << m.min_polygon_margin << ","
       << m.max_dcm_error << "," << m.infeasible_steps[0] + m.infeasible_steps[1] << "," << m.steps << "," << m.fallen_at;
  } catch (const DegenerateSetError&) {
    os << "0,0,0,0,0,0,0,-1";  // the restriction is empty: the formulation does not exist here
  }
  os << "\n";
  return os.str();
}

fs::path cell_file(const fs::path& dir, size_t index) { return dir / "cells" / ("cell_" + std::to_string(index) + ".csv"); }

std::string read_all(const fs::path& p) { return read_file(p, 1 << 20); }

}  // namespace

std::size_t SweepGrid::size() const {
  return plans.size() * formulation.size() * direction.size() * generator.size() * horizon.size() * delta.size() *
         omega_error.size() * wbar.size();
}

SweepGrid parse_sweep_grid(const std::string& text, const fs::path& base_dir) {
  const YAML::Node root = load_one_document(text, "sweep grid");
  if (!root || !root.IsMap()) throw ScenarioError("sweep grid: expected a mapping at the top level");
  only_keys(root, "", {"kind", "scenario", "grid"});
  if (!root["kind"] || word(root["kind"], "kind") != "sweep") fail("kind", "expected 'sweep'");
  if (!root["scenario"] || !root["scenario"].IsScalar()) fail("scenario", "expected the base gait scenario's file");
  SweepGrid g;
  fs::path sc = root["scenario"].Scalar();
  if (sc.is_relative()) sc = base_dir / sc;
  try {
    g.base = load_gait_scenario(sc);
  } catch (const ScenarioError& e) {
    fail("scenario", e.what());
  }
  g.plan_names = {"(scenario)"};
  g.plans = {g.base.plan};
  if (const YAML::Node gr = root["grid"]) {
    only_keys(gr, "grid", {"wbar", "omega_error", "horizon", "delta", "formulation", "plan", "direction", "generator"});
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
    if (gr["formulation"]) g.formulation = list<GaitFormulation>(gr["formulation"], "grid.formulation", [](const YAML::Node& n, const std::string& p) {
      return parse_formulation(word(n, p), p);
    });
    if (gr["direction"]) g.direction = list<std::string>(gr["direction"], "grid.direction", [](const YAML::Node& n, const std::string& p) {
      const std::string d = word(n, p);
      if (d != "eq17" && d != "eq18" && d != "eq19") fail(p, "'" + d + "' is not one of eq17, eq18, eq19");
      return d;
    });
    if (gr["generator"]) g.generator = list<std::string>(gr["generator"], "grid.generator", [](const YAML::Node& n, const std::string& p) {
      const std::string d = word(n, p);
      static const std::set<std::string> ok{"constant+", "constant-", "alternating", "random", "adversarial"};
      if (!ok.count(d)) fail(p, "'" + d + "' is not one of constant+, constant-, alternating, random, adversarial");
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
  std::ostringstream h;
  h << std::hex << fnv1a(text);
  g.text_hash = h.str();
  return g;
}

SweepGrid load_sweep_grid(const fs::path& path) {
  std::string text;
  try {
    text = read_file(path, kDefaultMaxInputBytes);
  } catch (const InputFileError& e) {
    throw ScenarioError(std::string("sweep grid file ") + e.what());
  }
  return parse_sweep_grid(text, path.parent_path().empty() ? fs::path(".") : path.parent_path());
}

SweepRun run_sweep(const SweepGrid& g, const fs::path& dir, const SweepOptions& o) {
  if (o.shards < 1 || o.shard < 0 || o.shard >= o.shards) {
    throw InvalidValueError("--shard " + std::to_string(o.shard) + "/" + std::to_string(o.shards) + ": need 0 <= i < n");
  }
  const auto t0 = std::chrono::steady_clock::now();
  fs::create_directories(dir / "cells");
  // The grid's identity: a folder of another grid is refused, not mixed.
  const fs::path id = dir / "grid.id";
  const std::string want = g.text_hash + " " + std::to_string(g.size()) + "\n";  // the grid's hash and cell count
  if (fs::exists(id)) {
    const std::string have = read_all(id);
    if (have != want) {
      throw InvalidValueError("sweep: " + dir.string() + " holds cells of another grid (grid.id " + have.substr(0, have.size() - 1) +
                              ", this grid " + g.text_hash + ")");
    }
  } else {
    write_file_atomic(id, want);
  }
  SweepRun run;
  run.cells_total = g.size();
  std::vector<size_t> todo, mine;
  for (size_t i = size_t(o.shard); i < run.cells_total; i += size_t(o.shards)) {
    mine.push_back(i);
    if (fs::exists(cell_file(dir, i))) ++run.cells_skipped;
    else todo.push_back(i);
  }
  run.cells_in_shard = mine.size();
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const int threads = o.threads > 0 ? o.threads : int(hw);
  const std::string error = report_detail::parallel_for(
      todo.size(), threads,
      [&](size_t t) {
        const std::string row = run_cell(g, todo[t]);
        write_file_atomic(cell_file(dir, todo[t]), row);  // a cell is there whole or not at all
      },
      [&](size_t d) {
        if (!o.progress) return;
        const int width = 30, bar = int(width * double(d) / double(todo.size()));
        std::fprintf(stderr, "\rsweep [%s%s] %zu/%zu cells", std::string(size_t(bar), '#').c_str(),
                     std::string(size_t(width - bar), ' ').c_str(), d, todo.size());
        if (d == todo.size()) std::fprintf(stderr, "\n");
        std::fflush(stderr);
      });
  if (!error.empty()) throw InvalidValueError("sweep: " + error);
  run.cells_run = todo.size();
  std::string table = std::string(kHeader) + "\n";
  for (size_t i : mine) table += read_all(cell_file(dir, i));
  const std::string name = o.shards == 1 ? "sweep.csv"
                                         : "sweep_shard_" + std::to_string(o.shard) + "_of_" + std::to_string(o.shards) + ".csv";
  write_file_atomic(dir / name, table);
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return run;
}

void merge_sweeps(const std::vector<fs::path>& dirs, const fs::path& out) {
  if (dirs.empty()) throw InvalidValueError("merge: no folders");
  std::string id;
  std::map<size_t, std::string> rows;
  for (const fs::path& d : dirs) {
    if (!fs::exists(d / "grid.id")) throw InvalidValueError("merge: " + d.string() + " is not a sweep folder (no grid.id)");
    const std::string this_id = read_all(d / "grid.id");
    if (id.empty()) id = this_id;
    if (this_id != id) throw InvalidValueError("merge: " + d.string() + " holds another grid's cells");
    for (const auto& e : fs::directory_iterator(d / "cells")) {
      const std::string fname = e.path().filename().string();
      if (fname.rfind("cell_", 0) != 0 || e.path().extension() != ".csv") continue;
      const size_t index = std::stoul(fname.substr(5));
      if (index >= std::stoul(id.substr(id.find(' ') + 1))) throw InvalidValueError("merge: " + e.path().string() + " is outside the grid");
      const std::string row = read_all(e.path());
      auto [it, inserted] = rows.emplace(index, row);
      if (!inserted && it->second != row) {
        throw InvalidValueError("merge: cell " + std::to_string(index) + " differs between folders");
      }
    }
  }
  // Complete: every index 0..C-1 of the grid's C cells (grid.id: "HASH C").
  const size_t count = std::stoul(id.substr(id.find(' ') + 1));
  std::string missing;
  int nmiss = 0;
  for (size_t i = 0; i < count; ++i) {
    if (!rows.count(i)) {
      if (nmiss < 10) missing += (nmiss ? ", " : "") + std::to_string(i);
      ++nmiss;
    }
  }
  if (nmiss) throw InvalidValueError("merge: " + std::to_string(nmiss) + " cells missing (" + missing + (nmiss > 10 ? ", ..." : "") + ")");
  std::string table = std::string(kHeader) + "\n";
  for (const auto& [i, row] : rows) table += row;
  fs::create_directories(out);
  write_file_atomic(out / "sweep.csv", table);
}

}  // namespace tubempc
