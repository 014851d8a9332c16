#include "features/map_file.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "base/parse_double.h"
#include "plugins/registry.h"

namespace visim {
namespace {

absl::Status LineError(const std::string& path, int line, absl::string_view message) {
  return absl::InvalidArgumentError(absl::StrCat(path, ":", line, ": ", message));
}

}  // namespace

absl::StatusOr<FeatureMap> ReadMapFile(const std::string& path, double cell_size) {
  std::ifstream in(path);
  if (!in.is_open()) return absl::NotFoundError(absl::StrCat("cannot open map file ", path));
  FeatureMap map(cell_size);
  std::string text;
  int line = 0;
  int with_ids = -1;  // unknown until the first point line
  uint64_t next_id = 0;
  while (std::getline(in, text)) {
    ++line;
    absl::string_view content = text;
    const size_t hash = content.find('#');
    if (hash != absl::string_view::npos) content = content.substr(0, hash);
    std::vector<absl::string_view> fields =
        absl::StrSplit(content, absl::ByAnyChar(" \t,\r"), absl::SkipEmpty());
    if (fields.empty()) continue;
    if (fields.size() != 3 && fields.size() != 4) {
      return LineError(
          path, line,
          absl::StrCat("expected `x y z` or `x y z id`, got ", fields.size(), " columns"));
    }
    const int has_id = fields.size() == 4 ? 1 : 0;
    if (with_ids == -1) with_ids = has_id;
    if (has_id != with_ids) {
      return LineError(path, line,
                       with_ids ? "this line has no id but earlier lines do"
                                : "this line has an id but earlier lines do not");
    }
    Eigen::Vector3d p;
    for (int i = 0; i < 3; ++i) {
      if (!ParseDouble(fields[i], &p[i]) || !std::isfinite(p[i])) {
        return LineError(path, line, absl::StrCat("\"", fields[i], "\" is not a finite number"));
      }
    }
    uint64_t id = next_id++;
    if (has_id && !absl::SimpleAtoi(fields[3], &id)) {
      return LineError(path, line,
                       absl::StrCat("id \"", fields[3], "\" is not a non-negative integer"));
    }
    const absl::Status added = map.Add(id, p);
    if (!added.ok()) return LineError(path, line, added.message());
  }
  if (in.bad()) return absl::DataLossError(absl::StrCat("error reading ", path));
  if (map.empty()) return absl::InvalidArgumentError(absl::StrCat(path, ": no points"));
  return map;
}

absl::StatusOr<std::unique_ptr<MapFromFileGenerator>> MapFromFileGenerator::Create(
    const Params& params) {
  return std::unique_ptr<MapFromFileGenerator>(new MapFromFileGenerator(params));
}

absl::StatusOr<FeatureMap> MapFromFileGenerator::Generate(const MapGenerationContext&) const {
  return ReadMapFile(params_.path, params_.cell_size);
}

}  // namespace visim

VISIM_REGISTER_PLUGIN(visim::FeatureMapGenerator, visim::MapFromFileGenerator, "from_file",
                      "a point map read from a file (x y z [id] per line)");
