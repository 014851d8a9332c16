#ifndef VISIM_FEATURES_FEATURE_MAP_GENERATOR_H_
#define VISIM_FEATURES_FEATURE_MAP_GENERATOR_H_

// The map-generator category: builds the point map of a scene before the simulation runs.
// Generators see the trajectory and the cameras only through the trajectory interface and
// the lens interface (camera/camera_model.h), so features/ stays below the rig.

#include <cstdint>
#include <limits>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "camera/camera_model.h"
#include "features/feature_map.h"
#include "features/visibility.h"
#include "trajectory/trajectory.h"

namespace visim {

class World;  // world/world.h: the layer above builds the generators that read it

// One camera as a generator sees it: its lens and where it sits on the IMU (T_IC).
struct MapGenerationCamera {
  const CameraModel* camera = nullptr;
  Eigen::Matrix3d R_IC = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_IC = Eigen::Vector3d::Zero();
  // The farthest depth Z at which the scene observes points through this camera; infinite when
  // unknown (a generator then cannot leave out anything the simulated span might see).
  double observed_max_depth = std::numeric_limits<double>::infinity();
  // Where set, a query of this camera whose field-of-view bounds a generator's own query may copy
  // instead of sampling the lens again (VisibilityQuery's copying constructor).
  const VisibilityQuery* field_of_view = nullptr;
};

struct MapGenerationContext {
  const Trajectory* trajectory = nullptr;
  std::vector<MapGenerationCamera> cameras;
  uint64_t seed = 0;             // generators draw from RandomStream(seed, "<their name>")
  const World* world = nullptr;  // the scene's textured world, when it has one
  // The span the cameras will observe (trajectory time). A generator may leave out what no camera
  // sees from it; an empty range (end < begin, the default) means the whole trajectory.
  TimeRange simulated{0, -1};
};

class FeatureMapGenerator {
 public:
  static constexpr char kCategory[] = "feature_map";
  static constexpr char kCategoryDescription[] =
      "3D point maps: generated along the trajectory or loaded from a file";

  virtual ~FeatureMapGenerator() = default;
  virtual absl::StatusOr<FeatureMap> Generate(const MapGenerationContext& context) const = 0;
};

}  // namespace visim

#endif  // VISIM_FEATURES_FEATURE_MAP_GENERATOR_H_
