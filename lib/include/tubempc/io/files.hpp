// Output that loses nothing: every file is written to a temporary sibling and renamed into
// place, so a crash or a bad input never leaves a half-written result.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "tubempc/common/errors.hpp"

namespace tubempc {

// An input file that cannot be read, is not a regular file or is larger than the limit: bad
// input (the CLI exits 2), unlike IoError (an output that could not be written, exit 1).
class InputFileError : public Error {
 public:
  using Error::Error;
};

// Writes `content` to path atomically (temporary file + rename); the temporary is removed on
// every failure path. Throws IoError.
void write_file_atomic(const std::filesystem::path& path, const std::string& content);

// Default cap on the size of an input file (scenario, plan, QP, log): 16 MiB (yaml-cpp needs
// about 40 bytes of memory per byte of YAML; a dense N = 400 QP file is about 10 MB).
inline constexpr std::uintmax_t kDefaultMaxInputBytes = 16u << 20;
// Reads a regular file of at most max_bytes. Throws InputFileError naming the path (missing,
// not a regular file such as /dev/zero or a folder, or larger than max_bytes).
std::string read_file(const std::filesystem::path& path, std::uintmax_t max_bytes = kDefaultMaxInputBytes);

// The outputs of one command as a unit (all or nothing). Files are written into a hidden
// staging folder beside `target` (".NAME.staging-PID"); commit() carries over the files of an
// existing target that this command does not write (hard links), then swaps the staging folder
// into place with one rename (renameat2 RENAME_EXCHANGE) and removes the old folder. A reader
// sees the old set of files or the new one, never a mixture. The destructor removes the
// staging folder when commit() was not reached (exceptions, bad input); staging folders of
// processes that no longer exist (a killed run) are removed by the next OutputDirectory on
// the same target.
class OutputDirectory {
 public:
  // Checks the target before any work: `what` (e.g. "-o") names the option in errors.
  // Throws InvalidValueError for an empty path or an existing non-folder, IoError when the
  // staging folder cannot be created.
  OutputDirectory(std::filesystem::path target, std::string what = "-o");
  ~OutputDirectory();
  OutputDirectory(const OutputDirectory&) = delete;
  OutputDirectory& operator=(const OutputDirectory&) = delete;

  const std::filesystem::path& target() const { return target_; }
  // Where the files go until commit() (external programs may write here too).
  const std::filesystem::path& staging() const { return staging_; }
  // Writes staging()/name (name: a plain file name). Throws IoError on a failed write
  // (e.g. a full disk), flushed and synced so that the error shows here.
  void write(const std::string& name, const std::string& content);
  void commit();

 private:
  std::filesystem::path target_, staging_;
  bool committed_ = false;
};

// The check every output folder gets before any work (OutputDirectory, sweep -o, merge -o, the
// Python module): not empty, not a filesystem root, not the working directory or a folder that
// holds it (-o ., -o .., -o /). InvalidValueError naming `what` and the path.
void check_output_folder(const std::filesystem::path& target, const std::string& what);
// True when `inner` is `outer` or lies inside it (both absolute and normal).
bool path_is_within(const std::filesystem::path& inner, const std::filesystem::path& outer);
// Two output targets of one command must be apart (run -o D --dump-qp D): InvalidValueError
// naming the second option otherwise.
void check_distinct_outputs(const std::filesystem::path& a, const std::string& what_a, const std::filesystem::path& b,
                            const std::string& what_b);
// An output file checked before any work (fit -o, simulate-log -o): not a folder, not one of the
// input files, in a writable folder. InvalidValueError naming `what`.
void check_output_file(const std::filesystem::path& path, const std::string& what,
                       const std::vector<std::filesystem::path>& inputs);

// Doubles printed so that they read back exactly (%.17g); inf/nan as "inf", "-inf", "nan".
std::string format_double(double v);

// A CSV table: header and rows of numbers.
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::string to_string() const;
};

}  // namespace tubempc
