#include "tubempc/report/history_page.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "text_format.hpp"
#include "tubempc/common/errors.hpp"
#include "tubempc/io/files.hpp"

namespace tubempc {

namespace {

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&#39;"; break;
      default: o += c;
    }
  }
  return o;
}

// A regular expression matching `s` literally, anchored (for ctest -R).
std::string anchored_literal(const std::string& s) {
  std::string o = "^";
  for (char c : s) {
    if (std::string(".[]{}()\\*+?|^$").find(c) != std::string::npos) o += '\\';
    o += c;
  }
  return o + "$";
}

std::string short_commit(const std::string& c) { return c.substr(0, 7); }

using report_detail::significant;

// "2026-12-24 02:03 f86f8ff": several runs a day are told apart.
std::string run_label(const HistoryRecord& r) { return r.date.substr(0, 10) + " " + r.date.substr(11, 5) + " " + short_commit(r.commit); }

// A time in ns as "4.699 ms".
std::string time_text(double ns);

// Time in a unit that suits `max_ns`.
std::pair<double, std::string> time_unit(double max_ns) {
  if (max_ns < 1e3) return {1.0, "ns"};
  if (max_ns < 1e6) return {1e3, "\u00b5s"};
  if (max_ns < 1e9) return {1e6, "ms"};
  return {1e9, "s"};
}

std::string time_text(double ns) {
  const auto [scale, unit] = time_unit(ns);
  return significant(ns / scale) + " " + unit;
}

double nice_step(double range, int ticks) {
  const double raw = range / std::max(1, ticks);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}

