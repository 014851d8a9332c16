#ifndef VISIM_RENDER_EMBREE_SCENE_H_
#define VISIM_RENDER_EMBREE_SCENE_H_

// A World as an Embree 3 scene: one triangle geometry per surface, its geometry id the surface
// index, plus each triangle's unit normal (for the texture footprint). It also answers the
// cameras' line-of-sight questions (occlusion rays, 16 at a time).

#include <memory>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "embree3/rtcore.h"
#include "features/line_of_sight.h"
#include "world/world.h"

namespace visim {

class EmbreeScene : public LineOfSight {
 public:
  // An occlusion ray to a surface point ends this fraction of its length short of the point
  // (float hit points sit within about 1e-6 of it relative to the distance), so that the
  // point's own surface does not hide it.
  static constexpr float kOcclusionMargin = 1e-4f;

  // `threads` is Embree's own thread count (scene builds only): passed to rtcNewDevice so the
  // CPU use stays what the scene asked for.
  static absl::StatusOr<std::unique_ptr<EmbreeScene>> Create(const World& world, int threads);
  ~EmbreeScene() override;
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  RTCScene scene() const { return scene_; }
  const Eigen::Vector3f& normal(unsigned surface, unsigned triangle) const {
    return normals_[surface][triangle];
  }

  void Test(absl::Span<const Eigen::Vector3d> from, absl::Span<const Eigen::Vector3d> points,
            std::vector<uint8_t>* clear) const override;

 private:
  EmbreeScene() = default;
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  std::vector<std::vector<Eigen::Vector3f>> normals_;
};

}  // namespace visim

#endif  // VISIM_RENDER_EMBREE_SCENE_H_
