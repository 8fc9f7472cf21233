#include "tubempc/report/compare.hpp"

#include "benchmark_json.hpp"

#include "text_format.hpp"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include <set>
#include <vector>

#include "tubempc/io/text_limits.hpp"
#include <sstream>

#include "tubempc/common/errors.hpp"
#include "tubempc/io/files.hpp"
#include "tubempc/gait/balance.hpp"
#include "tubempc/report/reproduce.hpp"

namespace tubempc {

namespace {

using report_detail::latex_text;
using report_detail::significant;

// The scenario's disturbance as a margin direction name (for the margin column).
std::string direction_of(const GaitScenario& s) {
  if (!s.continuous_disturbance) return "eq19";
  return s.D(2) != 0 ? "eq18" : "eq17";
}

}  // namespace

bool CompareOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (feasible_grid < 2 || feasible_grid > 1000) return fail("feasible_grid = " + std::to_string(feasible_grid) + " must lie in 2..1000");
  if (!(grid_position > 0) || !std::isfinite(grid_position)) return fail("grid_position = " + format_double(grid_position) + " must be positive");
  if (!(grid_velocity > 0) || !std::isfinite(grid_velocity)) return fail("grid_velocity = " + format_double(grid_velocity) + " must be positive");
  if (margins) return margin_options.IsValid(why);
  return true;
}

namespace {
bool on_robot(const std::vector<ComparisonReport>& reports) {
  for (const ComparisonReport& r : reports)
    for (const ComparisonRow& w : r.rows)
      if (w.robot) return true;
  return false;
}
}  // namespace

std::string comparison_balanced_cell(const GaitSummary& m) { return is_balanced(m) ? "yes" : "**no**"; }

ComparisonReport compare_formulations(const GaitScenario& base, const CompareOptions& o, const FormulationRegistry& registry,
                                      const PlantKindRegistry& plants) {
  std::string why;
  if (!o.IsValid(&why)) throw InvalidValueError("CompareOptions: " + why);
  ComparisonReport rep;
  rep.plan = base.plan.name;
  for (const Formulation& f : registry.all()) {
    ComparisonRow row;
    row.formulation = f.key;
    row.label = f.label;
    row.source = f.source;
    GaitScenario s = base;
    s.formulation = f.key;
    try {
      GaitExperiment g = build_gait_experiment(s, registry, plants);
      row.built = true;
      const GaitRunResult r = g.run();
      row.run = r.summary;
      // A plant that can fall is judged by what it did; its landings against the plan beside.
      if (g.plant_model->can_fall()) {
        row.robot = true;
        const PlantLandings l = g.last_run->landings();
        row.landings = l.landed;
        row.planned_landings = l.planned;
        row.worst_landing = l.worst_position;
        row.worst_landing_yaw = l.worst_yaw;
      }
      for (const GaitStepLog& L : r.log)
        for (int a = 0; a < 2; ++a) row.max_com_deviation = std::max(row.max_com_deviation, std::abs(L.x[a](0) - L.x_ref[a](0)));
      // Conservatism 1: the restricted ZMP width along the horizon, averaged over every 10th sample.
      for (int a = 0; a < 2; ++a) {
        double sum = 0.0;
        long count = 0;
        Eigen::VectorXd lo, hi, rlo, rhi;
        for (int k = 0; k < g.plan.samples; k += 10) {
          g.axis(a).horizon_bounds(k, &lo, &hi, &rlo, &rhi);
          sum += (rhi - rlo).sum();
          count += rhi.size();
        }
        row.mean_width[a] = sum / double(count);
      }
      // Conservatism 2: the sagittal initial states (x_c, xdot_c) whose first QP is feasible.
      GaitExperiment fresh = build_gait_experiment(s, registry, plants);
      GaitAxisController& ax = *fresh.x;
      const Eigen::Vector3d x0 = ax.reference_states().row(0).transpose();
      const int G = o.feasible_grid;
      // The area by the trapezoidal rule on the G x G points (edge points carry half a cell,
      // corners a quarter), so that a fully feasible grid gives the sampled region's area
      // (2 grid_position) (2 grid_velocity) exactly; G^2 full cells overstated it by (G/(G-1))^2.
      int feasible = 0;
      double weight = 0.0;
      for (int i = 0; i < G; ++i) {
        for (int j = 0; j < G; ++j) {
          Eigen::Vector3d x = x0;
          x(0) += o.grid_position * (2.0 * i / (G - 1) - 1.0);
          x(1) += o.grid_velocity * (2.0 * j / (G - 1) - 1.0);
          if (ax.step(0, x).status != QpStatus::kOptimal) continue;
          ++feasible;
          weight += (i == 0 || i == G - 1 ? 0.5 : 1.0) * (j == 0 || j == G - 1 ? 0.5 : 1.0);
        }
      }
      const double cell = (2 * o.grid_position / (G - 1)) * (2 * o.grid_velocity / (G - 1));
      row.feasible_area = weight * cell;
      row.area_is_grid = feasible == G * G;
      if (o.margins) row.margin = margin_cell(s, f.key, direction_of(s), "constant+", o.margin_options, registry, plants).margin;
    } catch (const DegenerateSetError& e) {
      row.built = false;
      row.why_not = e.what();
    } catch (const IllConditionedError& e) {
      row.built = false;
      row.why_not = e.what();
    }
    rep.rows.push_back(row);
  }
  return rep;
}