// The trend of one benchmark: x = the bench run, median (circles, joined within one machine),
// spread (min..max, a vertical bar), machine changes (dashed lines), flagged changes (red: slower,
// green: faster).
std::string trend_svg(const HistoryBenchSeries& s, const HistoryAnalysis& a) {
  const double W = 760, H = 320, L = 90, R = 20, T = 46, B = 70;
  const size_t runs = a.bench_runs.size();
  double lo = INFINITY, hi = -INFINITY;
  for (const HistoryBenchPoint& p : s.points) {
    lo = std::min(lo, p.min);
    hi = std::max(hi, p.max);
  }
  const auto [scale, unit] = time_unit(hi);
  lo /= scale;
  hi /= scale;
  double pad = 0.08 * (hi - lo);
  if (!(pad > 0)) pad = std::max(1e-9, 0.05 * std::abs(hi));
  lo = std::max(0.0, lo - pad);
  hi += pad;
  const double step = nice_step(hi - lo, 5);
  lo = std::floor(lo / step) * step;
  hi = std::ceil(hi / step) * step;
  auto X = [&](size_t run) { return runs <= 1 ? L + 0.5 * (W - L - R) : L + 20 + double(run) * (W - L - R - 40) / double(runs - 1); };
  auto Y = [&](double v) { return T + (H - T - B) * (1.0 - (v - lo) / (hi - lo)); };
  const HistoryBenchPoint& last = s.points.back();
  std::string verdict = "no significant change at the latest run";
  if (last.flagged())
    verdict = std::string(last.change.regression ? "SLOWER" : "faster") + " at the latest run: " + report_detail::signed_percent(last.change.change) +
              " (U-test p = " + significant(last.change.test.p, 3) + ")";
  else if (!last.compared)
    verdict = "the latest run has no earlier run on its machine";
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W << " " << H
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"" << W / 2 << "\" y=\"18\" text-anchor=\"middle\" font-size=\"13\" font-weight=\"bold\">" << escape(s.id.size() > 90 ? s.id.substr(0, 87) + "..." : s.id)
    << "</text>\n<text x=\"" << W / 2 << "\" y=\"35\" text-anchor=\"middle\" fill=\"" << (last.flagged() && last.change.regression ? "#c0392b" : "#333")
    << "\">" << escape(verdict) << "</text>\n";
  // Axes, grid, ticks.
  o << "<g stroke=\"#ddd\">\n";
  for (double v = lo; v <= hi + 0.5 * step; v += step) o << "<line x1=\"" << L << "\" x2=\"" << W - R << "\" y1=\"" << Y(v) << "\" y2=\"" << Y(v) << "\"/>\n";
  o << "</g>\n<g text-anchor=\"end\">\n";
  for (double v = lo; v <= hi + 0.5 * step; v += step) o << "<text x=\"" << L - 6 << "\" y=\"" << Y(v) + 4 << "\">" << significant(v, 4) << "</text>\n";
  o << "</g>\n<line x1=\"" << L << "\" x2=\"" << L << "\" y1=\"" << T << "\" y2=\"" << H - B << "\" stroke=\"black\"/>\n<line x1=\"" << L
    << "\" x2=\"" << W - R << "\" y1=\"" << H - B << "\" y2=\"" << H - B << "\" stroke=\"black\"/>\n";
  o << "<text transform=\"translate(16," << (T + H - B) / 2 << ") rotate(-90)\" text-anchor=\"middle\">wall time per iteration [" << unit
    << "]</text>\n<text x=\"" << (L + W - R) / 2 << "\" y=\"" << H - 8 << "\" text-anchor=\"middle\">bench run (date, commit); bar: min..max of the repetitions, circle: median</text>\n";
  // Run labels (every run when few, else thinned).
  const size_t every = std::max<size_t>(1, (runs + 7) / 8);
  for (size_t r = 0; r < runs; ++r) {
    if (r % every && r + 1 != runs) continue;
    o << "<text x=\"" << X(r) << "\" y=\"" << H - B + 16 << "\" text-anchor=\"middle\" font-size=\"10\">" << escape(a.bench_runs[r].date.substr(0, 10))
      << "</text><text x=\"" << X(r) << "\" y=\"" << H - B + 29 << "\" text-anchor=\"middle\" font-size=\"10\">" << short_commit(a.bench_runs[r].commit) << "</text>\n";
  }
  // Machine changes.
  for (size_t i = 1; i < s.points.size(); ++i) {
    if (!s.points[i].machine_changed) continue;
    const double x = 0.5 * (X(s.points[i - 1].run) + X(s.points[i].run));
    o << "<g class=\"machine-change\"><line x1=\"" << x << "\" x2=\"" << x << "\" y1=\"" << T << "\" y2=\"" << H - B
      << "\" stroke=\"#7f7f7f\" stroke-dasharray=\"5,4\"/><text x=\"" << x + 3 << "\" y=\"" << T + 12 << "\" fill=\"#555\" font-size=\"10\">machine changed</text></g>\n";
  }
  // The median line, one polyline per run of points on one machine.
  o << "<g fill=\"none\" stroke=\"#1f77b4\" stroke-width=\"1.5\">";
  for (size_t i = 0; i < s.points.size();) {
    size_t j = i + 1;
    while (j < s.points.size() && !s.points[j].machine_changed) ++j;
    o << "<polyline points=\"";
    for (size_t k = i; k < j; ++k) o << X(s.points[k].run) << "," << Y(s.points[k].median / scale) << " ";
    o << "\"/>";
    i = j;
  }
  o << "</g>\n";
  for (const HistoryBenchPoint& p : s.points) {
    const double x = X(p.run);
    const bool slow = p.flagged() && p.change.regression, fast = p.flagged() && !p.change.regression;
    const char* colour = slow ? "#d62728" : fast ? "#2ca02c" : "#1f77b4";
    o << "<line x1=\"" << x << "\" x2=\"" << x << "\" y1=\"" << Y(p.min / scale) << "\" y2=\"" << Y(p.max / scale) << "\" stroke=\"" << colour
      << "\" stroke-width=\"2\"/>\n<circle class=\"" << (slow ? "flag regression" : fast ? "flag improvement" : "point") << "\" cx=\"" << x
      << "\" cy=\"" << Y(p.median / scale) << "\" r=\"" << (p.flagged() ? 6 : 4) << "\" fill=\"" << colour << "\"><title>" << escape(run_label(a.bench_runs[p.run]))
      << ": median " << significant(p.median / scale) << " " << unit << ", " << p.repetitions << " repetitions";
    if (p.compared) o << "; " << report_detail::signed_percent(p.change.change) << " against " << short_commit(a.bench_runs[p.compared_with].commit) << ", p = " << significant(p.change.test.p, 3);
    o << "</title></circle>\n";
    if (p.flagged()) {
      const bool right_edge = x > W - R - 70;  // the label left of the point there, not clipped
      o << "<text x=\"" << (right_edge ? x - 9 : x + 9) << "\" y=\"" << Y(p.median / scale) - 8 << "\" text-anchor=\""
        << (right_edge ? "end" : "start") << "\" fill=\"" << colour << "\" font-size=\"11\">" << report_detail::signed_percent(p.change.change) << "</text>\n";
    }
  }
  o << "</svg>\n";
  return o.str();
}

}  // namespace

