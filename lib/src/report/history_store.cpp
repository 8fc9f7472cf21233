#include "tubempc/report/history_store.hpp"

#include <unistd.h>

#include <algorithm>
#include <map>

#include "tubempc/common/errors.hpp"
#include "tubempc/io/files.hpp"
#include "tubempc/io/text_limits.hpp"

namespace tubempc {

namespace fs = std::filesystem;

fs::path append_history_record(const fs::path& dir, const HistoryRecord& r) {
  check_history_date(r.date, "date");
  check_history_commit(r.commit, "commit");
  const fs::path target = dir / r.file_name();
  std::error_code ec;
  std::string tmp_name = ".";  // appended piecewise: GCC 12's -Wrestrict misfires on "." + name + ...
  tmp_name += r.file_name();
  tmp_name += ".tmp";
  tmp_name += std::to_string(::getpid());
  const fs::path tmp = dir / tmp_name;
  write_file_atomic(tmp, to_json(r));  // creates dir
  // link(2) fails on an existing name: two runs racing for one name cannot overwrite each other.
  fs::create_hard_link(tmp, target, ec);
  std::error_code ignored;
  fs::remove(tmp, ignored);
  if (ec == std::errc::file_exists)
    throw InvalidValueError("history: " + target.string() + " already records the run '" + r.run_id() +
                            "' (a record is never rewritten)");
  if (ec) throw IoError("history: cannot write " + target.string() + ": " + ec.message());
  return target;
}

std::vector<HistoryRecord> read_history(const fs::path& dir, std::uintmax_t max_bytes) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputFileError(dir.string() + ": not a history folder (no such folder)");
  std::vector<fs::path> files;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.empty() || name[0] == '.' || e.path().extension() != ".json") continue;  // temporaries, other files
    files.push_back(e.path());
  }
  if (ec) throw InputFileError(dir.string() + ": cannot list (" + ec.message() + ")");
  std::sort(files.begin(), files.end());
  std::vector<HistoryRecord> out;
  std::map<std::string, std::string> claimed;  // run id -> file
  for (const fs::path& f : files) {
    HistoryRecord r = read_history_record(read_file(f, max_bytes), f.string());
    const auto [it, fresh] = claimed.emplace(r.run_id(), f.string());
    if (!fresh)
      throw ScenarioError("history record " + f.string() + ": claims the same run as " + it->second + " ('" + r.run_id() + "')");
    if (f.filename().string() != r.file_name())
      throw ScenarioError("history record " + f.string() + ": named for another run (its content is the run '" + r.run_id() +
                          "', whose file is " + r.file_name() + ")");
    out.push_back(std::move(r));
  }
  std::stable_sort(out.begin(), out.end(), [](const HistoryRecord& a, const HistoryRecord& b) {
    return a.date != b.date ? a.date < b.date : int(a.kind) < int(b.kind);
  });
  return out;
}

}  // namespace tubempc
