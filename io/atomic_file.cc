#include "io/atomic_file.h"

#include <signal.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "base/echo.h"
#include "base/status_macros.h"

namespace visim {

absl::Status WriteFileAtomically(const std::string& path, absl::string_view content) {
  const std::string temp = absl::StrCat(path, ".tmp-", getpid());
  std::FILE* f = std::fopen(temp.c_str(), "wb");
  if (f == nullptr) {
    return absl::FailedPreconditionError(
        absl::StrCat(path, ": cannot write: ", std::strerror(errno)));
  }
  const bool written = std::fwrite(content.data(), 1, content.size(), f) == content.size();
  const bool closed = std::fclose(f) == 0;
  if (!written || !closed) {
    std::remove(temp.c_str());
    return absl::DataLossError(absl::StrCat(path, ": write failed: ", std::strerror(errno)));
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const int error = errno;
    std::remove(temp.c_str());
    return absl::FailedPreconditionError(
        absl::StrCat(path, ": cannot rename into place: ", std::strerror(error)));
  }
  return absl::OkStatus();
}

absl::Status EnsureWritableDirectory(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec || !std::filesystem::is_directory(path)) {
    return absl::FailedPreconditionError(
        absl::StrCat(path, ": cannot create output folder", ec ? ": " + ec.message() : ""));
  }
  if (access(path.c_str(), W_OK) != 0) {
    return absl::FailedPreconditionError(absl::StrCat(path, ": output folder is not writable"));
  }
  return absl::OkStatus();
}

namespace {

// OK when `dir` is missing, empty or holds the output marker; else what is there.
absl::Status CheckReplaceable(const std::string& dir, const char* marker) {
  std::error_code ec;
  if (std::filesystem::exists(std::filesystem::path(dir) / marker, ec)) return absl::OkStatus();
  const std::string held = DescribeFolderEntries(dir);
  if (held.empty()) return absl::OkStatus();
  const bool simulation = std::strcmp(marker, StagedDirectory::kOutputMarker) == 0;
  return absl::FailedPreconditionError(
      absl::StrCat(dir, ": exists and is not ", simulation ? "a visim output" : "an earlier result",
                   " (no ", marker, "; it holds ", held,
                   "); not replacing it: choose another --out, or pass --overwrite to replace it"));
}

// Removes `target`.partial-PID (and .old-PID) folders left by processes that no longer exist
// (killed with SIGKILL, or a power cut): they can hold gigabytes. A live PID's folder is kept,
// since another run may be writing it.
void SweepStaleStagingFolders(const std::string& target) {
  std::error_code ec;
  const std::filesystem::path target_path = std::filesystem::absolute(target, ec);
  const std::string base = target_path.filename().string();
  std::vector<std::filesystem::path> stale_partial, stale_old;
  for (const auto& entry : std::filesystem::directory_iterator(target_path.parent_path(), ec)) {
    const std::string name = entry.path().filename().string();
    for (const std::string suffix : {".partial-", ".old-"}) {
      const std::string prefix = base + suffix;
      if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
      const std::string pid_text = name.substr(prefix.size());
      if (pid_text.find_first_not_of("0123456789") != std::string::npos) continue;
      const long pid = std::strtol(pid_text.c_str(), nullptr, 10);
      if (pid <= 0 || (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH)) continue;
      (suffix == ".old-" ? stale_old : stale_partial).push_back(entry.path());
    }
  }
  std::error_code ignored;
  for (const std::filesystem::path& partial : stale_partial) {
    std::filesystem::remove_all(partial, ignored);
  }
  // A process killed between Commit()'s two renames left the previous output aside and nothing
  // in its place: that output (the latest, if several were left) is put back, not removed.
  std::sort(stale_old.begin(), stale_old.end(),
            [](const std::filesystem::path& a, const std::filesystem::path& b) {
              std::error_code e;
              return std::filesystem::last_write_time(a, e) >
                     std::filesystem::last_write_time(b, e);
            });
  for (const std::filesystem::path& old : stale_old) {
    if (!std::filesystem::exists(target_path, ignored)) {
      std::filesystem::rename(old, target_path, ignored);
      if (!ignored) continue;
    }
    std::filesystem::remove_all(old, ignored);
  }
}

// Where `path` leads when it is a symbolic link (to a folder, or to a name that does not exist
// yet), followed to the end of a chain of them; else `path`.
std::string FollowLinks(const std::string& path) {
  std::error_code ec;
  std::filesystem::path p = std::filesystem::absolute(path, ec);
  for (int hops = 0; hops < 40 && std::filesystem::is_symlink(p, ec); ++hops) {
    const std::filesystem::path to = std::filesystem::read_symlink(p, ec);
    if (ec) break;
    p = to.is_absolute() ? to : p.parent_path() / to;
  }
  const std::filesystem::path resolved = std::filesystem::weakly_canonical(p, ec);
  return ec ? path : resolved.string();
}

// Whether `folder` is `dir` or lies inside it (both absolute and canonical).
bool IsInside(const std::filesystem::path& folder, const std::filesystem::path& dir) {
  const std::filesystem::path relative = folder.lexically_relative(dir);
  return !relative.empty() && *relative.begin() != "..";
}

// Whether the process's working folder, or the user's under `bazel run` (which starts the tool
// in its runfiles and names the user's folder in BUILD_WORKING_DIRECTORY), is `dir` or lies
// inside it.
bool HoldsWorkingFolder(const std::string& dir) {
  std::error_code ec;
  const std::filesystem::path target =
      std::filesystem::weakly_canonical(std::filesystem::absolute(dir, ec), ec);
  if (ec) return false;
  const std::filesystem::path cwd = std::filesystem::current_path(ec);
  if (!ec && IsInside(cwd, target)) return true;
  const char* user_folder = std::getenv("BUILD_WORKING_DIRECTORY");
  if (user_folder == nullptr || *user_folder == '\0') return false;
  const std::filesystem::path user = std::filesystem::weakly_canonical(user_folder, ec);
  return !ec && IsInside(user, target);
}

// `path` made absolute and normal, without following links and without a trailing '/'.
std::filesystem::path AbsoluteNormal(const std::string& path) {
  std::error_code ec;
  std::filesystem::path p = std::filesystem::absolute(path, ec).lexically_normal();
  if (p.has_parent_path() && p.filename().empty()) p = p.parent_path();
  return p;
}

// Whether replacing a folder at one of `folders` would take `file` with it: the path as given
// leads through it (a link to the file, or a link on the way to it, is deleted with the folder),
// or so does the file's own place (its folder's links followed) or, its last link followed too,
// the file it leads to.
bool AnyHolds(const std::vector<std::filesystem::path>& folders, const std::string& file) {
  std::error_code ec;
  const std::filesystem::path given = AbsoluteNormal(file);
  std::vector<std::filesystem::path> places = {given};
  const std::filesystem::path parent = std::filesystem::weakly_canonical(given.parent_path(), ec);
  if (!ec) places.push_back(parent / given.filename());
  const std::filesystem::path target = std::filesystem::weakly_canonical(given, ec);
  if (!ec) places.push_back(target);
  for (const std::filesystem::path& folder : folders) {
    for (const std::filesystem::path& place : places) {
      if (IsInside(place, folder)) return true;
    }
  }
  return false;
}

}  // namespace

