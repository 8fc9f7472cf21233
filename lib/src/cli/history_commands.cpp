// The tubempc subcommands bench-compare, history and history-record: speed and nights side by side (commands.hpp).
#include "commands.hpp"

#include <filesystem>
#include <iostream>

#include "tubempc/common/errors.hpp"
#include "tubempc/io/files.hpp"
#include "tubempc/report/bench_compare.hpp"
#include "tubempc/report/history_page.hpp"
#include "tubempc/report/history_store.hpp"

namespace tubempc::cli {

namespace fs = std::filesystem;

int execute(const BenchCompareCommand& c) {
  BenchCompareOptions o;
  o.threshold = c.threshold;
  o.alpha = c.alpha;
  o.any_machine = c.any_machine;
  const BenchComparison r = compare_benchmarks(read_file(c.old_file, c.limits.max_input_mb * kMiB), c.old_file,
                                               read_file(c.new_file, c.limits.max_input_mb * kMiB), c.new_file, o);
  std::cout << r.to_markdown();
  return r.regressions() > 0 ? 1 : 0;
}

int execute(const HistoryCommand& c) {
  HistoryOptions o;
  o.threshold = c.threshold;
  o.alpha = c.alpha;
  std::string why;
  if (!o.IsValid(&why)) throw InvalidValueError("history: " + why);
  // The page may live inside the history folder (reports/history/example/page: the reader takes
  // only the folder's own *.json), never be it or hold it (the page's swap would move the records).
  const fs::path dir = fs::absolute(c.dir).lexically_normal(), page = fs::absolute(c.out_dir).lexically_normal();
  if (path_is_within(dir, page))
    throw InvalidValueError("-o: '" + page.string() + "' is or holds the history folder DIR '" + dir.string() +
                            "' (a subfolder of DIR is fine)");
  OutputDirectory out(c.out_dir, "-o");
  const HistoryAnalysis a = analyse_history(read_history(c.dir, c.limits.max_input_mb * kMiB), o);
  write_history_page(a, out);
  out.commit();
  std::cout << a.summary() << "\nwrote " << (out.target() / "index.html").string() << " and " << a.benchmarks.size()
            << " benchmark figure(s)\n";
  return 0;
}

int execute(const HistoryRecordCommand& c) {
  const HistoryRunKind kind = c.kind == "verify" ? HistoryRunKind::kVerify
                              : c.kind == "bench" ? HistoryRunKind::kBench
                                                  : HistoryRunKind::kReproduce;
  const std::uintmax_t cap = c.limits.max_input_mb * kMiB;
  std::vector<std::pair<std::string, std::string>> inputs;
  for (const std::string& f : c.inputs) inputs.emplace_back(read_file(f, cap), f);
  const HistoryRecord r = make_history_record(kind, inputs, read_file(c.machine, cap), c.machine, c.commit, c.date);
  std::cout << "wrote " << append_history_record(c.dir, r).string() << "\n";
  return 0;
}

}  // namespace tubempc::cli
