// The history folder (reports/history/ by default): one record file per run, append-only.
//   append: the record is written to a temporary sibling and hard-linked to its name
//           (record.file_name()); link(2) refuses an existing name, so a run never rewrites
//           an older record and a reader never sees half a record;
//   read:   every *.json directly in the folder, each read strictly (read_history_record), the
//           file's name checked against the run it claims, no two files claiming one run;
//           sorted by date, then kind.
#pragma once

#include <filesystem>
#include <vector>

#include "tubempc/report/history_record.hpp"

namespace tubempc {

// Appends `r` to `dir` (created if missing) and returns the new file's path. Throws
// InvalidValueError when a record of the same run exists (naming it), IoError when it cannot
// be written.
std::filesystem::path append_history_record(const std::filesystem::path& dir, const HistoryRecord& r);

// All records of `dir`. ScenarioError naming the file for a record that does not read, a file
// named for another run, or two files claiming the same run; InputFileError for a missing
// folder. `max_bytes` caps each file.
std::vector<HistoryRecord> read_history(const std::filesystem::path& dir, std::uintmax_t max_bytes);

}  // namespace tubempc