double FreeBytesAt(std::string path) {
  for (;;) {
    struct statvfs disk;
    if (statvfs(path.c_str(), &disk) == 0) {
      return static_cast<double>(disk.f_bavail) * static_cast<double>(disk.f_frsize);
    }
    const size_t slash = path.find_last_of('/');
    if (slash == std::string::npos || path == "/") return -1;
    path = slash == 0 ? "/" : path.substr(0, slash);
  }
}

TreeContents ContentsOf(const std::string& path) {
  namespace fs = std::filesystem;
  TreeContents contents;
  const auto count = [&contents](const fs::path& entry) {
    std::error_code ec;
    const fs::file_status status = fs::symlink_status(entry, ec);
    if (fs::is_symlink(status)) {
      ++contents.files;
      if (!fs::exists(entry, ec) && contents.broken_link.empty()) {
        contents.broken_link = entry.string();
      }
    } else if (fs::is_regular_file(status)) {
      ++contents.files;
      contents.bytes += static_cast<int64_t>(fs::file_size(entry, ec));
    }
  };
  std::error_code ec;
  if (!fs::is_directory(fs::symlink_status(path, ec))) {
    count(path);
    return contents;
  }
  for (fs::recursive_directory_iterator it(path, ec), end; !ec && it != end; it.increment(ec)) {
    count(it->path());
  }
  return contents;
}

