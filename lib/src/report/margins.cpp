#include "tubempc/report/margins.hpp"

#include "parallel.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "tubempc/common/errors.hpp"

namespace tubempc {

const char* to_string(GaitFormulation f) {
  switch (f) {
    case GaitFormulation::kNominalMpc: return "nominal MPC";
    case GaitFormulation::kLqrTube: return "LQR tube";
    case GaitFormulation::kNominalIsMpc: return "nominal IS-MPC";
    case GaitFormulation::kRestrictedIsMpc: return "restricted IS-MPC";
  }
  return "?";
}

bool MarginOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(relative_precision > 0 && relative_precision < 1))
    return fail("--precision (relative_precision) = " + format_double(relative_precision) + " must lie in (0, 1)");
  if (!(start > 0) || !(max_amplitude > start))
    return fail("need 0 < start < max_amplitude (start " + format_double(start) + ", max_amplitude " + format_double(max_amplitude) + ")");
  if (grid_points < 0) return fail("grid_points = " + std::to_string(grid_points) + " must be >= 0");
  if (random_seeds < 1) return fail("--seeds (random_seeds) = " + std::to_string(random_seeds) + " must be >= 1");
  if (threads < 0) return fail("--threads = " + std::to_string(threads) + " must be >= 0 (0: the machine's cores)");
  return true;
}

namespace {

struct Direction {
  const char* name;
  Eigen::Vector3d D;
  bool continuous;
};
const Direction kDirections[] = {{"eq17", Eigen::Vector3d(0, 1, 0), true},
                                 {"eq18", Eigen::Vector3d(0, 1, 1), true},
                                 {"eq19", Eigen::Vector3d(0, 0.01, 0), false}};

struct Generator {
  const char* name;
  DisturbanceKind kind;
  int vertex;
};
const Generator kGenerators[] = {{"constant+", DisturbanceKind::kConstantVertex, 1},
                                 {"constant-", DisturbanceKind::kConstantVertex, 0},
                                 {"alternating", DisturbanceKind::kAlternatingVertices, 0},
                                 {"random", DisturbanceKind::kRandom, 0},
                                 {"adversarial", DisturbanceKind::kAdversarial, 0}};

GaitScenario with_formulation(const GaitScenario& base, GaitFormulation f) {
  GaitScenario s = base;
  const bool is_mpc = f == GaitFormulation::kNominalIsMpc || f == GaitFormulation::kRestrictedIsMpc;
  s.formulation = is_mpc ? "is-mpc" : "lqr-tube";
  const bool restricted = f == GaitFormulation::kLqrTube || f == GaitFormulation::kRestrictedIsMpc;
  s.lqr.restriction = restricted;
  s.is_mpc.restriction = restricted;
  s.tube_omega_error.reset();
  return s;
}

// One closed loop: passes (the DESIGN §7 criterion) or the reason it does not.
bool passes(const GaitScenario& s, std::string* why) {
  try {
    GaitExperiment g = build_gait_experiment(s);
    const GaitSummary m = simulate_gait(g.plan, *g.x, *g.y, g.plant).summary;
    const int infeasible = m.infeasible_steps[0] + m.infeasible_steps[1];
    if (m.balanced && infeasible == 0 && m.steps == g.plan.samples) return true;
    std::ostringstream os;
    os << m.polygon_violations << " samples outside the polygon, " << infeasible << " infeasible QPs, max DCM error "
       << m.max_dcm_error << (m.fallen_at >= 0 ? " (fell)" : "");
    *why = os.str();
  } catch (const DegenerateSetError& e) {
    *why = std::string("restriction empty: ") + e.what();
  }
  return false;
}

MarginCell compute_cell(const GaitScenario& base, GaitFormulation f, int direction, int generator, bool omega_sign_plus,
                        const MarginOptions& o) {
  MarginCell c;
  c.formulation = f;
  const bool omega = direction < 0;
  c.direction = omega ? (omega_sign_plus ? "omega+" : "omega-") : kDirections[direction].name;
  c.generator = omega ? "zero" : kGenerators[generator].name;
  const GaitScenario fs = with_formulation(base, f);
  auto ok = [&](double w) {
    bool all = true;
    const int seeds = !omega && kGenerators[generator].kind == DisturbanceKind::kRandom ? o.random_seeds : 1;
    for (int seed = 1; seed <= seeds && all; ++seed) {
      GaitScenario s = fs;
      if (omega) {
        s.plant_omega_scale = omega_sign_plus ? 1 + w : 1 - w;
        for (auto& a : s.axis) a = GaitAxisDisturbance{};
        // The tubes are built for this omega error (DESIGN §5); the nominal ones ignore it.
        if (f == GaitFormulation::kLqrTube || f == GaitFormulation::kRestrictedIsMpc) s.tube_omega_error = w;
      } else {
        s.D = kDirections[direction].D;
        s.continuous_disturbance = kDirections[direction].continuous;
        for (auto& a : s.axis) {
          a.lower = -w;
          a.upper = w;
          a.generator.kind = kGenerators[generator].kind;
          a.generator.vertex = kGenerators[generator].vertex;
          a.generator.seed = std::uint32_t(seed);
        }
        s.axis[1].generator.seed = std::uint32_t(1000 + seed);
      }
      std::string why;
      ++c.runs;
      if (!passes(s, &why)) {
        all = false;
        if (c.first_failure.empty()) {
          std::ostringstream os;
          os << "at " << w << (seeds > 1 ? " (seed " + std::to_string(seed) + ")" : std::string()) << ": " << why;
          c.first_failure = os.str();
        }
      }
    }
    return all;
  };
  const double cap = omega ? std::min(o.max_amplitude, 0.9) : o.max_amplitude;
  double lo = 0.0, hi = o.start;
  if (!ok(hi)) {
    // Below the start: halve until an amplitude passes (8 halvings: below start / 256 the
    // margin is reported as 0).
    double w = hi / 2;
    for (int i = 0; i < 8 && lo == 0.0; ++i, w /= 2) {
      if (ok(w)) lo = w;
      else hi = w;
    }
    if (lo == 0.0) {
      c.margin = 0.0;
      return c;
    }
  } else {
    while (hi <= cap && ok(hi)) {
      lo = hi;
      hi *= 2;
    }
  }
  if (hi > cap) {
    if (ok(cap)) {
      c.margin = cap;
      c.unbounded = true;
      return c;
    }
    hi = cap;
  }
  while (hi - lo > o.relative_precision * std::max(lo, o.start)) {
    const double mid = 0.5 * (lo + hi);
    (ok(mid) ? lo : hi) = mid;
  }
  c.margin = lo;
  for (int i = 1; i <= o.grid_points && lo > 0; ++i) {
    const double w = lo * i / (o.grid_points + 1);
    if (!ok(w)) {
      c.grid_failure = w;
      break;
    }
  }
  return c;
}

}  // namespace

