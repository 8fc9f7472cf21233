#include "tubempc/report/robot_pushes.hpp"

#include "parallel.hpp"
#include "text_format.hpp"

#include <chrono>
#include <functional>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tubempc/common/errors.hpp"
#include "tubempc/experiment/amplitude_search.hpp"
#include "tubempc/gait/balance.hpp"
#include "tubempc/gait/push_timing.hpp"
#include "tubempc/model/lti_system.hpp"

namespace tubempc {

bool RobotPushOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (step < 1) return fail("step = " + std::to_string(step) + " must be >= 1 (single supports are counted from 1)");
  if (!(duration > 0 && duration <= 10)) return fail("duration = " + format_double(duration) + " must lie in (0, 10] s");
  if (!(start > 0) || !(max_impulse > start) || !std::isfinite(max_impulse))
    return fail("need 0 < start < max_impulse (start " + format_double(start) + ", max_impulse " + format_double(max_impulse) + ")");
  if (!(relative_precision > 0 && relative_precision < 1))
    return fail("relative_precision = " + format_double(relative_precision) + " must lie in (0, 1)");
  if (grid_points < 0) return fail("grid_points = " + std::to_string(grid_points) + " must be >= 0");
  if (threads < 0) return fail("threads = " + std::to_string(threads) + " must be >= 0 (0: the machine's cores)");
  return true;
}

namespace {

void require_robot(const GaitScenario& s) {
  if (!s.robot) throw ScenarioError("plant.kind: robot push margins need a scenario on the robot (plant.kind: mujoco)");
}

void check(const RobotPushOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InvalidValueError("robot pushes: " + why);
}

// judge_run of `make`, its failure into *why and its summary (when it ran) into *summary.
bool judged(const std::function<GaitExperiment()>& make, std::string* why, GaitSummary* summary) {
  const JudgedRun r = judge_run(make);
  if (summary && r.built) *summary = r.summary;
  if (why) *why = r.failure;
  return r.balanced();
}

// The restriction's binding in the run of `make(scenario)`, against the nominal counterpart's
// experiment `make` builds from the same scenario with the registry's nominal key.
RestrictionBinding binding_of(const GaitScenario& s, const FormulationRegistry& registry,
                              const std::function<GaitExperiment(const GaitScenario&)>& make) {
  GaitScenario n = s;
  n.formulation = registry.nominal_of(s.formulation);
  RestrictionBinding b;
  try {
    GaitExperiment g = make(s);
    const GaitExperiment gn = make(n);
    const GaitRunResult r = g.run();
    b = restriction_binding(g, gn, r);
  } catch (const DegenerateSetError& e) {
    b.not_comparable = std::string("restriction empty: ") + e.what();
  }
  return b;
}

// The scenario with the robot push of `impulse` (none at 0).
GaitScenario robot_pushed(const GaitScenario& base, const std::string& direction, const std::string& phase, double impulse,
                          const RobotPushOptions& o) {
  GaitScenario s = base;
  if (impulse > 0) s.robot->push = RobotPushSpec{direction, phase, o.step, o.duration, impulse};
  else s.robot->push.reset();
  return s;
}

}  // namespace

namespace {

std::string impulse_text(double v, bool unbounded) {
  if (v < 0) return "-";
  return (unbounded ? ">= " : "") + report_detail::significant(v, 3);
}

}  // namespace

RobotBody robot_body(const GaitScenario& s, const FormulationRegistry& registry) {
  require_robot(s);
  const GaitExperiment g = build_gait_experiment(s, registry);
  return RobotBody{g.plant_model->mass(), g.plane_plan.sole};
}

bool robot_push_run_passes(const GaitScenario& base, const std::string& direction, const std::string& phase, double impulse,
                           const RobotPushOptions& o, std::string* why, const FormulationRegistry& registry, GaitSummary* summary) {
  require_robot(base);
  check(o);
  const GaitScenario s = robot_pushed(base, direction, phase, impulse, o);
  return judged([&] { return build_gait_experiment(s, registry); }, why, summary);
}

std::pair<int, int> lip_pulse_samples(double t0, double duration, double delta) {
  // Edges within 1e-7 samples of the grid are on it (push times are sums of phase durations).
  auto snapped = [](double v) { return std::abs(v - std::round(v)) < 1e-7 ? std::round(v) : v; };
  const int first = int(std::floor(snapped(t0 / delta)));
  const int last = int(std::ceil(snapped((t0 + duration) / delta)));  // one past the last sample overlapped
  return {first, std::max(1, last - first)};
}

