#ifndef VISIM_TESTS_E2E_UTIL_H_
#define VISIM_TESTS_E2E_UTIL_H_

// Helpers of the end-to-end tests: example scenes with overrides, runs into temporary folders,
// and strict readers of the files a run writes.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "nlohmann/json.hpp"
#include "sim/run.h"
#include "sim/scene.h"

namespace visim::e2e {

// The example scene `configs/<name>.json` as JSON (comments stripped), relative file names
// still relative to `configs/`.
absl::StatusOr<nlohmann::json> ExampleSceneJson(const std::string& name);

// The example scene with `patch` applied as a JSON merge patch (RFC 7386: objects merge, arrays
// and values replace, null removes a key), read as visim reads it.
absl::StatusOr<SceneParams> ExampleScene(const std::string& name,
                                         const nlohmann::json& patch = nlohmann::json::object());

// Runs `scene` into `dir` (replacing it).
absl::StatusOr<RunSummary> RunInto(const SceneParams& scene, const std::string& dir,
                                   bool camera_lookahead = true,
                                   int output_threads = RunOptions::kAutoOutputThreads);

// Every regular file below `dir`, by path relative to `dir`, with its bytes.
std::map<std::string, std::string> ReadFolder(const std::string& dir);

// A CSV file as visim writes them: one header line starting with '#' (or the golden's plain
// header), then rows of equal width whose first field is an integer (ns stamp, id, row index)
// and whose other fields are numbers. Parsing is strict: every field must be consumed whole.
struct CsvTable {
  std::vector<std::string> header;
  std::vector<int64_t> first;               // the first column, exactly
  std::vector<std::vector<double>> values;  // the other columns
  size_t rows() const { return first.size(); }
};
absl::StatusOr<CsvTable> ReadCsv(const std::string& path);

// A TUM pose file: '#' comment lines, then `t x y z qx qy qz qw` separated by spaces, t in
// seconds with up to nine decimals (read exactly into ns).
struct TumPose {
  int64_t t_ns = 0;
  double values[7] = {};  // x y z qx qy qz qw
};
absl::StatusOr<std::vector<TumPose>> ReadTum(const std::string& path);

// Strict number parsing (whole string).
absl::StatusOr<double> ParseDouble(const std::string& text);
absl::StatusOr<int64_t> ParseInt(const std::string& text);

}  // namespace visim::e2e

#endif  // VISIM_TESTS_E2E_UTIL_H_