// The "ZMP outside" cell: the samples with the true ZMP outside the true polygon, and on the
// robot those with no foot on the floor beside them (no polygon, no ZMP: not counted as outside).
namespace {
std::string outside_cell(const GaitSummary& m) {
  std::string cell = std::to_string(m.polygon_violations);
  if (m.no_zmp_samples > 0) cell += " (" + std::to_string(m.no_zmp_samples) + " with no foot on the floor)";
  return cell;
}

// Stated only when it is not the default (the largest-area box).
std::string zmp_box_sentence(const GaitScenario& s) {
  if (s.zmp_box_y_weight == 1.0) return "";
  return "; the ZMP box inside a turned sole maximises hx hy^" + significant(s.zmp_box_y_weight) + " (sampling.zmp_box_y_weight)";
}
}  // namespace

std::string comparison_preamble(const std::string& command, const GaitScenario& base, const std::string& refused,
                                const std::string& height_notes, const CompareOptions& o, const PlantKindRegistry& plants) {
  std::ostringstream head;
  head << "# " << command << "\n\n"
       << "Formulations: every registered one (the table after the results names each one's source); the scenario's "
          "disturbance, delta = " << format_double(base.delta) << " s, N = " << base.horizon
       << zmp_box_sentence(base)
       << "." << infeasible_rule_sentence(base) << " Balanced (DESIGN §7): the whole plan with the true ZMP in the true polygon, no infeasible QP and the DCM of "
          "the plant's omega* within twice the sole's half-size on each axis. "
          "Conservatism: the mean width of the restricted ZMP bounds over the horizon (every 10th sample; against the "
          "box's own width, the nominal rows, it is what a restriction gives up: a reachable-set restriction grows with "
          "the disturbance bound, a fixed one such as the shrinking box does not), and the area of initial sagittal "
          "(x_c, xdot_c) on a " << o.feasible_grid << " x " << o.feasible_grid << " grid (+-" << o.grid_position << " m, +-"
       << o.grid_velocity << " m/s around the reference) whose first QP is feasible (the LQR tube's QP is feasible from "
          "every state: u = xdot_z always meets the ZMP rows).";
  // The plant's own words: how a plant that can fall is judged, what it adds (PlantKind::report_text).
  if (const PlantKind& kind = plants.at(base.plant_kind); kind.report_text) head << kind.report_text(base);
  head << "\n\n";
  if (!refused.empty()) head << "Plans refused:\n" << refused << "\n";
  if (!height_notes.empty()) head << "CoM height (the scenario's model.com_height when stated, else each plan's own):\n" << height_notes << "\n";
  head << "![the outcome of each run](compare_outcome.svg)\n\n![minimum polygon margin](compare_margin.svg)\n\n![restricted lateral width](compare_width.svg)\n\n";
  return head.str();
}

std::string infeasible_rule_sentence(const GaitScenario& s) {
  if (s.is_mpc.on_infeasible != IsMpcInfeasibleRule::kNearestBounded) return "";
  return " An infeasible IS-MPC QP applies the nearest bounded plan (is_mpc.on_infeasible: nearest-bounded, DESIGN §4) and is"
         " still counted as infeasible.";
}

