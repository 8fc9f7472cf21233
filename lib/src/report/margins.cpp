#include "tubempc/report/margins.hpp"

#include "parallel.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "tubempc/common/errors.hpp"
#include "tubempc/experiment/amplitude_search.hpp"
#include "tubempc/experiment/push.hpp"
#include "tubempc/gait/balance.hpp"

namespace tubempc {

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

// One closed loop of the scenario under `registry`: passes (is_balanced) or the reason it does not.
bool passes(const GaitScenario& s, const FormulationRegistry& registry, const PlantKindRegistry& plants, std::string* why) {
  const JudgedRun r = judge_run(s, registry, plants);
  *why = r.failure;
  return r.balanced();
}

// direction: a push direction's name, or "" for the omega margin (sign by omega_sign_plus).
MarginCell compute_cell(const GaitScenario& base, const Formulation& f, const std::string& direction,
                        const std::string& generator, bool omega_sign_plus, const MarginOptions& o,
                        const FormulationRegistry& registry, const PlantKindRegistry& plants) {
  MarginCell c;
  c.formulation = f.key;
  c.label = f.label;
  const bool omega = direction.empty();
  c.direction = omega ? (omega_sign_plus ? "omega+" : "omega-") : direction;
  c.generator = omega ? "zero" : generator;
  GaitScenario fs = base;
  fs.formulation = f.key;
  auto ok = [&](double w) {
    bool all = true;
    const int seeds = !omega && disturbance_registry().at(push_generator(generator).kind.name).seeded ? o.random_seeds : 1;
    for (int seed = 1; seed <= seeds && all; ++seed) {
      GaitScenario s;
      if (omega) {
        s = fs;
        s.plant_omega_scale = omega_sign_plus ? 1 + w : 1 - w;
        for (auto& a : s.axis) a = GaitAxisDisturbance{};
        // The tube is built for this omega error (DESIGN §5); a nominal formulation ignores it.
        s.tube_omega_error = w;
      } else {
        s = with_push(fs, direction, generator, w, std::uint32_t(seed));
      }
      std::string why;
      ++c.runs;
      if (!passes(s, registry, plants, &why)) {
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
  AmplitudeSearchOptions search;
  search.start = o.start;
  search.cap = omega ? std::min(o.max_amplitude, 0.9) : o.max_amplitude;
  search.relative_precision = o.relative_precision;
  search.grid_points = o.grid_points;
  const AmplitudeSearchResult r = largest_passing_amplitude(ok, search);
  c.margin = r.amplitude;
  c.unbounded = r.unbounded;
  c.grid_failure = r.grid_failure;
  c.failing_amplitude = r.first_failure;
  return c;
}

}  // namespace

bool margin_run_passes(const GaitSummary& m, std::string* why) {
  const std::string failure = balance_failure(m);
  if (failure.empty()) return true;
  if (why) *why = failure;
  return false;
}

MarginCell margin_cell(const GaitScenario& scenario, const std::string& formulation, const std::string& direction,
                       const std::string& generator, const MarginOptions& o, const FormulationRegistry& registry,
                       const PlantKindRegistry& plants) {
  std::string why;
  if (!o.IsValid(&why)) throw InvalidValueError("margins: " + why);
  const Formulation& f = registry.at(formulation);
  if (direction == "omega+" || direction == "omega-") return compute_cell(scenario, f, "", "", direction == "omega+", o, registry, plants);
  push_direction(direction, "margin_cell: direction (or omega+, omega-)");
  push_generator(generator, "margin_cell: generator");
  return compute_cell(scenario, f, direction, generator, false, o, registry, plants);
}

MarginTable robustness_margins(const GaitScenario& scenario, const MarginOptions& o, const FormulationRegistry& registry,
                               const PlantKindRegistry& plants) {
  std::string why;
  if (!o.IsValid(&why)) throw InvalidValueError("margins: " + why);
  const auto t0 = std::chrono::steady_clock::now();
  struct Job {
    const Formulation* f;
    std::string direction, generator;
    bool plus;
  };
  std::vector<Job> jobs;
  MarginTable table;
  for (const Formulation& f : registry.all()) {
    table.formulations.push_back(f.key);
    for (const PushDirection& d : push_directions())
      for (const PushGenerator& g : push_generators()) jobs.push_back({&f, d.name, g.name, false});
    jobs.push_back({&f, "", "", true});
    jobs.push_back({&f, "", "", false});
  }
  table.cells.resize(jobs.size());
  table.threads = report_detail::worker_threads(o.threads, jobs.size());
  const std::exception_ptr error = report_detail::parallel_for(
      jobs.size(), table.threads,
      [&](size_t i) {
        table.cells[i] = compute_cell(scenario, *jobs[i].f, jobs[i].direction, jobs[i].generator, jobs[i].plus, o, registry, plants);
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
    os << "| " << c.label << " | " << c.direction << " | " << c.generator << " | "
       << (c.unbounded ? ">= " : "") << format_double(c.margin) << " | "
       << (c.grid_failure < 0 ? std::string("passes") : "fails at " + format_double(c.grid_failure)) << " | " << c.runs << " | "
       << c.first_failure << " |\n";
  }
  return os.str();
}

CsvTable MarginTable::to_csv() const {
  CsvTable t;
  t.header = {"formulation", "direction", "generator", "margin", "unbounded", "grid_failure", "runs"};
  const std::vector<PushGenerator> generators = push_generators();
  for (const MarginCell& c : cells) {
    const double dir = c.direction == "eq17" ? 17 : c.direction == "eq18" ? 18 : c.direction == "eq19" ? 19
                     : c.direction == "omega+" ? 1 : -1;
    double gen = 0;
    for (size_t g = 0; g < generators.size(); ++g)
      if (c.generator == generators[g].name) gen = double(g + 1);
    double code = -1;
    for (size_t f = 0; f < formulations.size(); ++f)
      if (formulations[f] == c.formulation) code = double(f);
    t.rows.push_back({code, dir, gen, c.margin, double(c.unbounded), c.grid_failure, double(c.runs)});
  }
  return t;
}

std::string MarginTable::to_json() const {
  nlohmann::ordered_json j;
  j["seconds"] = seconds;
  j["threads"] = threads;
  for (const MarginCell& c : cells) {
    nlohmann::ordered_json e;
    e["formulation"] = c.formulation;
    e["label"] = c.label;
    e["direction"] = c.direction;
    e["generator"] = c.generator;
    e["margin"] = c.margin;
    e["unbounded"] = c.unbounded;
    e["grid_failure"] = c.grid_failure < 0 ? nlohmann::json(nullptr) : nlohmann::json(c.grid_failure);
    e["failing_amplitude"] = c.failing_amplitude < 0 ? nlohmann::json(nullptr) : nlohmann::json(c.failing_amplitude);
    e["runs"] = c.runs;
    e["first_failure"] = c.first_failure;
    j["cells"].push_back(e);
  }
  return j.dump(2) + "\n";
}

}  // namespace tubempc