MarginCell margin_cell(const GaitScenario& scenario, GaitFormulation f, const std::string& direction,
                       const std::string& generator, const MarginOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InvalidValueError("margins: " + why);
  if (direction == "omega+" || direction == "omega-") return compute_cell(scenario, f, -1, 0, direction == "omega+", o);
  int d = -1, g = -1;
  for (int i = 0; i < 3; ++i)
    if (direction == kDirections[i].name) d = i;
  for (int i = 0; i < 5; ++i)
    if (generator == kGenerators[i].name) g = i;
  if (d < 0) throw InvalidValueError("margin_cell: direction '" + direction + "' (eq17, eq18, eq19, omega+, omega-)");
  if (g < 0) throw InvalidValueError("margin_cell: generator '" + generator + "' (constant+, constant-, alternating, random, adversarial)");
  return compute_cell(scenario, f, d, g, false, o);
}

MarginTable robustness_margins(const GaitScenario& scenario, const MarginOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InvalidValueError("margins: " + why);
  const auto t0 = std::chrono::steady_clock::now();
  struct Job {
    GaitFormulation f;
    int direction, generator;
    bool plus;
  };
  std::vector<Job> jobs;
  for (GaitFormulation f : {GaitFormulation::kNominalMpc, GaitFormulation::kLqrTube, GaitFormulation::kNominalIsMpc,
                            GaitFormulation::kRestrictedIsMpc}) {
    for (int d = 0; d < 3; ++d)
      for (int g = 0; g < 5; ++g) jobs.push_back({f, d, g, false});
    jobs.push_back({f, -1, 0, true});
    jobs.push_back({f, -1, 0, false});
  }
  MarginTable table;
  table.cells.resize(jobs.size());
  table.threads = report_detail::worker_threads(o.threads, jobs.size());
  const std::exception_ptr error = report_detail::parallel_for(
      jobs.size(), table.threads,
      [&](size_t i) {
        table.cells[i] = compute_cell(scenario, jobs[i].f, jobs[i].direction, jobs[i].generator, jobs[i].plus, o);
      },
      [&](size_t d) {
        if (!o.progress) return;
        std::fprintf(stderr, "\rmargins: %zu/%zu cells", d, jobs.size());
        if (d == jobs.size()) std::fprintf(stderr, "\n");
        std::fflush(stderr);
      });
  if (error) std::rethrow_exception(error);
  table.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return table;
}

std::string MarginTable::to_markdown() const {
  std::ostringstream os;
  os << "| formulation | direction | generator | margin | grid check below | runs | first failure |\n|---|---|---|---|---|---|---|\n";
  for (const MarginCell& c : cells) {
    os << "| " << to_string(c.formulation) << " | " << c.direction << " | " << c.generator << " | "
       << (c.unbounded ? ">= " : "") << format_double(c.margin) << " | "
       << (c.grid_failure < 0 ? std::string("passes") : "fails at " + format_double(c.grid_failure)) << " | " << c.runs << " | "
       << c.first_failure << " |\n";
  }
  return os.str();
}

CsvTable MarginTable::to_csv() const {
  CsvTable t;
  t.header = {"formulation", "direction", "generator", "margin", "unbounded", "grid_failure", "runs"};
  for (const MarginCell& c : cells) {
    const double dir = c.direction == "eq17" ? 17 : c.direction == "eq18" ? 18 : c.direction == "eq19" ? 19
                     : c.direction == "omega+" ? 1 : -1;
    double gen = 0;
    for (int g = 0; g < 5; ++g)
      if (c.generator == kGenerators[g].name) gen = g + 1;
    t.rows.push_back({double(int(c.formulation)), dir, gen, c.margin, double(c.unbounded), c.grid_failure, double(c.runs)});
  }
  return t;
}

std::string MarginTable::to_json() const {
  nlohmann::ordered_json j;
  j["seconds"] = seconds;
  j["threads"] = threads;
  for (const MarginCell& c : cells) {
    nlohmann::ordered_json e;
    e["formulation"] = to_string(c.formulation);
    e["direction"] = c.direction;
    e["generator"] = c.generator;
    e["margin"] = c.margin;
    e["unbounded"] = c.unbounded;
    e["grid_failure"] = c.grid_failure < 0 ? nlohmann::json(nullptr) : nlohmann::json(c.grid_failure);
    e["runs"] = c.runs;
    e["first_failure"] = c.first_failure;
    j["cells"].push_back(e);
  }
  return j.dump(2) + "\n";
}

}  // namespace tubempc