GaitExperiment lip_push_experiment(const GaitScenario& base, const std::string& direction, const std::string& phase, double impulse,
                                   const RobotBody& body, const RobotPushOptions& o, const FormulationRegistry& registry) {
  check(o);
  if (!(body.mass > 0)) throw InvalidValueError("lip_push_experiment: robot mass = " + format_double(body.mass) + " must be positive");
  GaitScenario s = base;
  s.robot.reset();
  s.plant_kind = "lip";
  s.plan.sole = body.sole;
  const Eigen::Vector2d unit = robot_push_unit(direction, "direction");
  double t0 = 0.0;
  try {
    t0 = push_time(s.plan, parse_push_phase(phase, "phase"), o.step);
  } catch (const InvalidValueError& e) {
    throw ScenarioError(std::string("push step: ") + e.what());
  }
  GaitExperiment g = build_gait_experiment(s, registry);
  // The plant: the pulse w = I / (m T') on xdot_c (continuous), on the push's axis only, over the
  // samples [first, first + samples) that the push's window [t0, t0 + T) overlaps, T' = samples δ
  // (= T for a window on the sample grid): the LIP receives the impulse I whatever T, also a
  // push shorter than δ (which touched no sample before).
  g.plant.D = discretize_lip_disturbance(g.plant.omega, s.delta, Eigen::Vector3d(0, 1, 0));
  const auto [first, samples] = lip_pulse_samples(t0, o.duration, s.delta);
  const double spread = std::abs(samples * s.delta - o.duration) <= 1e-9 * o.duration ? o.duration : samples * s.delta;
  const double w = impulse / (body.mass * spread);
  for (int a = 0; a < 2; ++a) {
    const double wa = w * unit(a);
    g.plant.w_lower[a] = std::min(0.0, wa);
    g.plant.w_upper[a] = std::max(0.0, wa);
    DisturbanceOptions d;
    d.kind = wa == 0.0 ? DisturbanceKind::kZero : DisturbanceKind::kPulse;
    d.vertex = wa > 0 ? 1 : 0;
    d.pulse_start = first;
    d.pulse_samples = samples;
    g.plant.disturbance[a] = d;
  }
  return g;
}

bool lip_push_run_passes(const GaitScenario& base, const std::string& direction, const std::string& phase, double impulse,
                         const RobotBody& body, const RobotPushOptions& o, std::string* why, const FormulationRegistry& registry,
                         GaitSummary* summary) {
  return judged([&] { return lip_push_experiment(base, direction, phase, impulse, body, o, registry); }, why, summary);
}

double robot_push_time(const GaitScenario& s, const std::string& phase, int step) {
  try {
    return push_time(robot_walk_plan(s), parse_push_phase(phase, "phase"), step);
  } catch (const InvalidValueError& e) {
    throw ScenarioError(std::string("push step: ") + e.what());
  }
}

