#include "base/input_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "absl/strings/str_cat.h"

namespace visim {

absl::Status CheckInputFile(const std::string& path) {
  struct stat info;
  if (::stat(path.c_str(), &info) != 0 || ::access(path.c_str(), R_OK) != 0) {
    // A dangling link (e.g. a Monte Carlo run's link into its batch's shared/ folder) says
    // where it points, which is the file the user has to bring back.
    char target[4096];
    const ssize_t n = ::readlink(path.c_str(), target, sizeof(target) - 1);
    if (n > 0) {
      return absl::NotFoundError(absl::StrCat(path, ": cannot open file: it links to ",
                                              std::string(target, n), ", which is missing"));
    }
    return absl::NotFoundError(absl::StrCat(path, ": cannot open file"));
  }
  if (S_ISDIR(info.st_mode)) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": is a directory, not a file"));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::string> ReadWholeFile(const std::string& path) {
  const absl::Status readable = CheckInputFile(path);
  if (!readable.ok()) return readable;
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat(path, ": cannot open file"));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return absl::DataLossError(absl::StrCat(path, ": read failed"));
  return text.str();
}

}  // namespace visim