std::string comparison_scenario_text(const GaitScenario& s) {
  std::ostringstream os;
  os << "plant.kind " << s.plant_kind;
  if (s.robot) os << ", robot " << s.robot->robot;
  os << ", delta = " << significant(s.delta) << " s, N = " << s.horizon << ", W x [" << significant(s.axis[0].lower) << ", "
     << significant(s.axis[0].upper) << "], y [" << significant(s.axis[1].lower) << ", " << significant(s.axis[1].upper) << "]";
  if (s.is_mpc.on_infeasible == IsMpcInfeasibleRule::kNearestBounded) os << ", is_mpc.on_infeasible nearest-bounded";
  if (s.zmp_box_y_weight != 1.0) os << ", sampling.zmp_box_y_weight " << significant(s.zmp_box_y_weight);
  return os.str();
}

std::string ComparisonReport::to_markdown() const { return comparison_markdown({*this}, ""); }
std::string ComparisonReport::to_latex() const { return comparison_latex({*this}); }

std::string comparison_markdown(const std::vector<ComparisonReport>& reports, const std::string& header) {
  std::ostringstream os;
  os << header;
  const bool margins = !reports.empty() && !reports[0].rows.empty() && reports[0].rows[0].margin >= 0;
  const bool robot = on_robot(reports);
  os << "| plan | formulation | balanced | ZMP outside | min polygon margin [m] | max CoM deviation [m] | max DCM error [m] | "
        "infeasible QPs | QP median / p90 [us] | mean restricted width x / y [m] | feasible (x_c, xdot_c) area [m^2/s] |"
     << (margins ? " margin (constant push) |" : "") << (robot ? " fell | feet landed / planned | worst landing [cm / deg] |" : "")
     << "\n|---|---|---|---|---|---|---|---|---|---|---|" << (margins ? "---|" : "") << (robot ? "---|---|---|" : "") << "\n";
  for (const ComparisonReport& r : reports) {
    for (const ComparisonRow& w : r.rows) {
      os << "| " << r.plan << " | " << w.label << " | ";
      if (!w.built) {
        os << "not built: restriction empty | | | | | | | | |" << (margins ? " |" : "") << (robot ? " | | |" : "") << "\n";
        continue;
      }
      const GaitSummary& m = w.run;
      os << comparison_balanced_cell(m) << " | " << outside_cell(m) << " | " << significant(m.min_polygon_margin) << " | " << significant(w.max_com_deviation) << " | "
         << significant(m.max_dcm_error) << " | " << m.infeasible_steps[0] + m.infeasible_steps[1] << " | " << significant(m.solve_median_us, 3)
         << " / " << significant(m.solve_p90_us, 3) << " | " << significant(w.mean_width[0]) << " / " << significant(w.mean_width[1]) << " | "
         << (w.area_is_grid ? ">= " : "") << significant(w.feasible_area) << " |";
      if (margins) os << " " << significant(w.margin) << " |";
      if (robot) {
        // The robot's own verdict: a fall with its time and cause; a walk that did not fall and
        // is not balanced says why (the stand, not at rest).
        os << " " << (m.diverged_at >= 0 ? "the simulation diverged at sample " + std::to_string(m.diverged_at)
                      : is_balanced(m)   ? std::string("no")
                                         : balance_failure(m)) << " | " << w.landings << " / "
           << w.planned_landings << " | ";
        if (w.landings > 0) os << significant(100 * w.worst_landing, 2) << " / " << significant(w.worst_landing_yaw * 180 / M_PI, 2);
        os << " |";
      }
      os << "\n";
    }
  }
  if (!reports.empty()) {
    os << "\n| formulation | key | source |\n|---|---|---|\n";
    for (const ComparisonRow& w : reports[0].rows) os << "| " << w.label << " | `" << w.formulation << "` | " << w.source << " |\n";
  }
  return os.str();
}