bool HistoryOptions::IsValid(std::string* why) const {
  BenchCompareOptions b;
  b.threshold = threshold;
  b.alpha = alpha;
  return b.IsValid(why);
}

std::string history_replay_command(const HistoryTest& t, long long seed) {
  const std::string s = "TUBEMPC_NIGHTLY_SEED=" + std::to_string(seed);
  if (t.kind == "case") return s + " ctest --preset nightly -R '" + anchored_literal(t.suite + ".nightly") + "'";
  if (t.suite == "junit_asan") return "ctest --preset debug-asan -R '" + anchored_literal(t.name) + "'";
  return s + " ctest --preset nightly -R '" + anchored_literal(t.name) + "'";
}

std::string HistoryAnalysis::status(size_t t, size_t n) const {
  std::string st;
  for (const HistoryTest& x : nights[n].tests) {
    if (x.id() != tests[t]) continue;
    if (x.status == "failed") return "failed";  // a name in both CTest runs: failed in either is failed
    st = x.status;
  }
  return st;
}

bool HistoryPaperSeries::ever_changed() const { return std::find(changed.begin(), changed.end(), true) != changed.end(); }

int HistoryAnalysis::flagged_benchmarks() const {
  int n = 0;
  for (const HistoryBenchSeries& s : benchmarks)
    for (const HistoryBenchPoint& p : s.points) n += p.flagged();
  return n;
}

int HistoryAnalysis::changed_paper_numbers() const {
  int n = 0;
  for (const HistoryPaperSeries& s : paper)
    for (bool c : s.changed) n += c;
  return n;
}

HistoryAnalysis analyse_history(std::vector<HistoryRecord> records, const HistoryOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InvalidValueError("history: " + why);
  HistoryAnalysis a;
  a.options = options;
  for (HistoryRecord& r : records) {
    (r.kind == HistoryRunKind::kVerify ? a.nights : r.kind == HistoryRunKind::kBench ? a.bench_runs : a.paper_runs).push_back(std::move(r));
  }
  auto by_date = [](const HistoryRecord& x, const HistoryRecord& y) { return x.date < y.date; };
  for (auto* v : {&a.nights, &a.bench_runs, &a.paper_runs}) std::stable_sort(v->begin(), v->end(), by_date);
  // The verdict timeline.
  std::set<std::string> ids;
  for (const HistoryRecord& n : a.nights)
    for (const HistoryTest& t : n.tests) ids.insert(t.id());
  a.tests.assign(ids.begin(), ids.end());
  for (size_t n = 0; n < a.nights.size(); ++n) {
    std::set<std::string> listed;
    for (const HistoryTest& t : a.nights[n].tests) {
      if (t.status != "failed" || !listed.insert(t.id()).second) continue;
      a.failures.push_back({t.id(), n, *a.nights[n].seed, history_replay_command(t, *a.nights[n].seed)});
    }
  }
  // Benchmark trends: each point against the latest earlier run on the same machine.
  BenchCompareOptions bo;
  bo.threshold = options.threshold;
  bo.alpha = options.alpha;
  std::map<std::string, size_t> series;
  std::vector<std::string> machine;
  for (const HistoryRecord& r : a.bench_runs) machine.push_back(r.machine_key());
  for (size_t r = 0; r < a.bench_runs.size(); ++r) {
    for (const HistoryBenchmark& b : a.bench_runs[r].benchmarks) {
      const auto [it, fresh] = series.emplace(b.id(), a.benchmarks.size());
      if (fresh) a.benchmarks.push_back({b.id(), {}});
      HistoryBenchSeries& s = a.benchmarks[it->second];
      HistoryBenchPoint p;
      p.run = r;
      p.median = sample_median(b.real_ns);
      p.min = *std::min_element(b.real_ns.begin(), b.real_ns.end());
      p.max = *std::max_element(b.real_ns.begin(), b.real_ns.end());
      p.repetitions = int(b.real_ns.size());
      p.machine_changed = !s.points.empty() && machine[s.points.back().run] != machine[r];
      for (size_t k = s.points.size(); k-- > 0;) {
        const size_t earlier = s.points[k].run;
        if (machine[earlier] != machine[r]) continue;
        const HistoryBenchmark* old = nullptr;
        for (const HistoryBenchmark& ob : a.bench_runs[earlier].benchmarks)
          if (ob.id() == b.id()) old = &ob;
        p.compared = true;
        p.compared_with = earlier;
        p.change = compare_benchmark_samples(b.id(), old->real_ns, old->cpu_ns, b.real_ns, b.cpu_ns, bo);
        break;
      }
      s.points.push_back(std::move(p));
    }
  }
  std::sort(a.benchmarks.begin(), a.benchmarks.end(), [](const HistoryBenchSeries& x, const HistoryBenchSeries& y) { return x.id < y.id; });
  // Paper numbers: any change from the previous reproduce run.
  std::vector<std::string> keys;
  for (const HistoryRecord& r : a.paper_runs)
    for (const auto& [k, v] : r.paper)
      if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
  for (const std::string& k : keys) {
    HistoryPaperSeries s;
    s.key = k;
    for (const HistoryRecord& r : a.paper_runs) {
      std::optional<double> v;
      for (const auto& [rk, rv] : r.paper)
        if (rk == k) v = rv;
      const bool changed = !s.values.empty() &&
                           (s.values.back().has_value() != v.has_value() ||
                            (v && !(*v == *s.values.back() || (std::isnan(*v) && std::isnan(*s.values.back())))));
      s.values.push_back(v);
      s.changed.push_back(changed);
    }
    a.paper.push_back(std::move(s));
  }
  for (size_t r = 0; r < a.paper_runs.size(); ++r)
    a.paper_machine_changed.push_back(r > 0 && a.paper_runs[r].machine_key() != a.paper_runs[r - 1].machine_key());
  return a;
}

