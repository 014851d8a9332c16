#ifndef VISIM_FEATURES_RANDOM_RAYS_H_
#define VISIM_FEATURES_RANDOM_RAYS_H_

// OpenVINS's simulated map. For each camera in turn, step along the trajectory from its start
// every `step_s`; at each step count the map points the camera sees (the visibility rule of
// visibility.h with depth limits [0.1, max_depth]); while fewer than `num_pts`, add the missing
// ones: draw a pixel uniformly in [0, width) x [0, height), unproject it, draw a depth Z uniformly
// in [min_depth, max_depth] and place the point at Z along that ray. All cameras fill one shared
// map; ids are 0, 1, 2, ... in creation order.
//
// Differences from OpenVINS, on purpose: double precision throughout (OpenVINS rounds the pixel
// to float and unprojects through OpenCV in float), visim's own random stream
// ("feature_map/random_rays"), and a pixel whose ray is more than ~84 degrees off axis (Z < 0.1
// of the unit bearing, only possible with a very wide fisheye) is redrawn, since a point at Z = 5
// on it would lie tens of metres to the side.
//
// `extent`: OpenVINS steps the whole trajectory file, whatever span the scene simulates, so a
// short run sees what the full run sees at the same times, including points drawn where the path
// comes back later. "simulated" stops stepping at the first step past the simulated span from
// which no point could be seen from the span (see SpanReach in the .cc): the map is then the
// whole-trajectory map's first points, exactly, and its cost is the span's share; a span the
// path revisits later lacks the points of those later visits (the stream is sequential, so they
// cannot be drawn without every step in between), and with several cameras only the first
// camera's points are a prefix (the cameras draw in turn from one stream).

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "features/feature_map_generator.h"
#include "plugins/config_errors.h"
#include "plugins/params.h"
#include "trajectory/time.h"

namespace visim {

// Bound of num_pts: far beyond what a frame uses, low enough that a typo is an error.
inline constexpr double kMaxNewPointsPerStep = 1e5;

// Largest map the generator builds, and what a point costs (position 24 bytes, its index and
// quantised offsets in its cell's block 10, the blocks' unused part): a runaway scene stops with
// a message instead of exhausting memory.
inline constexpr size_t kMaxMapPoints = 50'000'000;
inline constexpr double kBytesPerMapPoint = 36.0;

struct RandomRaysParams {
  int num_pts = 250;
  double min_depth = 5.0;
  double max_depth = 7.0;
  double step_s = 0.25;
  double cell_size = FeatureMap::kDefaultCellSize;
  std::string extent = "trajectory";

  template <typename V>
  void Fields(V& v) {
    v("num_pts", num_pts,
      Field().Range(1, kMaxNewPointsPerStep).Doc("points each camera must see at every step"));
    v("min_depth", min_depth, Field().Min(0.1).Doc("nearest new point, Z in the camera [m]"));
    v("max_depth", max_depth,
      Field().Positive().Doc("farthest new point and visibility limit [m]"));
    v("step_s", step_s,
      Field().Positive().Max(kMaxSeconds).Doc("trajectory step between checks [s]"));
    v("cell_size", cell_size, Field().Positive().Doc("spatial index cell edge [m]"));
    v("extent", extent,
      Field()
          .OneOf({"trajectory", "simulated"})
          .Doc("step the whole trajectory (OpenVINS), or stop once past what the simulated span "
               "can see"));
  }
  void Validate(const std::string& path, ConfigErrors* errors) const;
};

class RandomRaysGenerator : public FeatureMapGenerator {
 public:
  using Params = RandomRaysParams;
  static absl::StatusOr<std::unique_ptr<RandomRaysGenerator>> Create(const Params& params);
  absl::StatusOr<FeatureMap> Generate(const MapGenerationContext& context) const override;

 private:
  explicit RandomRaysGenerator(const Params& p) : params_(p) {}
  Params params_;
};

}  // namespace visim

#endif  // VISIM_FEATURES_RANDOM_RAYS_H_
