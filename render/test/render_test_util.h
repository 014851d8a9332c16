#ifndef VISIM_RENDER_TEST_RENDER_TEST_UTIL_H_
#define VISIM_RENDER_TEST_RENDER_TEST_UTIL_H_

// Small worlds, trajectories and lenses for the renderer tests.

#include <memory>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "camera/camera_model.h"
#include "render/image_renderer.h"
#include "trajectory/trajectory.h"
#include "world/world.h"

namespace visim {
namespace testing {

// One quad corner, corner + u, corner + u + v, corner + v, textured with `texels` (width x
// height, s along u, t along v).
class QuadWorld : public World {
 public:
  QuadWorld(const Eigen::Vector3f& corner, const Eigen::Vector3f& u, const Eigen::Vector3f& v,
            int width, int height, std::vector<uint8_t> texels);
  // One more quad with the same texture.
  void AddQuad(const Eigen::Vector3f& corner, const Eigen::Vector3f& u, const Eigen::Vector3f& v);
};

// The pose R_GI, p_GI(t) = p0 + velocity * t (t in seconds from 0), for 1000 s.
class LinearTrajectory : public Trajectory {
 public:
  LinearTrajectory(const Eigen::Matrix3d& R_GI, const Eigen::Vector3d& p0,
                   const Eigen::Vector3d& velocity)
      : R_GI_(R_GI), p0_(p0), velocity_(velocity) {}
  TimeRange valid_range() const override { return {0, 1000000000000}; }
  bool Evaluate(TimeNs t, Derivatives order, Kinematics* out) const override;

 private:
  Eigen::Matrix3d R_GI_;
  Eigen::Vector3d p0_, velocity_;
};

// A lens from the registry (the camera models must be linked).
std::unique_ptr<CameraModel> MakeLens(const std::string& json);
std::unique_ptr<CameraModel> MakePinhole(int width, int height, double f);

// A renderer of type "embree" with `config` (its other keys), prepared for one camera "cam0"
// (T_IC identity).
std::unique_ptr<ImageRenderer> MakeRenderer(const std::string& config, const World& world,
                                            const Trajectory& trajectory, const CameraModel& lens,
                                            uint64_t seed = 0, TimeNs frame_period_ns = 100000000);

// Smooth multi-scale texels, for comparisons that must not alias.
std::vector<uint8_t> SmoothTexels(int width, int height, uint64_t seed);

}  // namespace testing
}  // namespace visim

#endif  // VISIM_RENDER_TEST_RENDER_TEST_UTIL_H_
