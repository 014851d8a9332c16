#ifndef VISIM_FEATURES_MAP_FILE_H_
#define VISIM_FEATURES_MAP_FILE_H_

// Point maps on disk: one point per line, `x y z` or `x y z id` (metres, in G; id a non-negative
// integer), separated by spaces, tabs or commas; `#` starts a comment; blank lines are skipped.
// Without ids, points are numbered 0, 1, 2, ... in file order. Either every point line has an
// id or none does.

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "features/feature_map.h"
#include "features/feature_map_generator.h"
#include "plugins/params.h"

namespace visim {

// Errors name `path:line`: a wrong number of columns, a value that is not a finite number, a bad
// or duplicate id, a mix of lines with and without ids, an empty file.
absl::StatusOr<FeatureMap> ReadMapFile(const std::string& path,
                                       double cell_size = FeatureMap::kDefaultCellSize);

struct MapFromFileParams {
  std::string path;
  double cell_size = FeatureMap::kDefaultCellSize;
  template <typename V>
  void Fields(V& v) {
    v("path", path,
      Field().Required().InputPath().Doc(
          "point file: x y z [id] per line (relative: to the scene file's folder)"));
    v("cell_size", cell_size, Field().Positive().Doc("spatial index cell edge [m]"));
  }
};

// The `from_file` generator: a user's map, ignoring trajectory and cameras.
class MapFromFileGenerator : public FeatureMapGenerator {
 public:
  using Params = MapFromFileParams;
  static absl::StatusOr<std::unique_ptr<MapFromFileGenerator>> Create(const Params& params);
  absl::StatusOr<FeatureMap> Generate(const MapGenerationContext& context) const override;

 private:
  explicit MapFromFileGenerator(const Params& p) : params_(p) {}
  Params params_;
};

}  // namespace visim

#endif  // VISIM_FEATURES_MAP_FILE_H_