std::string comparison_latex(const std::vector<ComparisonReport>& reports) {
  std::ostringstream os;
  os << "% Generated by tubempc compare; needs \\usepackage{booktabs}\n\\begin{tabular}{llrrrrrrr}\n\\toprule\n"
     << "plan & formulation & outside & min margin [m] & CoM dev. [m] & infeasible & QP median [$\\mu$s] & width $x$ [m] & "
        "width $y$ [m] \\\\\n\\midrule\n";
  for (size_t p = 0; p < reports.size(); ++p) {
    const ComparisonReport& r = reports[p];
    const std::string escaped = latex_text(r.plan);
    for (const ComparisonRow& w : r.rows) {
      os << escaped << " & " << latex_text(w.label) << " & ";
      if (!w.built) {
        os << "\\multicolumn{7}{l}{restriction empty} \\\\\n";
        continue;
      }
      const GaitSummary& m = w.run;
      os << outside_cell(m) << " & " << significant(m.min_polygon_margin) << " & " << significant(w.max_com_deviation) << " & "
         << m.infeasible_steps[0] + m.infeasible_steps[1] << " & " << significant(m.solve_median_us, 3) << " & " << significant(w.mean_width[0])
         << " & " << significant(w.mean_width[1]) << " \\\\\n";
    }
    if (p + 1 < reports.size()) os << "\\midrule\n";
  }
  os << "\\bottomrule\n\\end{tabular}\n";
  if (!reports.empty()) {
    os << "\n% The formulations' sources\n\\begin{tabular}{ll}\n\\toprule\nformulation & source \\\\\n\\midrule\n";
    for (const ComparisonRow& w : reports[0].rows) os << latex_text(w.label) << " & " << latex_text(w.source) << " \\\\\n";
    os << "\\bottomrule\n\\end{tabular}\n";
  }
  return os.str();
}

namespace report_detail {

nlohmann::json parse_strict_json(const std::string& text, const std::string& what) {
  check_nesting_depth(text, what);
  // Strict as every reader: a duplicate key is an error (nlohmann would keep the last one).
  std::vector<std::set<std::string>> keys;
  std::string duplicate;
  const nlohmann::json::parser_callback_t check_keys = [&](int, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    if (event == nlohmann::json::parse_event_t::object_start) keys.emplace_back();
    else if (event == nlohmann::json::parse_event_t::object_end && !keys.empty()) keys.pop_back();
    else if (event == nlohmann::json::parse_event_t::key && !keys.empty() && !keys.back().insert(parsed.get<std::string>()).second &&
             duplicate.empty())
      duplicate = parsed.get<std::string>();
    return true;
  };
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text, check_keys, true, false);
  } catch (const nlohmann::json::exception& e) {
    throw ScenarioError(what + ": not JSON (" + bounded_message(e.what()) + ")");
  }
  if (!duplicate.empty()) throw ScenarioError(what + ": duplicate key '" + bounded_message(duplicate, 80) + "'");
  return j;
}

std::string benchmark_nonfinite_as_null(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  bool in_string = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      out += c;
      if (c == '\\' && i + 1 < text.size()) out += text[++i];
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') {
      in_string = true;
      out += c;
      continue;
    }
    // Google Benchmark writes a non-finite counter as NaN, Infinity, -NaN or -Infinity.
    bool replaced = false;
    for (const char* word : {"-Infinity", "Infinity", "-NaN", "NaN"}) {
      const size_t n = std::char_traits<char>::length(word);
      if (text.compare(i, n, word) == 0) {
        out += "null";
        i += n - 1;
        replaced = true;
        break;
      }
    }
    if (!replaced) out += c;
  }
  return out;
}

nlohmann::json parse_benchmark_json(const std::string& text, const std::string& source) {
  const nlohmann::json j = parse_strict_json(benchmark_nonfinite_as_null(text), "benchmark file " + source);
  if (!j.is_object() || !j.contains("benchmarks") || !j["benchmarks"].is_array())
    throw ScenarioError("benchmark file " + source + ": no 'benchmarks' array (Google Benchmark JSON expected)");
  return j;
}

}  // namespace report_detail

std::string benchmark_table_markdown(const std::string& text, const std::string& source) {
  const nlohmann::json j = report_detail::parse_benchmark_json(text, source);
  std::ostringstream os;
  os << "### Benchmarks (`" << source << "`)\n\n";
  if (j.contains("context") && j["context"].is_object()) {
    const auto& c = j["context"];
    auto str = [&](const char* k) { return c.contains(k) ? (c[k].is_string() ? c[k].get<std::string>() : c[k].dump()) : std::string("?"); };
    os << "Machine: " << str("host_name") << ", " << str("num_cpus") << " CPUs at " << str("mhz_per_cpu") << " MHz, run "
       << str("date") << " (Google Benchmark's own library build: " << str("library_build_type")
       << "; the code measured is this project's build).\n\n";
  }
  os << "| benchmark | median per QP [us] | p90 per QP [us] | time per iteration |\n|---|---|---|---|\n";
  for (const auto& b : j["benchmarks"]) {
    if (!b.is_object() || !b.contains("name")) continue;
    if (b.contains("error_occurred") && b["error_occurred"].is_boolean() && b["error_occurred"].get<bool>()) continue;
    os << "| " << b["name"].get<std::string>() << " | ";
    if (b.contains("median_us") && b["median_us"].is_number()) os << significant(b["median_us"].get<double>(), 4);
    os << " | ";
    if (b.contains("p90_us") && b["p90_us"].is_number()) os << significant(b["p90_us"].get<double>(), 4);
    os << " | ";
    if (b.contains("real_time") && b["real_time"].is_number())
      os << significant(b["real_time"].get<double>(), 4) << " " << (b.contains("time_unit") ? b["time_unit"].get<std::string>() : "");
    os << " |\n";
  }
  return os.str() + "\n";
}

