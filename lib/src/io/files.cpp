#include "tubempc/io/files.hpp"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "tubempc/common/errors.hpp"

namespace tubempc {

namespace fs = std::filesystem;

namespace {

// Writes all of `content` to a new file and syncs it, so that a full disk shows as an error here
// rather than at a later close. Removes the file on failure.
void write_new_file(const fs::path& path, const std::string& content) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError("cannot write " + path.string() + ": " + std::strerror(errno));
  const char* p = content.data();
  size_t left = content.size();
  int err = 0;
  while (left > 0) {
    const ssize_t w = ::write(fd, p, left);
    if (w < 0) {
      if (errno == EINTR) continue;
      err = errno;
      break;
    }
    p += w;
    left -= size_t(w);
  }
  if (err == 0 && ::fsync(fd) != 0 && errno != EINVAL) err = errno;
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err != 0) {
    std::error_code ec;
    fs::remove(path, ec);
    throw IoError("write failed for " + path.string() + ": " + std::strerror(err));
  }
}

const std::string kStagingTag = ".staging-";

bool process_alive(long pid) { return pid > 0 && (::kill(pid_t(pid), 0) == 0 || errno == EPERM); }

// Hard-links (or copies) every entry of `from` that `to` does not have.
void carry_over(const fs::path& from, const fs::path& to) {
  for (const fs::directory_entry& e : fs::directory_iterator(from)) {
    const fs::path dst = to / e.path().filename();
    std::error_code ec;
    // A link (even one in a loop) is carried over as a link, never followed.
    const bool link = e.is_symlink(ec);
    if (!link && e.is_directory(ec)) {
      if (!fs::exists(dst)) fs::create_directory(dst);
      if (fs::is_directory(dst)) carry_over(e.path(), dst);
      continue;
    }
    if (fs::exists(fs::symlink_status(dst))) continue;  // this command writes it anew
    if (link) {
      fs::copy_symlink(e.path(), dst);
      continue;
    }
    fs::create_hard_link(e.path(), dst, ec);
    if (ec) fs::copy_file(e.path(), dst);
  }
}

}  // namespace

void write_file_atomic(const fs::path& path, const std::string& content) {
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw IoError("cannot create directory " + dir.string() + ": " + ec.message());
  const fs::path tmp = dir / ("." + path.filename().string() + ".tmp" + std::to_string(::getpid()));
  write_new_file(tmp, content);
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw IoError("cannot rename " + tmp.string() + " to " + path.string() + ": " + ec.message());
  }
}

