#include "io/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "absl/strings/str_cat.h"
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

absl::StatusOr<StagedDirectory> StagedDirectory::Create(const std::string& target) {
  std::string clean = target;
  while (clean.size() > 1 && clean.back() == '/') clean.pop_back();
  if (clean.empty()) return absl::InvalidArgumentError("output folder name is empty");
  std::error_code ec;
  if (std::filesystem::exists(clean, ec) && !std::filesystem::is_directory(clean, ec)) {
    return absl::FailedPreconditionError(
        absl::StrCat(clean, ": exists and is not a folder; not replacing it"));
  }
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