ComparisonOutcome comparison_outcome(const ComparisonRow& w) {
  if (!w.built) return ComparisonOutcome::kNotBuilt;
  if (w.run.diverged_at >= 0) return ComparisonOutcome::kDiverged;
  if (w.run.fallen_at >= 0) return ComparisonOutcome::kFell;
  return is_balanced(w.run) ? ComparisonOutcome::kBalanced : ComparisonOutcome::kNotBalanced;
}

namespace {
// A text inside a gnuplot single-quoted string ('' is the quote itself).
std::string gnuplot_quoted(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out;
}

// The axes of a figure of one cell per run (the outcome figure, the value grids): formulations
// across at x = 0..F-1, plans down at y = P-1..0 (the first plan on top); the ranges, and the
// tics naming each one.
std::string run_grid_ranges(const std::vector<ComparisonReport>& reports) {
  const size_t P = reports.size();
  std::ostringstream gp;
  gp << "set xrange [-0.5:" << (P ? double(reports[0].rows.size()) - 0.5 : 0.5) << "]\nset yrange [-0.5:" << double(P) - 0.5 << "]\n";
  return gp.str();
}

std::string run_grid_tics(const std::vector<ComparisonReport>& reports) {
  const size_t P = reports.size();
  std::ostringstream gp;
  gp << "set xtics rotate by -40 font ',8' (";
  for (size_t f = 0; P && f < reports[0].rows.size(); ++f) gp << (f ? ", " : "") << "'" << gnuplot_quoted(reports[0].rows[f].label) << "' " << f;
  gp << ")\nset ytics font '," << (P > 40 ? 6 : 8) << "' (";
  for (size_t p = 0; p < P; ++p) gp << (p ? ", " : "") << "'" << gnuplot_quoted(reports[p].plan) << "' " << P - 1 - p;
  gp << ")\n";
  return gp.str();
}

// Its height: 14 points per plan and room for the labels.
double run_grid_height(size_t plans) { return std::max(1.0, (14.0 * double(plans) + 220.0) / 500.0); }

// The outcome figure (compare_outcome): one cell per run, plans down, formulations across.
void outcome_figure(const std::vector<ComparisonReport>& reports, ReportBuilder& rb) {
  struct Kind {
    const char* legend;
    const char* title;
    const char* colour;
  };
  static const Kind kinds[5] = {{"balanced", "balanced", "#1a9850"},
                                {"not balanced, no fall", "not balanced without a fall", "#fdae61"},
                                {"fell (the LIP: DCM error past its fall distance)", "fell", "#d73027"},
                                {"the simulation diverged", "diverged", "#762a83"},
                                {"not built (restriction empty)", "not built", "#bdbdbd"}};
  int count[5] = {0, 0, 0, 0, 0};
  std::ostringstream csv;
  csv << "formulation_index,plan_row,outcome,colour,plan,formulation\n";
  const size_t P = reports.size();
  for (size_t p = 0; p < P; ++p) {
    for (size_t f = 0; f < reports[p].rows.size(); ++f) {
      const int k = int(comparison_outcome(reports[p].rows[f]));
      ++count[k];
      // The first plan on top: row P - 1 - p.
      csv << f << "," << P - 1 - p << "," << k << "," << std::stoi(std::string(kinds[k].colour + 1), nullptr, 16) << ","
          << reports[p].plan << "," << reports[p].rows[f].formulation << "\n";
    }
  }
  rb.write("compare_outcome.csv", csv.str());
  std::ostringstream gp;
  const int total = count[0] + count[1] + count[2] + count[3] + count[4];
  gp << "set title 'Outcome of each run: " << count[0] << " of " << total << " balanced";
  for (int k = 1; k < 5; ++k)
    if (count[k] > 0) gp << ", " << count[k] << " " << kinds[k].title;
  gp << "'\nset termoption noenhanced\nset key outside right top\nunset grid\nset tics scale 0\n" << run_grid_ranges(reports) << run_grid_tics(reports)
     << "plot 'compare_outcome.csv' skip 1 using 1:2:(0.48):(0.48):4 with boxxyerror fs solid 1.0 noborder lc rgb variable notitle";
  for (int k = 0; k < 5; ++k) gp << ", NaN with boxes fs solid 1.0 lc rgb '" << kinds[k].colour << "' title '" << kinds[k].legend << "'";
  gp << "\n";
  rb.plot("compare_outcome", gp.str(), run_grid_height(P));
}

// Above this many plans a figure of one value per run is a grid like the outcome figure (plans
// down, formulations across, the value as colour), not clustered bars: with 25 plans of 11
// formulations the bars' borders hide their colours and the plan labels overlap.
constexpr size_t kMaxPlansAsBars = 8;

// The grid: NAME_cells.csv (one row per run, value NaN where not built, drawn grey) and NAME.gp.
// diverging: a colour scale symmetric about 0 (white), red below and blue above, to the largest
// |value| (a scale per side would paint a margin of 3e-7 m as deep as the largest one); otherwise
// white to blue from the smallest value to the largest.
void value_grid_figure(const std::vector<ComparisonReport>& reports, ReportBuilder& rb, const std::string& name, const std::string& title,
                       const std::string& label, bool diverging, double (*value)(const ComparisonRow&)) {
  const size_t P = reports.size();
  std::ostringstream csv;
  csv.precision(10);
  csv << "formulation_index,plan_row,value,plan,formulation\n";
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (size_t p = 0; p < P; ++p) {
    for (size_t f = 0; f < reports[p].rows.size(); ++f) {
      const ComparisonRow& w = reports[p].rows[f];
      const double v = w.built ? value(w) : std::nan("");
      if (std::isfinite(v)) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
      csv << f << "," << P - 1 - p << ",";
      if (std::isfinite(v)) csv << v;
      else csv << "NaN";
      csv << "," << reports[p].plan << "," << reports[p].rows[f].formulation << "\n";
    }
  }
  rb.write(name + "_cells.csv", csv.str());
  if (!(lo <= hi)) lo = hi = 0;  // no value: a scale still
  if (diverging) {
    hi = std::max(std::abs(lo), std::abs(hi));
    lo = -hi;
  }
  if (lo == hi) {  // every value 0, or one value
    lo -= 1e-3;
    hi += 1e-3;
  }
  std::ostringstream gp;
  gp.precision(10);
  gp << "set title '" << gnuplot_quoted(title) << "'\nset termoption noenhanced\nunset grid\nset tics scale 0\n" << run_grid_ranges(reports)
     << "set cbrange [" << lo << ":" << hi << "]\nset cblabel '" << gnuplot_quoted(label) << "'\nset palette defined (";
  if (diverging) gp << lo << " '#b2182b', 0 '#f7f7f7', " << hi << " '#2166ac'";
  else gp << lo << " '#f7fbff', " << hi << " '#08306b'";
  gp << ")\n" << run_grid_tics(reports) << "set key outside right top\n"
     << "plot '" << name << "_cells.csv' skip 1 using 1:2:(0.48):(0.48) with boxxyerror fs solid 1.0 noborder lc rgb '#bdbdbd' title 'not built', "
     // a NaN colour would paint the cell white over its grey: such a cell's y is made undefined
     << "'' skip 1 using 1:(column(3) == column(3) ? column(2) : NaN):(0.48):(0.48):3 with boxxyerror fs solid 1.0 noborder lc palette notitle\n";
  rb.plot(name, gp.str(), run_grid_height(P));
}
}  // namespace

