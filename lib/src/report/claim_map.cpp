#include "tubempc/report/claim_map.hpp"

#include "parallel.hpp"
#include "text_format.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "tubempc/common/errors.hpp"
#include "tubempc/experiment/push.hpp"
#include "tubempc/gait/balance.hpp"

namespace tubempc {

const char* to_string(ClaimClass c) {
  switch (c) {
    case ClaimClass::kBoth: return "both hold";
    case ClaimClass::kRestrictedOnly: return "only the restricted holds";
    case ClaimClass::kNominalOnly: return "only the nominal holds";
    case ClaimClass::kNeither: return "neither holds";
  }
  return "?";
}

namespace {

// One run: balanced, the minimum polygon margin; false `built` when the restriction is empty.
bool run_one(const GaitScenario& s, const FormulationRegistry& registry, double* margin, bool* built) {
  const JudgedRun r = judge_run(s, registry);
  *built = r.built;
  *margin = r.built ? r.summary.min_polygon_margin : -INFINITY;
  return r.balanced();
}

std::string num(double v) { return report_detail::significant(v, 3); }

}  // namespace

std::string ClaimParameter::label() const {
  if (name == "half_width") return "sole half-width [m]";
  if (name == "horizon") return "horizon N";
  if (name == "input_weight") return "LQR input weight R";
  if (name == "tracking_weight") return "ZMP tracking weight beta";
  if (name == "start") return "start (0: reference, 1: rest)";
  return name;
}

void ClaimParameter::apply(double v, GaitScenario* s) const {
  if (name == "half_width") {
    if (!(v > 0)) throw InvalidValueError("claim map half_width = " + format_double(v) + " must be positive");
    s->plan.sole.half_width = v;
  } else if (name == "horizon") {
    if (!(v >= 1 && v <= 5000 && v == std::floor(v))) throw InvalidValueError("claim map horizon = " + format_double(v) + " must be an integer in [1, 5000]");
    s->horizon = s->lqr.horizon = s->is_mpc.horizon = int(v);
  } else if (name == "input_weight") {
    if (!(v > 0)) throw InvalidValueError("claim map input_weight = " + format_double(v) + " must be positive");
    s->lqr.input_weight = v;
  } else if (name == "tracking_weight") {
    if (!(v >= 0)) throw InvalidValueError("claim map tracking_weight = " + format_double(v) + " must be >= 0");
    s->is_mpc.zmp_tracking_weight = v;
  } else if (name == "start") {
    if (v != 0.0 && v != 1.0) throw InvalidValueError("claim map start = " + format_double(v) + " must be 0 (reference) or 1 (rest)");
    s->start_at_rest = v == 1.0;
  } else {
    throw InvalidValueError("claim map parameter '" + name + "' is not one of half_width, horizon, input_weight, tracking_weight, start");
  }
}

ClaimMap claim_map(const GaitScenario& base, const std::string& direction, const std::string& generator,
                   const std::vector<double>& wbar, const ClaimParameter& parameter, int threads,
                   const FormulationRegistry& registry) {
  const bool omega = direction == "omega+" || direction == "omega-";
  if (!omega) {
    push_direction(direction, "claim_map: direction (or omega+, omega-)");
    push_generator(generator, "claim_map: generator");
  }
  if (wbar.empty() || parameter.values.empty()) throw InvalidValueError("claim_map: empty wbar or " + parameter.name + " list");
  {
    GaitScenario probe = base;
    for (double v : parameter.values) parameter.apply(v, &probe);  // refused before any run
  }
  ClaimMap map;
  map.direction = direction;
  map.generator = generator;
  map.wbar = wbar;
  map.parameter = parameter;
  for (const Formulation& f : registry.all())
    if (f.restricted && !f.nominal.empty()) map.pairs.push_back({f.key, f.nominal});
  for (const auto& [r, n] : map.pairs)
    for (double h : parameter.values)
      for (double w : wbar) {
        ClaimCell c;
        c.restricted = r;
        c.nominal = n;
        c.wbar = w;
        c.value = h;
        map.cells.push_back(c);
      }
  const std::exception_ptr error = report_detail::parallel_for(
      map.cells.size(), report_detail::worker_threads(threads, map.cells.size()),
      [&](size_t i) {
        ClaimCell& c = map.cells[i];
        GaitScenario s = base;
        if (omega) {
          // The plant's omega* = omega (1 +- e), the tube from the omega bound for e (DESIGN §5).
          s.plant_omega_scale = direction == "omega+" ? 1 + c.wbar : 1 - c.wbar;
          for (auto& a : s.axis) a = GaitAxisDisturbance{};
          s.tube_omega_error = c.wbar;
        } else {
          s = with_push(base, direction, generator, c.wbar, 1);
        }
        parameter.apply(c.value, &s);
        s.formulation = c.restricted;
        c.restricted_balanced = run_one(s, registry, &c.restricted_min_margin, &c.restricted_built);
        s.formulation = c.nominal;
        bool built = false;
        c.nominal_balanced = run_one(s, registry, &c.nominal_min_margin, &built);
        c.cls = c.restricted_balanced ? (c.nominal_balanced ? ClaimClass::kBoth : ClaimClass::kRestrictedOnly)
                                      : (c.nominal_balanced ? ClaimClass::kNominalOnly : ClaimClass::kNeither);
      },
      [](size_t) {});
  if (error) std::rethrow_exception(error);
  return map;
}

CsvTable ClaimMap::to_csv(const FormulationRegistry& registry) const {
  CsvTable t;
  t.header = {"restricted", "nominal", "wbar", parameter.name, "restricted_built", "restricted_balanced", "nominal_balanced",
              "class", "nominal_min_margin", "restricted_min_margin", "pair", "wbar_index", parameter.name + "_index"};
  for (size_t i = 0; i < cells.size(); ++i) {
    const ClaimCell& c = cells[i];
    const size_t per = wbar.size() * parameter.values.size();
    t.rows.push_back({double(registry.index_of(c.restricted)), double(registry.index_of(c.nominal)), c.wbar, c.value,
                      double(c.restricted_built), double(c.restricted_balanced), double(c.nominal_balanced), double(int(c.cls)),
                      std::isfinite(c.nominal_min_margin) ? c.nominal_min_margin : -1.0,
                      std::isfinite(c.restricted_min_margin) ? c.restricted_min_margin : -1.0, double(i / per),
                      double(i % wbar.size()), double((i % per) / wbar.size())});
  }
  return t;
}

std::string ClaimMap::summary(const FormulationRegistry& registry) const {
  std::ostringstream os;
  for (const auto& [r, n] : pairs) {
    int count[4] = {0, 0, 0, 0}, empty = 0, total = 0;
    double wlo = INFINITY, whi = -INFINITY, hlo = INFINITY, hhi = -INFINITY;
    int only_r_nominal_outside = 0;
    for (const ClaimCell& c : cells) {
      if (c.restricted != r) continue;
      ++total;
      ++count[int(c.cls)];
      if (!c.restricted_built) ++empty;
      if (c.cls == ClaimClass::kRestrictedOnly) {
        wlo = std::min(wlo, c.wbar);
        whi = std::max(whi, c.wbar);
        hlo = std::min(hlo, c.value);
        hhi = std::max(hhi, c.value);
        if (c.nominal_min_margin < -1e-9) ++only_r_nominal_outside;
      }
    }
    os << "- **" << registry.at(r).label << " vs " << registry.at(n).label << "** (" << direction << ", " << generator << "): ";
    if (count[1] == 0) {
      os << "the claim holds in no cell of " << total << " (both hold in " << count[0] << ", only the nominal in " << count[2]
         << ", neither in " << count[3] << "; the restriction is empty in " << empty << ").";
    } else {
      os << "the claim holds (only the restricted balances) in " << count[1] << " of " << total << " cells, for amplitudes "
         << num(wlo) << "–" << num(whi) << " and " << parameter.label() << " " << num(hlo) << "–" << num(hhi) << "; in " << only_r_nominal_outside
         << " of them the nominal's ZMP left the polygon. Both hold in " << count[0] << ", only the nominal in " << count[2]
         << ", neither in " << count[3] << " (the restriction empty in " << empty << ").";
    }
    os << "\n";
  }
  // A compensated restricted formulation beside the same controller without the observer, cell by cell.
  for (const auto& [r, n] : pairs) {
    const Formulation& f = registry.at(r);
    if (!f.compensated) continue;
    const std::string& u = f.uncompensated;
    int gained = 0, lost = 0, both = 0, total = 0;
    double wlo = INFINITY, whi = -INFINITY;
    for (const ClaimCell& c : cells) {
      if (c.restricted != r) continue;
      for (const ClaimCell& d : cells) {
        if (d.restricted != u || d.wbar != c.wbar || d.value != c.value) continue;
        ++total;
        both += c.restricted_balanced && d.restricted_balanced;
        lost += !c.restricted_balanced && d.restricted_balanced;
        if (c.restricted_balanced && !d.restricted_balanced) {
          ++gained;
          wlo = std::min(wlo, c.wbar);
          whi = std::max(whi, c.wbar);
        }
      }
    }
    if (total == 0) continue;
    os << "- **" << f.label << " vs " << registry.at(u).label << "** (the observer's gain, " << direction << ", " << generator
       << "): the compensated one balances where the uncompensated does not in " << gained << " of " << total << " cells";
    if (gained > 0) os << " (amplitudes " << num(wlo) << "–" << num(whi) << ")";
    os << ", the reverse in " << lost << ", both in " << both << ".\n";
  }
  return os.str();
}

std::string ClaimMap::gnuplot(const std::string& csv, const std::string& title, const FormulationRegistry& registry) const {
  std::ostringstream gp;
  const int panels = int(pairs.size());
  gp << "set multiplot layout " << (panels + 1) / 2 << ",2 title \"" << title
     << "\\nlight blue: both hold, green: only the restricted, orange: only the nominal, red: neither\" noenhanced\n"
     << "set datafile separator ','\nset cbrange [-0.5:3.5]\nunset colorbox\n"
     << kClaimClassPalette
     << "set xlabel '" << (direction == "omega+" || direction == "omega-" ? "relative omega error e" : "wbar") << "'\nset ylabel '" << parameter.label() << "'\nset key off\n"
     << "set xrange [-0.5:" << wbar.size() - 0.5 << "]\nset yrange [-0.5:" << parameter.values.size() - 0.5 << "]\n";
  gp << "set xtics (";
  for (size_t i = 0; i < wbar.size(); ++i) gp << (i ? ", " : "") << "'" << num(wbar[i]) << "' " << i;
  gp << ")\nset ytics (";
  for (size_t i = 0; i < parameter.values.size(); ++i) gp << (i ? ", " : "") << "'" << num(parameter.values[i]) << "' " << i;
  gp << ")\n";
  for (int p = 0; p < panels; ++p) {
    gp << "set title '" << registry.at(pairs[size_t(p)].first).label << " vs " << registry.at(pairs[size_t(p)].second).label
       << "' noenhanced\n"
       << "plot '" << csv << "' skip 1 using ($11 == " << p << " ? $12 : 1/0):13:(0.5):(0.5):8 with boxxyerror fs solid 1.0 noborder lc palette\n";
  }
  gp << "unset multiplot\n";
  return gp.str();
}

}  // namespace tubempc
