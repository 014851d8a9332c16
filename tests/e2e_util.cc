#include "tests/e2e_util.h"

#include <charconv>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "base/json_file.h"

namespace visim::e2e {
namespace {

constexpr char kConfigDir[] = "configs";

std::string ReadAll(const std::string& path, bool* ok) {
  std::ifstream in(path, std::ios::binary);
  *ok = static_cast<bool>(in);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

absl::StatusOr<nlohmann::json> ExampleSceneJson(const std::string& name) {
  return ReadJsonFile(absl::StrCat(kConfigDir, "/", name, ".json"));
}

absl::StatusOr<SceneParams> ExampleScene(const std::string& name, const nlohmann::json& patch) {
  absl::StatusOr<nlohmann::json> scene = ExampleSceneJson(name);
  if (!scene.ok()) return scene.status();
  scene->merge_patch(patch);
  return ReadScene(*scene, absl::StrCat(kConfigDir, "/", name, ".json"), kConfigDir);
}

absl::StatusOr<RunSummary> RunInto(const SceneParams& scene, const std::string& dir,
                                   bool camera_lookahead, int output_threads) {
  RunOptions options;
  options.out_dir = dir;
  options.camera_lookahead = camera_lookahead;
  options.output_threads = output_threads;
  return RunScene(scene, options);
}

std::map<std::string, std::string> ReadFolder(const std::string& dir) {
  std::map<std::string, std::string> files;
  if (!std::filesystem::is_directory(dir)) return files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    bool ok = false;
    files[std::filesystem::relative(entry.path(), dir).string()] =
        ReadAll(entry.path().string(), &ok);
  }
  return files;
}

absl::StatusOr<double> ParseDouble(const std::string& text) {
  double v = 0.0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || ptr != end || text.empty()) {
    return absl::InvalidArgumentError(absl::StrCat("not a number: \"", text, "\""));
  }
  return v;
}

absl::StatusOr<int64_t> ParseInt(const std::string& text) {
  int64_t v = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || ptr != end || text.empty()) {
    return absl::InvalidArgumentError(absl::StrCat("not an integer: \"", text, "\""));
  }
  return v;
}

absl::StatusOr<CsvTable> ReadCsv(const std::string& path) {
  bool ok = false;
  const std::string text = ReadAll(path, &ok);
  if (!ok) return absl::NotFoundError(absl::StrCat(path, ": cannot open file"));
  CsvTable table;
  std::vector<std::string> lines = absl::StrSplit(text, '\n');
  if (lines.empty() || lines.back() != "") {
    return absl::InvalidArgumentError(absl::StrCat(path, ": does not end with a newline"));
  }
  lines.pop_back();
  if (lines.empty()) return absl::InvalidArgumentError(absl::StrCat(path, ": no header"));
  std::string header = lines[0];
  if (!header.empty() && header[0] == '#') header.erase(0, 1);
  table.header = absl::StrSplit(header, ',');
  const size_t width = table.header.size();
  for (size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> fields = absl::StrSplit(lines[i], ',');
    if (fields.size() != width) {
      return absl::InvalidArgumentError(
          absl::StrCat(path, ":", i + 1, ": ", fields.size(), " fields, the header has ", width));
    }
    absl::StatusOr<int64_t> first = ParseInt(fields[0]);
    if (!first.ok())
      return absl::InvalidArgumentError(
          absl::StrCat(path, ":", i + 1, ": ", first.status().message()));
    table.first.push_back(*first);
    std::vector<double> row(width - 1);
    for (size_t k = 1; k < width; ++k) {
      absl::StatusOr<double> v = ParseDouble(fields[k]);
      if (!v.ok())
        return absl::InvalidArgumentError(
            absl::StrCat(path, ":", i + 1, ": ", v.status().message()));
      row[k - 1] = *v;
    }
    table.values.push_back(std::move(row));
  }
  return table;
}

absl::StatusOr<std::vector<TumPose>> ReadTum(const std::string& path) {
  bool ok = false;
  const std::string text = ReadAll(path, &ok);
  if (!ok) return absl::NotFoundError(absl::StrCat(path, ": cannot open file"));
  std::vector<TumPose> poses;
  int line_number = 0;
  for (absl::string_view line : absl::StrSplit(text, '\n', absl::SkipEmpty())) {
    ++line_number;
    if (line[0] == '#') continue;
    const std::vector<std::string> fields = absl::StrSplit(line, ' ');
    const std::string where = absl::StrCat(path, ":", line_number, ": ");
    if (fields.size() != 8) {
      return absl::InvalidArgumentError(absl::StrCat(where, fields.size(), " fields, want 8"));
    }
    // Seconds with exactly nine decimals -> ns, without going through a double.
    const std::string& t = fields[0];
    const size_t dot = t.find('.');
    if (dot == std::string::npos || t.size() - dot - 1 != 9) {
      return absl::InvalidArgumentError(absl::StrCat(where, "time \"", t, "\" lacks 9 decimals"));
    }
    absl::StatusOr<int64_t> seconds = ParseInt(t.substr(0, dot));
    absl::StatusOr<int64_t> nanos = ParseInt(t.substr(dot + 1));
    if (!seconds.ok() || !nanos.ok()) {
      return absl::InvalidArgumentError(absl::StrCat(where, "bad time \"", t, "\""));
    }
    TumPose pose;
    pose.t_ns = *seconds * 1000000000 + *nanos;
    for (int k = 0; k < 7; ++k) {
      absl::StatusOr<double> v = ParseDouble(fields[k + 1]);
      if (!v.ok()) return absl::InvalidArgumentError(absl::StrCat(where, v.status().message()));
      pose.values[k] = *v;
    }
    poses.push_back(pose);
  }
  return poses;
}

}  // namespace visim::e2e