void comparison_figures(const std::vector<ComparisonReport>& reports, ReportBuilder& rb) {
  outcome_figure(reports, rb);
  auto table = [&](auto value) {
    std::ostringstream os;
    os.precision(10);
    os << "index,plan";
    if (!reports.empty())
      for (const ComparisonRow& w : reports[0].rows) os << "," << w.formulation;
    os << "\n";
    for (size_t p = 0; p < reports.size(); ++p) {
      os << p << "," << reports[p].plan;
      for (const ComparisonRow& w : reports[p].rows) {
        os << ",";
        if (w.built) os << value(w);
        else os << "NaN";
      }
      os << "\n";
    }
    return os.str();
  };
  rb.write("compare_margin.csv", table([](const ComparisonRow& w) { return w.run.min_polygon_margin; }));
  rb.write("compare_width.csv", table([](const ComparisonRow& w) { return w.mean_width[1]; }));
  const std::string style =
      "set style data histograms\nset style histogram clustered gap 1\nset style fill solid 0.8 border -1\n"
      "set xtics rotate by -40 scale 0 font ',8'\nset key outside right top\nset xlabel 'plan'\n"
      "set termoption noenhanced\n";  // plan names keep their underscores
  auto bars = [&](const std::string& file) {
    std::string cmd = "plot ";
    if (reports.empty()) return cmd + "NaN notitle\n";
    // One colour per formulation (ColorBrewer's 12 "Paired" colours; gnuplot's own cycle has 8,
    // so with more formulations two would share a colour in the legend), a fill pattern beyond 12.
    static const char* const colours[12] = {"#a6cee3", "#1f78b4", "#b2df8a", "#33a02c", "#fb9a99", "#e31a1c",
                                            "#fdbf6f", "#ff7f00", "#cab2d6", "#6a3d9a", "#b5b500", "#b15928"};
    for (size_t i = 0; i < reports[0].rows.size(); ++i) {
      cmd += (i == 0 ? "'" + file + "' skip 1 using 3:xtic(2)" : std::string(", '' skip 1 using ") + std::to_string(3 + i)) +
             " lc rgb '" + colours[i % 12] + "'" + (i >= 12 ? " fs pattern " + std::to_string(1 + i / 12) : std::string()) +
             " title '" + reports[0].rows[i].label + "'";
    }
    return cmd + "\n";
  };
  const std::string margin_title = "Minimum signed distance of the true ZMP to the true support polygon (< 0: outside)";
  const std::string width_title = "Mean restricted lateral ZMP width over the horizon (conservatism)";
  if (reports.size() > kMaxPlansAsBars) {
    value_grid_figure(reports, rb, "compare_margin", margin_title + ", each run", "min polygon margin [m]", true,
                      [](const ComparisonRow& w) { return w.run.min_polygon_margin; });
    value_grid_figure(reports, rb, "compare_width", width_title + ", each run", "width [m]", false,
                      [](const ComparisonRow& w) { return w.mean_width[1]; });
    return;
  }
  rb.plot("compare_margin", "set title '" + margin_title + "'\n" + style + "set ylabel 'min polygon margin [m]'\n" + bars("compare_margin.csv"));
  rb.plot("compare_width", "set title '" + width_title + "'\n" + style + "set ylabel 'width [m]'\nset yrange [0:*]\n" + bars("compare_width.csv"));
}