std::string DescribeFolderEntries(const std::string& dir, absl::string_view skip) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return "";
  std::vector<std::string> names;
  size_t count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    std::string name = entry.path().filename().string();
    if (name == skip) continue;
    if (names.size() < 3) names.push_back(std::move(name));
    ++count;
  }
  if (count == 0) return "";
  std::sort(names.begin(), names.end());
  return absl::StrCat(count, count == 1 ? " entry: " : " entries, e.g. ",
                      EchoValue(absl::StrJoin(names, ", ")));
}

absl::Status CheckOutputHoldsNoInput(const std::string& out_dir,
                                     const std::vector<InputFileRef>& inputs) {
  if (out_dir.empty()) return absl::OkStatus();
  // The folder as named and, a link followed, the one written through it (StagedDirectory).
  const std::filesystem::path named = AbsoluteNormal(out_dir);
  const std::vector<std::filesystem::path> folders = {named, FollowLinks(named.string())};
  for (const InputFileRef& input : inputs) {
    std::vector<std::pair<std::string, std::string>> files = {{input.file, input.given_as}};
    if (input.companions != nullptr) {
      for (std::string& companion : input.companions(input.file)) {
        files.emplace_back(std::move(companion), absl::StrCat("named by ", input.given_as));
      }
    }
    for (const auto& [file, given_as] : files) {
      if (!AnyHolds(folders, file)) continue;
      return absl::FailedPreconditionError(
          absl::StrCat(out_dir, ": is or holds ", file, ", which this run reads (", given_as,
                       "); an output folder must not hold its inputs (writing the output "
                       "replaces what the folder holds, with --overwrite too): choose another "
                       "--out, or move the input out of it"));
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<StagedDirectory> StagedDirectory::Create(const std::string& target, bool overwrite,
                                                        const char* marker) {
  std::string clean = target;
  while (clean.size() > 1 && clean.back() == '/') clean.pop_back();
  if (clean.empty()) return absl::InvalidArgumentError("output folder name is empty");
  std::error_code ec;
  // A link (to an output kept on another disk, say) is written through: the folder it leads to
  // is replaced, beside itself, and the link stays.
  if (std::filesystem::is_symlink(clean, ec)) clean = FollowLinks(clean);
  if (HoldsWorkingFolder(clean)) {
    return absl::FailedPreconditionError(
        absl::StrCat(clean,
                     ": is the folder this tool runs in, or holds it; not replacing it: "
                     "choose another --out"));
  }
  SweepStaleStagingFolders(clean);
  if (std::filesystem::exists(clean, ec) && !std::filesystem::is_directory(clean, ec)) {
    return absl::FailedPreconditionError(
        absl::StrCat(clean, ": exists and is not a folder; not replacing it"));
  }
  if (!overwrite) VISIM_RETURN_IF_ERROR(CheckReplaceable(clean, marker));
  const std::filesystem::path parent = std::filesystem::absolute(clean, ec).parent_path();
  VISIM_RETURN_IF_ERROR(EnsureWritableDirectory(parent.string()));
  const std::string staging = absl::StrCat(clean, ".partial-", getpid());
  std::filesystem::remove_all(staging, ec);
  if (!std::filesystem::create_directory(staging, ec)) {
    return absl::FailedPreconditionError(
        absl::StrCat(staging, ": cannot create staging folder: ", ec.message()));
  }
  return StagedDirectory(clean, staging);
}

StagedDirectory::StagedDirectory(StagedDirectory&& other) noexcept
    : target_(std::move(other.target_)),
      staging_(std::move(other.staging_)),
      committed_(other.committed_) {
  other.committed_ = true;  // the moved-from object owns nothing
}

StagedDirectory::~StagedDirectory() {
  if (committed_) return;
  std::error_code ec;
  std::filesystem::remove_all(staging_, ec);
}

absl::Status StagedDirectory::Commit() {
  std::error_code ec;
  const std::string old = absl::StrCat(target_, ".old-", getpid());
  const bool had_target = std::filesystem::exists(target_, ec);
  if (had_target) {
    std::filesystem::remove_all(old, ec);
    std::filesystem::rename(target_, old, ec);
    if (ec) {
      return absl::FailedPreconditionError(
          absl::StrCat(target_, ": cannot move the previous output aside: ", ec.message()));
    }
  }
  std::filesystem::rename(staging_, target_, ec);
  if (ec) {
    if (had_target) std::filesystem::rename(old, target_, ec);  // put the old one back
    return absl::FailedPreconditionError(
        absl::StrCat(target_, ": cannot move the new output into place"));
  }
  committed_ = true;
  if (had_target) std::filesystem::remove_all(old, ec);
  return absl::OkStatus();
}

}  // namespace visim