std::string HistoryAnalysis::summary() const {
  std::ostringstream o;
  o << "# tubempc history: " << nights.size() << " verify run(s), " << bench_runs.size() << " bench run(s), " << paper_runs.size()
    << " reproduce run(s)\n\n";
  o << "## Failing nights: " << failures.size() << "\n\n";
  for (const HistoryFailure& f : failures)
    o << "- " << f.test << " failed on " << run_label(nights[f.night]) << ", seed " << f.seed << "; replay: `" << f.replay << "`\n";
  o << "\n## Benchmarks flagged (U-test p < " << significant(options.alpha) << " and median moved > " << significant(100 * options.threshold)
    << " %, same machine): " << flagged_benchmarks() << "\n\n";
  for (const HistoryBenchSeries& s : benchmarks)
    for (const HistoryBenchPoint& p : s.points)
      if (p.flagged())
        o << "- " << (p.change.regression ? "SLOWER" : "faster") << " " << s.id << ": " << report_detail::signed_percent(p.change.change) << " (median "
          << time_text(p.change.old_median) << " -> " << time_text(p.change.new_median) << ", p = " << significant(p.change.test.p, 3)
          << ") at " << run_label(bench_runs[p.run]) << " against " << run_label(bench_runs[p.compared_with]) << "\n";
  o << "\n## Paper numbers changed: " << changed_paper_numbers() << "\n\n";
  for (const HistoryPaperSeries& s : paper)
    for (size_t r = 0; r < s.values.size(); ++r)
      if (s.changed[r])
        o << "- " << s.key << ": " << (s.values[r - 1] ? format_double(*s.values[r - 1]) : "absent") << " -> "
          << (s.values[r] ? format_double(*s.values[r]) : "absent") << " at " << run_label(paper_runs[r]) << "\n";
  return o.str();
}