RobotPushCell robot_push_cell(const GaitScenario& s, const std::string& direction, const std::string& phase,
                              const RobotPushOptions& o, const FormulationRegistry& registry, const RobotBody* known_body) {
  require_robot(s);
  check(o);
  RobotPushCell c;
  c.formulation = s.formulation;
  c.label = registry.at(s.formulation).label;
  c.plan = s.plan.name;
  c.direction = direction;
  c.phase = phase;
  robot_push_unit(direction, "direction");
  c.push_time = robot_push_time(s, phase, o.step);
  AmplitudeSearchOptions search;
  search.start = o.start;
  search.cap = o.max_impulse;
  search.relative_precision = o.relative_precision;
  search.grid_points = o.grid_points;
  ++c.runs;
  GaitSummary unpushed;
  c.walks_unpushed = robot_push_run_passes(s, direction, phase, 0.0, o, &c.unpushed_failure, registry, &unpushed);
  c.at_margin = balance_remarks(unpushed);
  if (c.walks_unpushed) {
    double best = 0.0;  // the largest impulse seen to pass: at_margin is its run's
    auto ok = [&](double impulse) {
      std::string why;
      ++c.runs;
      GaitSummary run;
      const bool pass = robot_push_run_passes(s, direction, phase, impulse, o, &why, registry, &run);
      if (pass && impulse > best) {
        best = impulse;
        c.at_margin = balance_remarks(run);
      }
      if (!pass && (c.failing_impulse < 0 || impulse < c.failing_impulse)) {
        c.failing_impulse = impulse;
        c.first_failure = "at " + impulse_text(impulse, false) + " N s: " + why;
      }
      return pass;
    };
    const AmplitudeSearchResult r = largest_passing_amplitude(ok, search);
    c.margin = r.amplitude;
    c.unbounded = r.unbounded;
    c.grid_failure = r.grid_failure;
  }
  const Formulation& formulation = registry.at(s.formulation);
  c.restricted = !formulation.nominal.empty();  // a restriction by W (restricted) or a fixed one (the shrinking box)
  if (c.restricted)
    c.binding = binding_of(robot_pushed(s, direction, phase, c.walks_unpushed ? c.margin : 0.0, o), registry,
                           [&](const GaitScenario& x) { return build_gait_experiment(x, registry); });
  if (o.lip_counterpart) {
    const RobotBody body = known_body ? *known_body : robot_body(s, registry);
    std::string why;
    ++c.lip_runs;
    if (lip_push_run_passes(s, direction, phase, 0.0, body, o, &why, registry)) {
      auto ok = [&](double impulse) {
        ++c.lip_runs;
        return lip_push_run_passes(s, direction, phase, impulse, body, o, &why, registry);
      };
      const AmplitudeSearchResult r = largest_passing_amplitude(ok, search);
      c.lip_margin = r.amplitude;
      c.lip_unbounded = r.unbounded;
      c.lip_failing_impulse = r.first_failure;
    } else {
      c.lip_margin = 0.0;
    }
    if (c.restricted)
      c.lip_binding = binding_of(s, registry, [&](const GaitScenario& x) {
        return lip_push_experiment(x, direction, phase, c.lip_margin, body, o, registry);
      });
  }
  return c;
}

RobotPushTable robot_push_margins(const GaitScenario& s, const std::vector<std::string>& formulations,
                                  const std::vector<std::pair<std::string, PlanePlan>>& plans,
                                  const std::vector<std::string>& directions, const std::vector<std::string>& phases,
                                  const RobotPushOptions& o, const FormulationRegistry& registry) {
  require_robot(s);
  check(o);
  for (const std::string& f : formulations) registry.at(f, "formulation");
  for (const std::string& d : directions) robot_push_unit(d, "direction");
  for (const std::string& p : phases) parse_push_phase(p, "phase");
  const auto t0 = std::chrono::steady_clock::now();
  struct Job {
    GaitScenario scenario;
    std::string direction, phase;
  };
  std::vector<Job> jobs;
  for (const std::string& f : formulations)
    for (const auto& [name, plan] : plans) {
      GaitScenario on = scenario_on_plan(s, plan, name);
      on.plan.name = name;
      on.formulation = f;
      for (const std::string& d : directions)
        for (const std::string& p : phases) jobs.push_back({on, d, p});
    }
  RobotPushTable table;
  table.options = o;
  const RobotBody body = robot_body(s, registry);  // the same robot on every plan
  table.robot_mass = body.mass;
  table.cells.resize(jobs.size());
  table.threads = report_detail::worker_threads(o.threads, jobs.size());
  const std::exception_ptr error = report_detail::parallel_for(
      jobs.size(), table.threads,
      [&](size_t i) { table.cells[i] = robot_push_cell(jobs[i].scenario, jobs[i].direction, jobs[i].phase, o, registry, &body); },
      [&](size_t d) {
        if (!o.progress) return;
        std::fprintf(stderr, "\rrobot pushes: %zu/%zu cells", d, jobs.size());
        if (d == jobs.size()) std::fprintf(stderr, "\n");
        std::fflush(stderr);
      });
  if (error) std::rethrow_exception(error);
  table.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return table;
}


std::string RobotPushTable::to_markdown() const {
  std::ostringstream os;
  os << "| formulation | plan | push | phase | t [s] | robot margin [N s] | grid check below | LIP margin [N s] | robot runs | "
        "first failure on the robot | beside the verdict, at the margin | restriction binds, robot at its margin | "
        "restriction binds, LIP at its margin |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const RobotPushCell& c : cells) {
    os << "| " << c.label << " | " << c.plan << " | " << c.direction << " | " << c.phase << " | " << impulse_text(c.push_time, false) << " | ";
    if (!c.walks_unpushed) os << "not balanced unpushed";
    else os << impulse_text(c.margin, c.unbounded);
    os << " | " << (!c.walks_unpushed ? std::string("-") : c.grid_failure < 0 ? std::string("passes") : "fails at " + format_double(c.grid_failure))
       << " | " << impulse_text(c.lip_margin, c.lip_unbounded) << " | " << c.runs << " | "
       << (c.walks_unpushed ? c.first_failure : c.unpushed_failure) << " | " << c.at_margin << " | " << (c.restricted ? c.binding.to_text() : std::string("- (nominal)")) << " | "
       << (c.restricted && c.lip_margin >= 0 ? c.lip_binding.to_text() : std::string("-")) << " |\n";
  }
  return os.str();
}