std::string read_file(const fs::path& path, std::uintmax_t max_bytes) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw InputFileError(path.string() + ": cannot read (no such file)");
  if (!fs::is_regular_file(st)) throw InputFileError(path.string() + ": not a regular file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw InputFileError(path.string() + ": cannot read (" + ec.message() + ")");
  if (size > max_bytes) {
    throw InputFileError(path.string() + ": " + std::to_string(size) + " bytes, above the input limit of " +
                         std::to_string(max_bytes) + " bytes");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputFileError(path.string() + ": cannot read (permission denied?)");
  std::string text(size_t(size), '\0');
  in.read(text.data(), std::streamsize(size));
  if (std::uintmax_t(in.gcount()) != size) throw InputFileError(path.string() + ": cannot read (changed while reading)");
  return text;
}

bool path_is_within(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
    if (o->empty()) continue;  // a trailing separator
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

void check_distinct_outputs(const fs::path& a, const std::string& what_a, const fs::path& b, const std::string& what_b) {
  std::error_code ea, eb;
  const fs::path ra = fs::weakly_canonical(fs::absolute(a), ea), rb = fs::weakly_canonical(fs::absolute(b), eb);
  if (ea || eb) return;
  if (path_is_within(ra, rb) || path_is_within(rb, ra)) {
    throw InvalidValueError(what_b + ": '" + b.string() + "' and " + what_a + " '" + a.string() +
                            "' are the same folder or one holds the other");
  }
}

void check_output_file(const fs::path& path, const std::string& what, const std::vector<fs::path>& inputs) {
  if (path.empty()) throw InvalidValueError(what + ": empty file name");
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (fs::exists(st) && !fs::is_regular_file(st)) throw InvalidValueError(what + ": '" + path.string() + "' exists and is not a file");
  for (const fs::path& in : inputs) {
    std::error_code e2;
    if (fs::exists(st) && fs::exists(in, e2) && fs::equivalent(path, in, e2)) {
      throw InvalidValueError(what + ": '" + path.string() + "' is the input file " + in.string() + " (it would be overwritten)");
    }
  }
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  const fs::file_status ds = fs::status(dir, ec);
  if (fs::exists(ds) && !fs::is_directory(ds)) throw InvalidValueError(what + ": '" + dir.string() + "' is not a folder");
  if (fs::exists(ds) && ::access(dir.c_str(), W_OK) != 0) throw InvalidValueError(what + ": cannot write into " + dir.string());
}

void check_output_folder(const fs::path& target, const std::string& what) {
  if (target.empty()) throw InvalidValueError(what + ": empty output folder");
  std::error_code ec;
  const fs::path resolved = fs::weakly_canonical(fs::absolute(target), ec);
  if (ec) return;  // a path that cannot be resolved fails where it is created, naming it
  if (resolved == resolved.root_path()) throw InvalidValueError(what + ": '" + target.string() + "' is a filesystem root");
  std::error_code cec;
  const fs::path cwd = fs::weakly_canonical(fs::current_path(cec), cec);
  if (!cec && path_is_within(cwd, resolved)) {
    throw InvalidValueError(what + ": '" + target.string() + "' contains the working directory " + cwd.string() +
                            ": name a folder of its own");
  }
}

OutputDirectory::OutputDirectory(fs::path target, std::string what) : target_(std::move(target)) {
  if (target_.empty()) throw InvalidValueError(what + ": empty output folder");
  std::error_code ec;
  const fs::file_status st = fs::status(target_, ec);
  if (fs::exists(st) && !fs::is_directory(st)) {
    throw InvalidValueError(what + ": '" + target_.string() + "' exists and is not a folder");
  }
  // Normalise "out/" and "out/." to "out" so the staging folder is a sibling.
  target_ = target_.lexically_normal();
  if (!target_.has_filename()) target_ = target_.parent_path();
  if (target_.empty() || target_.filename() == "." || target_.filename() == "..") {
    target_ = fs::absolute(target_).lexically_normal();
    if (!target_.has_filename()) target_ = target_.parent_path();
  }
  // The swap replaces the whole target: never a filesystem root or a folder holding the caller's
  // working directory (-o ., -o .., -o /).
  check_output_folder(target_, what);
  const fs::path parent = target_.has_parent_path() ? target_.parent_path() : fs::path(".");
  fs::create_directories(parent, ec);
  if (ec) throw IoError(what + ": cannot create " + parent.string() + ": " + ec.message());
  const std::string prefix = "." + target_.filename().string() + kStagingTag;
  for (const fs::directory_entry& e : fs::directory_iterator(parent, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    char* end = nullptr;
    const long pid = std::strtol(name.c_str() + prefix.size(), &end, 10);
    if (end && *end == '\0' && !process_alive(pid)) fs::remove_all(e.path(), ec);
  }
  staging_ = parent / (prefix + std::to_string(::getpid()));
  fs::remove_all(staging_, ec);
  if (!fs::create_directory(staging_, ec) || ec) {
    throw IoError(what + ": cannot create " + staging_.string() + ": " + (ec ? ec.message() : "exists"));
  }
}

OutputDirectory::~OutputDirectory() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void OutputDirectory::write(const std::string& name, const std::string& content) {
  if (name.empty() || name.find('/') != std::string::npos) throw InvalidValueError("OutputDirectory::write: bad file name '" + name + "'");
  write_new_file(staging_ / name, content);
}

void OutputDirectory::commit() {
  if (committed_) return;
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(target_))) {
    fs::rename(staging_, target_, ec);
    if (ec) throw IoError("cannot move " + staging_.string() + " to " + target_.string() + ": " + ec.message());
    committed_ = true;
    return;
  }
  try {
    carry_over(target_, staging_);
  } catch (const fs::filesystem_error& e) {
    throw IoError("cannot keep the other files of " + target_.string() + ": " + e.what());
  }
  if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) != 0) {
    // A file system without RENAME_EXCHANGE: two renames (the target is briefly absent).
    const fs::path old = staging_.string() + ".old";
    fs::rename(target_, old, ec);
    if (ec) throw IoError("cannot replace " + target_.string() + ": " + ec.message());
    fs::rename(staging_, target_, ec);
    if (ec) {
      std::error_code back;
      fs::rename(old, target_, back);
      throw IoError("cannot replace " + target_.string() + ": " + ec.message());
    }
    committed_ = true;
    fs::remove_all(old, ec);
    return;
  }
  committed_ = true;
  fs::remove_all(staging_, ec);  // now the previous content
}

std::string format_double(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string CsvTable::to_string() const {
  std::ostringstream os;
  for (size_t i = 0; i < header.size(); ++i) os << (i ? "," : "") << header[i];
  os << "\n";
  for (const auto& r : rows) {
    for (size_t i = 0; i < r.size(); ++i) os << (i ? "," : "") << format_double(r[i]);
    os << "\n";
  }
  return os.str();
}

}  // namespace tubempc