void write_history_page(const HistoryAnalysis& a, OutputDirectory& out) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>tubempc history</title>\n<style>\n"
       "body{font-family:sans-serif;margin:1.5em;max-width:110em}\n"
       "table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #ccc;padding:2px 6px;font-size:12px;text-align:left}\n"
       "td.failed{background:#d62728;color:white;font-weight:bold}td.passed{background:#c7e9c0}td.skipped{background:#eee}\n"
       "td.absent{background:#fff}th.machine-change,td.machine-change{border-left:3px dashed #7f7f7f}\n"
       "td.changed{background:#fdae6b;font-weight:bold}tr.regression td{background:#f8d0d0}tr.improvement td{background:#d0f0d0}\n"
       "li.flag{margin:0.2em 0}code{background:#f4f4f4;padding:1px 3px}\n"
       "figure.bench{display:inline-block;margin:0.3em}figure.bench img{width:570px;border:1px solid #ddd}\n"
       "figure.regression img{border:3px solid #d62728}figure.improvement img{border:3px solid #2ca02c}\n"
       "</style>\n</head>\n<body>\n";
  h << "<h1>tubempc: verification and benchmark history</h1>\n<p id=\"counts\">" << a.nights.size() << " verify run(s), " << a.bench_runs.size()
    << " bench run(s), " << a.paper_runs.size() << " reproduce run(s). A benchmark is flagged when the Mann-Whitney U test of its "
    << "repetitions gives p &lt; " << significant(a.options.alpha) << " and its median moved more than " << significant(100 * a.options.threshold)
    << " % against the latest earlier run on the same machine; a paper number when it changed at all.</p>\n";
  // Summary.
  h << "<section id=\"summary\">\n<h2>What changed</h2>\n<ul>\n";
  for (const HistoryFailure& f : a.failures)
    h << "<li class=\"flag failure\" data-test=\"" << escape(f.test) << "\" data-seed=\"" << f.seed << "\">failed: <b>" << escape(f.test) << "</b> on "
      << escape(run_label(a.nights[f.night])) << ", seed <b>" << f.seed << "</b>; replay: <code class=\"replay\">" << escape(f.replay) << "</code></li>\n";
  for (size_t i = 0; i < a.benchmarks.size(); ++i)
    for (const HistoryBenchPoint& p : a.benchmarks[i].points)
      if (p.flagged())
        h << "<li class=\"flag " << (p.change.regression ? "regression" : "improvement") << "\" data-benchmark=\"" << escape(a.benchmarks[i].id)
          << "\"><a href=\"#bench-" << i << "\">" << escape(a.benchmarks[i].id) << "</a> " << (p.change.regression ? "<b>slower</b> " : "faster ")
          << report_detail::signed_percent(p.change.change) << " (U-test p = " << significant(p.change.test.p, 3) << ") at " << escape(run_label(a.bench_runs[p.run]))
          << " against " << escape(run_label(a.bench_runs[p.compared_with])) << "</li>\n";
  for (const HistoryPaperSeries& s : a.paper)
    for (size_t r = 0; r < s.values.size(); ++r)
      if (s.changed[r])
        h << "<li class=\"flag paper-change\" data-key=\"" << escape(s.key) << "\">paper number <b>" << escape(s.key) << "</b>: "
          << (s.values[r - 1] ? significant(*s.values[r - 1], 10) : "absent") << " &rarr; " << (s.values[r] ? significant(*s.values[r], 10) : "absent")
          << " at " << escape(run_label(a.paper_runs[r])) << "</li>\n";
  if (a.failures.empty() && a.flagged_benchmarks() == 0 && a.changed_paper_numbers() == 0) h << "<li class=\"none\">nothing: no failure, no flagged benchmark, no changed number</li>\n";
  h << "</ul>\n</section>\n";
  // The verdict timeline.
  h << "<section id=\"verdicts\">\n<h2>Verdict timeline (tests &times; verify runs)</h2>\n";
  if (a.nights.empty()) h << "<p>No verify run recorded.</p>\n";
  else {
    h << "<table class=\"timeline\">\n<tr><th>test</th>";
    for (size_t n = 0; n < a.nights.size(); ++n) {
      const bool changed = n > 0 && a.nights[n].machine_key() != a.nights[n - 1].machine_key();
      h << "<th" << (changed ? " class=\"machine-change\" title=\"machine changed\"" : "") << ">" << escape(a.nights[n].date.substr(0, 10)) << "<br>"
        << short_commit(a.nights[n].commit) << "<br>seed " << *a.nights[n].seed << "</th>";
    }
    h << "</tr>\n";
    for (size_t t = 0; t < a.tests.size(); ++t) {
      h << "<tr><td>" << escape(a.tests[t]) << "</td>";
      for (size_t n = 0; n < a.nights.size(); ++n) {
        const std::string st = a.status(t, n);
        if (st == "failed")
          h << "<td class=\"failed\" data-seed=\"" << *a.nights[n].seed << "\">failed<br>seed " << *a.nights[n].seed << "</td>";
        else
          h << "<td class=\"" << (st.empty() ? "absent" : st) << "\">" << (st.empty() ? "&ndash;" : st) << "</td>";
      }
      h << "</tr>\n";
    }
    h << "</table>\n";
  }
  h << "</section>\n";
  // Benchmarks.
  h << "<section id=\"benchmarks\">\n<h2>Benchmark trends (wall time, median and spread of the repetitions)</h2>\n";
  if (a.benchmarks.empty()) h << "<p>No bench run recorded.</p>\n";
  else {
    h << "<table class=\"bench-table\">\n<tr><th>benchmark</th><th>latest run</th><th>repetitions</th><th>median</th><th>change</th><th>U-test p</th><th>verdict</th></tr>\n";
    for (size_t i = 0; i < a.benchmarks.size(); ++i) {
      const HistoryBenchPoint& p = a.benchmarks[i].points.back();
      const char* cls = p.flagged() ? (p.change.regression ? "regression" : "improvement") : "steady";
      h << "<tr class=\"" << cls << "\"><td><a href=\"#bench-" << i << "\">" << escape(a.benchmarks[i].id) << "</a></td><td>" << escape(run_label(a.bench_runs[p.run]))
        << "</td><td>" << p.repetitions << "</td><td>" << time_text(p.median) << "</td><td>" << (p.compared ? report_detail::signed_percent(p.change.change) : "&ndash;") << "</td><td>"
        << (p.compared ? significant(p.change.test.p, 3) : "&ndash;") << "</td><td>"
        << (p.flagged() ? (p.change.regression ? "slower" : "faster") : p.compared ? "no change" : (p.machine_changed ? "machine changed" : "first run")) << "</td></tr>\n";
    }
    h << "</table>\n";
    for (size_t i = 0; i < a.benchmarks.size(); ++i) {
      const std::string svg = "bench_" + std::to_string(i) + ".svg";
      out.write(svg, trend_svg(a.benchmarks[i], a));
      bool slow = false, fast = false;
      for (const HistoryBenchPoint& p : a.benchmarks[i].points) {
        slow = slow || (p.flagged() && p.change.regression);
        fast = fast || (p.flagged() && !p.change.regression);
      }
      h << "<figure class=\"bench" << (slow ? " regression" : fast ? " improvement" : "") << "\" id=\"bench-" << i << "\"><img src=\"" << svg
        << "\" alt=\"trend of " << escape(a.benchmarks[i].id) << "\" loading=\"lazy\"></figure>\n";
    }
  }
  h << "</section>\n";
  // Paper numbers.
  h << "<section id=\"paper\">\n<h2>Paper numbers (tubempc reproduce) over commits</h2>\n";
  if (!a.paper.empty()) {
    int moved = 0;
    for (const HistoryPaperSeries& s : a.paper) moved += s.ever_changed();
    h << "<p>" << moved << " of " << a.paper.size() << " numbers changed at least once (listed first, the changes marked).</p>\n";
  }
  if (a.paper.empty()) h << "<p>No reproduce run recorded.</p>\n";
  else {
    h << "<table class=\"paper\">\n<tr><th>number</th>";
    for (size_t r = 0; r < a.paper_runs.size(); ++r)
      h << "<th" << (a.paper_machine_changed[r] ? " class=\"machine-change\" title=\"machine changed\"" : "") << ">" << escape(run_label(a.paper_runs[r])) << "</th>";
    h << "</tr>\n";
    // The numbers that changed first, then the others, each in key order.
    std::vector<const HistoryPaperSeries*> rows;
    for (int pass = 0; pass < 2; ++pass)
      for (const HistoryPaperSeries& s : a.paper)
        if (s.ever_changed() == (pass == 0)) rows.push_back(&s);
    for (const HistoryPaperSeries* sp : rows) {
      const HistoryPaperSeries& s = *sp;
      h << "<tr><td>" << escape(s.key) << "</td>";
      for (size_t r = 0; r < s.values.size(); ++r) {
        std::string cls = s.changed[r] ? "changed" : "";
        if (a.paper_machine_changed[r]) cls += cls.empty() ? "machine-change" : " machine-change";
        h << "<td" << (cls.empty() ? "" : " class=\"" + cls + "\"") << ">" << (s.values[r] ? significant(*s.values[r], 10) : "&ndash;") << "</td>";
      }
      h << "</tr>\n";
    }
    h << "</table>\n";
  }
  h << "</section>\n";
  // The machines.
  h << "<section id=\"machines\">\n<h2>Machines</h2>\n<ul>\n";
  std::vector<std::string> seen;
  for (const auto* v : {&a.nights, &a.bench_runs, &a.paper_runs})
    for (const HistoryRecord& r : *v)
      if (std::find(seen.begin(), seen.end(), r.machine_key()) == seen.end()) {
        seen.push_back(r.machine_key());
        h << "<li>machine " << seen.size() << " (first: " << escape(run_label(r)) << "): " << escape(r.machine_key()) << "</li>\n";
      }
  h << "</ul>\n</section>\n</body>\n</html>\n";
  out.write("index.html", h.str());
  out.write("summary.md", a.summary());
}

}  // namespace tubempc
