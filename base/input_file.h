#ifndef VISIM_BASE_INPUT_FILE_H_
#define VISIM_BASE_INPUT_FILE_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace visim {

// Checks that `path` names a readable regular file, so every reader gives the same clear error:
// NotFound "PATH: cannot open file" when it is missing or unreadable, InvalidArgument
// "PATH: is a directory" for a folder (an ifstream opens a folder and then fails to read it).
absl::Status CheckInputFile(const std::string& path);

// A file a run reads, with where it was given, so that an output folder that would replace it is
// refused by name (CheckOutputHoldsNoInput in io/atomic_file.h).
struct InputFileRef {
  std::string given_as;  // the JSON path of its field ("trajectory.file") or a flag ("--config")
  std::string file;      // as read (an input path of a scene: absolute)
  // The files the reader also reads because this one names them (an OBJ's material libraries and
  // textures), found when they are needed; null when it names none.
  std::vector<std::string> (*companions)(const std::string& file) = nullptr;
};

// The whole content of an input file, after CheckInputFile.
absl::StatusOr<std::string> ReadWholeFile(const std::string& path);

}  // namespace visim

#endif  // VISIM_BASE_INPUT_FILE_H_