CsvTable comparison_csv(const std::vector<ComparisonReport>& reports) {
  CsvTable t;
  t.header = {"plan_index", "formulation", "built", "balanced", "polygon_violations", "min_polygon_margin", "max_com_deviation",
              "max_dcm_error", "infeasible", "solve_median_us", "solve_p90_us", "mean_width_x", "mean_width_y", "feasible_area",
              "margin", "max_dcm_error_x", "max_dcm_error_y"};
  const bool robot = on_robot(reports);
  if (robot)
    t.header.insert(t.header.end(), {"fallen_at", "diverged_at", "landings", "planned_landings", "worst_landing", "worst_landing_yaw", "no_zmp_samples"});
  for (size_t p = 0; p < reports.size(); ++p) {
    for (const ComparisonRow& w : reports[p].rows) {
      const GaitSummary& m = w.run;
      t.rows.push_back({double(p), double(&w - reports[p].rows.data()), double(w.built), double(w.built && is_balanced(m)), double(m.polygon_violations),
                        m.min_polygon_margin, w.max_com_deviation, m.max_dcm_error,
                        double(m.infeasible_steps[0] + m.infeasible_steps[1]), m.solve_median_us, m.solve_p90_us,
                        w.mean_width[0], w.mean_width[1], w.feasible_area, w.margin, m.max_dcm_error_axis[0],
                        m.max_dcm_error_axis[1]});
      if (robot)
        t.rows.back().insert(t.rows.back().end(), {double(m.fallen_at), double(m.diverged_at), double(w.landings), double(w.planned_landings),
                                                   w.worst_landing, w.worst_landing_yaw, double(m.no_zmp_samples)});
    }
  }
  return t;
}

}  // namespace tubempc
