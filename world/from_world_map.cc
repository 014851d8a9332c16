// "from_world": map points on the world's surfaces at the corners of their textures, so the
// sparse observations, the rendered images and the ground truth describe one world. Corners are
// OpenCV's Shi-Tomasi corners (goodFeaturesToTrack, refined by cornerSubPix) of each texture at
// the mip level whose texel is closest to `detection_m`, mapped to 3D through the triangle that
// holds their texture coordinates. Texture coordinates outside [0, 1] (tiling) get no points.

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "features/feature_map_generator.h"
#include "opencv2/imgproc.hpp"
#include "plugins/registry.h"
#include "world/world.h"

namespace visim {
namespace {

struct FromWorldParams {
  double points_per_m2 = 4.0;
  double min_distance_m = 0.2;
  double detection_m = 0.04;
  double quality = 0.01;
  double cell_size = FeatureMap::kDefaultCellSize;
  template <typename V>
  void Fields(V& v) {
    v("points_per_m2", points_per_m2, Field().Positive().Doc("most corners per m^2 of surface"));
    v("min_distance_m", min_distance_m, Field().Positive().Doc("least spacing of corners [m]"));
    v("detection_m", detection_m,
      Field().Positive().Doc("texel size [m] of the mip level corners are detected on"));
    v("quality", quality, Field().Range(1e-6, 1.0).Doc("goodFeaturesToTrack qualityLevel"));
    v("cell_size", cell_size, Field().Positive().Doc("spatial index cell edge [m]"));
  }
};

class FromWorldGenerator : public FeatureMapGenerator {
 public:
  using Params = FromWorldParams;
  static absl::StatusOr<std::unique_ptr<FromWorldGenerator>> Create(const Params& params) {
    return std::unique_ptr<FromWorldGenerator>(new FromWorldGenerator(params));
  }

  absl::StatusOr<FeatureMap> Generate(const MapGenerationContext& context) const override {
    if (context.world == nullptr) {
      return absl::InvalidArgumentError(
          "feature_map \"from_world\" needs a \"world\" in the scene");
    }
    const World& world = *context.world;
    FeatureMap map(params_.cell_size);
    uint64_t next_id = 0;
    for (size_t s = 0; s < world.surfaces().size(); ++s) {
      for (const Eigen::Vector3d& p : SurfaceCorners(world, s)) {
        VISIM_RETURN_IF_ERROR(map.Add(next_id++, p));
      }
    }
    if (map.empty()) return absl::FailedPreconditionError("from_world: no texture corners found");
    return map;
  }

 private:
  explicit FromWorldGenerator(const Params& p) : params_(p) {}

  std::vector<Eigen::Vector3d> SurfaceCorners(const World& world, size_t s) const {
    const Surface& surface = world.surfaces()[s];
    const Texture& texture = world.textures()[surface.texture];
    double area = 0.0, texel_area_weighted = 0.0;
    for (size_t t = 0; t < surface.triangles.size(); ++t) {
      const auto& tri = surface.triangles[t];
      const Eigen::Vector3f& a = surface.vertices[tri[0]];
      const double tri_area =
          0.5 * (surface.vertices[tri[1]] - a).cross(surface.vertices[tri[2]] - a).norm();
      area += tri_area;
      texel_area_weighted += tri_area * world.TexelsPerMetre(s, t);
    }
    if (area <= 0.0 || texel_area_weighted <= 0.0) return {};
    const double texels_per_m = texel_area_weighted / area;
    const int level =
        std::clamp(static_cast<int>(std::lround(std::log2(params_.detection_m * texels_per_m))), 0,
                   texture.num_levels() - 1);
    const int w = texture.level_width(level), h = texture.level_height(level);
    if (w < 8 || h < 8) return {};
    std::vector<uint8_t> texels = texture.LevelImage(level);
    const cv::Mat image(h, w, CV_8UC1, texels.data());
    const double level_texels_per_m = texels_per_m * w / texture.width();
    std::vector<cv::Point2f> corners;
    const int max_corners = static_cast<int>(std::ceil(params_.points_per_m2 * area));
    cv::goodFeaturesToTrack(image, corners, max_corners, params_.quality,
                            std::max(1.0, params_.min_distance_m * level_texels_per_m),
                            cv::noArray(), 5);
    if (corners.empty()) return {};
    cv::cornerSubPix(image, corners, cv::Size(3, 3), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 20, 0.01));
    std::vector<Eigen::Vector3d> points;
    for (const cv::Point2f& c : corners) {
      // OpenCV puts texel centres at integers; the texture at (i + 0.5) / width.
      const Eigen::Vector2d st((c.x + 0.5) / w, (c.y + 0.5) / h);
      for (size_t t = 0; t < surface.triangles.size(); ++t) {
        Eigen::Vector3d barycentric;
        if (!Barycentric(surface.st[t], st, &barycentric)) continue;
        const auto& tri = surface.triangles[t];
        points.push_back(barycentric[0] * surface.vertices[tri[0]].cast<double>() +
                         barycentric[1] * surface.vertices[tri[1]].cast<double>() +
                         barycentric[2] * surface.vertices[tri[2]].cast<double>());
        break;
      }
    }
    return points;
  }

  // Barycentric coordinates of `p` in the texture-space triangle; false outside it.
  static bool Barycentric(const std::array<Eigen::Vector2f, 3>& st, const Eigen::Vector2d& p,
                          Eigen::Vector3d* out) {
    const Eigen::Vector2d a = st[0].cast<double>(), b = st[1].cast<double>() - a,
                          c = st[2].cast<double>() - a, d = p - a;
    const double det = b.x() * c.y() - b.y() * c.x();
    if (std::abs(det) < 1e-12) return false;
    const double l1 = (d.x() * c.y() - d.y() * c.x()) / det;
    const double l2 = (b.x() * d.y() - b.y() * d.x()) / det;
    constexpr double kEdge = -1e-9;
    if (l1 < kEdge || l2 < kEdge || 1.0 - l1 - l2 < kEdge) return false;
    *out = Eigen::Vector3d(1.0 - l1 - l2, l1, l2);
    return true;
  }

  Params params_;
};

}  // namespace
}  // namespace visim

VISIM_REGISTER_PLUGIN(visim::FeatureMapGenerator, visim::FromWorldGenerator, "from_world",
                      "points at the texture corners of the scene's world surfaces");