std::string RobotPushTable::to_latex() const {
  std::ostringstream os;
  os << "\\begin{tabular}{llllrrr}\n\\toprule\nformulation & plan & push & phase & $t$ [s] & robot [N\\,s] & LIP [N\\,s] \\\\\n\\midrule\n";
  using report_detail::latex_text;
  for (const RobotPushCell& c : cells) {
    os << latex_text(c.label) << " & " << latex_text(c.plan) << " & " << c.direction << " & " << c.phase << " & " << impulse_text(c.push_time, false) << " & "
       << (c.walks_unpushed ? latex_text(impulse_text(c.margin, c.unbounded)) : std::string("not balanced")) << " & "
       << latex_text(impulse_text(c.lip_margin, c.lip_unbounded)) << " \\\\\n";
  }
  os << "\\bottomrule\n\\end{tabular}\n";
  return os.str();
}

CsvTable RobotPushTable::to_csv() const {
  CsvTable t;
  t.header = {"cell", "push_time", "walks_unpushed", "margin", "unbounded", "grid_failure", "failing_impulse", "runs",
              "lip_margin", "lip_unbounded", "lip_failing_impulse", "lip_runs", "restricted", "binding_samples", "binding",
              "lip_binding_samples", "lip_binding"};
  for (size_t i = 0; i < cells.size(); ++i) {
    const RobotPushCell& c = cells[i];
    t.rows.push_back({double(i), c.push_time, double(c.walks_unpushed), c.margin, double(c.unbounded), c.grid_failure,
                      c.failing_impulse, double(c.runs), c.lip_margin, double(c.lip_unbounded), c.lip_failing_impulse,
                      double(c.lip_runs), double(c.restricted), double(c.binding.samples), double(c.binding.binding),
                      double(c.lip_binding.samples), double(c.lip_binding.binding)});
  }
  return t;
}

std::string RobotPushTable::to_json() const {
  nlohmann::ordered_json j;
  j["robot_mass"] = robot_mass;
  j["step"] = options.step;
  j["duration"] = options.duration;
  j["relative_precision"] = options.relative_precision;
  j["seconds"] = seconds;
  j["threads"] = threads;
  for (const RobotPushCell& c : cells) {
    nlohmann::ordered_json e;
    e["formulation"] = c.formulation;
    e["plan"] = c.plan;
    e["direction"] = c.direction;
    e["phase"] = c.phase;
    e["push_time"] = c.push_time;
    e["walks_unpushed"] = c.walks_unpushed;
    e["margin"] = c.margin;
    e["unbounded"] = c.unbounded;
    e["grid_failure"] = c.grid_failure < 0 ? nlohmann::json(nullptr) : nlohmann::json(c.grid_failure);
    e["failing_impulse"] = c.failing_impulse < 0 ? nlohmann::json(nullptr) : nlohmann::json(c.failing_impulse);
    e["first_failure"] = c.walks_unpushed ? c.first_failure : c.unpushed_failure;
    e["at_margin"] = c.at_margin;
    e["runs"] = c.runs;
    e["lip_margin"] = c.lip_margin;
    e["lip_unbounded"] = c.lip_unbounded;
    e["lip_runs"] = c.lip_runs;
    if (c.restricted) {
      auto binding = [](const RestrictionBinding& b) {
        nlohmann::ordered_json j;
        j["samples"] = b.samples;
        j["binding"] = b.binding;
        j["binding_axis"] = {b.binding_axis[0], b.binding_axis[1]};
        j["restricted_active"] = b.restricted_active;
        j["nominal_crosses"] = b.nominal_crosses;
        j["unsolved"] = b.unsolved;
        j["restricted_rows"] = b.restricted_rows;
        j["not_comparable"] = b.not_comparable;
        return j;
      };
      e["binding"] = binding(c.binding);
      e["lip_binding"] = binding(c.lip_binding);
    }
    j["cells"].push_back(e);
  }
  return j.dump(2) + "\n";
}

}  // namespace tubempc
