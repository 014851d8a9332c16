#ifndef VISIM_BASE_INPUT_FILE_H_
#define VISIM_BASE_INPUT_FILE_H_

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace visim {

// Checks that `path` names a readable regular file, so every reader gives the same clear error:
// NotFound "PATH: cannot open file" when it is missing or unreadable, InvalidArgument
// "PATH: is a directory" for a folder (an ifstream opens a folder and then fails to read it).
absl::Status CheckInputFile(const std::string& path);

// The whole content of an input file, after CheckInputFile.
absl::StatusOr<std::string> ReadWholeFile(const std::string& path);

}  // namespace visim

#endif  // VISIM_BASE_INPUT_FILE_H_
