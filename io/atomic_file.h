#ifndef VISIM_IO_ATOMIC_FILE_H_
#define VISIM_IO_ATOMIC_FILE_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "base/input_file.h"

namespace visim {

// Writes `content` to `path` through a temporary file in the same directory and a rename, so a
// reader (or a crash) never sees a half-written file and an older file survives a failure.
absl::Status WriteFileAtomically(const std::string& path, absl::string_view content);

// Creates `path` and its parents if missing; FailedPrecondition if it exists but is no folder or
// cannot be written to.
absl::Status EnsureWritableDirectory(const std::string& path);

// What a folder holds, for a message that refuses to write into it: "1 entry: a" or "5 entries,
// e.g. a, b, c" (three of the names, sorted), leaving out an entry named `skip`; empty when the
// folder is missing or holds nothing else.
std::string DescribeFolderEntries(const std::string& dir, absl::string_view skip = "");

// What a file or folder holds: its regular files and links, counted (a link not followed: a
// Monte Carlo run's links lead outside its folder), with the regular files' bytes, and the first
// link whose file is gone. A file alone is one file; anything missing, none.
struct TreeContents {
  int64_t files = 0;
  int64_t bytes = 0;
  std::string broken_link;  // its path, or empty
};
TreeContents ContentsOf(const std::string& path);

// The bytes free to an unprivileged writer on the disk `path` is or would be on (its nearest
// existing folder), or -1 if that cannot be found out.
double FreeBytesAt(std::string path);

// FailedPrecondition naming the input and `out_dir` when `out_dir` is or holds one of `inputs` (or
// a file one of them names): writing an output there replaces the folder, which would delete the
// files the run reads and leave its resolved config naming them. Paths are compared as given and
// with their links followed, so a link to the folder, a linked input and an input in a subfolder
// are all caught.
absl::Status CheckOutputHoldsNoInput(const std::string& out_dir,
                                     const std::vector<InputFileRef>& inputs);

// An output folder written as a whole: files go into a staging folder beside the target, and
// Commit() swaps it into place. If the run fails (or Commit is never called) the staging folder
// is removed and whatever was at the target before is untouched.
class StagedDirectory {
 public:
  // The file every visim output folder holds at its top level.
  static constexpr char kOutputMarker[] = "summary.json";
  // Checks that the parent of `target` is writable and creates the staging folder. An existing
  // target is replaced only if it is empty or an earlier output of the same tool (it holds
  // `marker` at its top level: kOutputMarker for a simulation), unless `overwrite`:
  // FailedPrecondition saying what is there otherwise, so `--out=$HOME/data` cannot wipe a
  // folder of data.
  static absl::StatusOr<StagedDirectory> Create(const std::string& target, bool overwrite = false,
                                                const char* marker = kOutputMarker);

  StagedDirectory(StagedDirectory&& other) noexcept;
  StagedDirectory& operator=(StagedDirectory&&) = delete;
  ~StagedDirectory();

  // Where to write: the staging folder.
  const std::string& path() const { return staging_; }
  const std::string& target() const { return target_; }

  // Replaces the target by the staging folder (the old target is removed only after the new
  // one is in place).
  absl::Status Commit();

 private:
  StagedDirectory(std::string target, std::string staging)
      : target_(std::move(target)), staging_(std::move(staging)) {}
  std::string target_;
  std::string staging_;
  bool committed_ = false;
};

}  // namespace visim

#endif  // VISIM_IO_ATOMIC_FILE_H_
