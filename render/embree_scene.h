#ifndef VISIM_RENDER_EMBREE_SCENE_H_
#define VISIM_RENDER_EMBREE_SCENE_H_

// A World as an Embree 3 scene: one triangle geometry per surface, its geometry id the surface
// index, plus each triangle's unit normal (for the texture footprint).

#include <memory>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "embree3/rtcore.h"
#include "world/world.h"

namespace visim {

class EmbreeScene {
 public:
  // `threads` is Embree's own thread count (scene builds only): passed to rtcNewDevice so the
  // CPU use stays what the scene asked for.
  static absl::StatusOr<std::unique_ptr<EmbreeScene>> Create(const World& world, int threads);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  RTCScene scene() const { return scene_; }
  const Eigen::Vector3f& normal(unsigned surface, unsigned triangle) const {
    return normals_[surface][triangle];
  }

 private:
  EmbreeScene() = default;
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  std::vector<std::vector<Eigen::Vector3f>> normals_;
};

}  // namespace visim

#endif  // VISIM_RENDER_EMBREE_SCENE_H_
