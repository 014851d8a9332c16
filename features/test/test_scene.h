#ifndef VISIM_FEATURES_TEST_TEST_SCENE_H_
#define VISIM_FEATURES_TEST_TEST_SCENE_H_

// Small stand-ins for tests of the map layer: an analytic trajectory and two ideal lenses.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "Eigen/Core"
#include "Eigen/Geometry"
#include "absl/types/span.h"
#include "base/status_macros.h"
#include "camera/camera_model.h"
#include "trajectory/trajectory.h"

namespace visim::testing {

// The IMU drives around a circle (radius 10 m, one loop per 40 s) facing along its path (x of I
// forward, z up), with a small height, pitch and roll wobble. Poses only.
class CircleTestTrajectory : public Trajectory {
 public:
  explicit CircleTestTrajectory(double duration_s = 60.0)
      : range_{0, static_cast<TimeNs>(duration_s * 1e9)} {}
  TimeRange valid_range() const override { return range_; }
  bool Evaluate(TimeNs t_ns, Derivatives order, Kinematics* out) const override {
    VISIM_CHECK(order == Derivatives::kPose) << "the test trajectory only has poses";
    if (!range_.Contains(t_ns)) return false;
    const double t = NanosToSeconds(t_ns);
    const double phi = 2.0 * M_PI * t / 40.0;
    out->p_GI =
        Eigen::Vector3d(10.0 * std::cos(phi), 10.0 * std::sin(phi), 1.0 + 0.2 * std::sin(0.7 * t));
    out->R_GI = (Eigen::AngleAxisd(phi + M_PI / 2, Eigen::Vector3d::UnitZ()) *
                 Eigen::AngleAxisd(0.05 * std::sin(t), Eigen::Vector3d::UnitY()) *
                 Eigen::AngleAxisd(0.03 * std::cos(1.3 * t), Eigen::Vector3d::UnitX()))
                    .toRotationMatrix();
    return true;
  }

 private:
  TimeRange range_;
};

// A forward-looking camera on that IMU: z_C = x_I, x_C = -y_I, y_C = -z_I.
inline Eigen::Matrix3d ForwardCameraRotation() {
  Eigen::Matrix3d R_IC;
  R_IC.col(0) = -Eigen::Vector3d::UnitY();
  R_IC.col(1) = -Eigen::Vector3d::UnitZ();
  R_IC.col(2) = Eigen::Vector3d::UnitX();
  return R_IC;
}

// Ideal pinhole, 640 x 480, f = 400.
class TestPinhole : public CameraModel {
 public:
  TestPinhole() : CameraModel(640, 480) {}
  bool Project(const Eigen::Vector3d& p, Eigen::Vector2d* uv,
               Eigen::Matrix<double, 2, 3>* J_p = nullptr) const override {
    if (!(p.z() > 0)) return false;
    *uv = Eigen::Vector2d(400 * p.x() / p.z() + 320, 400 * p.y() / p.z() + 240);
    if (J_p != nullptr) {
      *J_p << 400 / p.z(), 0, -400 * p.x() / (p.z() * p.z()), 0, 400 / p.z(),
          -400 * p.y() / (p.z() * p.z());
    }
    return true;
  }
  void ProjectBatch(absl::Span<const Eigen::Vector3d> p, Eigen::Vector2d* uv,
                    uint8_t* valid) const override {
    for (size_t i = 0; i < p.size(); ++i) valid[i] = Project(p[i], &uv[i]) && InImage(uv[i]);
  }
  bool Unproject(const Eigen::Vector2d& uv, Eigen::Vector3d* b) const override {
    *b = Eigen::Vector3d((uv.x() - 320) / 400, (uv.y() - 240) / 400, 1).normalized();
    return true;
  }
  std::vector<double> intrinsics() const override { return {400, 400, 320, 240}; }
  const char* type() const override { return "test_pinhole"; }
};

// Ideal equidistant fisheye r = f theta, 800 x 800, f = 200: sees up to 2 rad (115 degrees)
// off axis in its corners, so visibility falls back to testing every cell.
class TestFisheye : public CameraModel {
 public:
  TestFisheye() : CameraModel(800, 800) {}
  bool Project(const Eigen::Vector3d& p, Eigen::Vector2d* uv,
               Eigen::Matrix<double, 2, 3>* J_p = nullptr) const override {
    if (!ProjectPoint(p, uv)) return false;
    if (J_p != nullptr) {  // central differences: these tests need no exact Jacobian
      const double h = 1e-6 * std::max(1.0, p.norm());
      for (int k = 0; k < 3; ++k) {
        Eigen::Vector2d plus, minus;
        if (!ProjectPoint(p + h * Eigen::Vector3d::Unit(k), &plus) ||
            !ProjectPoint(p - h * Eigen::Vector3d::Unit(k), &minus)) {
          return false;
        }
        J_p->col(k) = (plus - minus) / (2 * h);
      }
    }
    return true;
  }
  void ProjectBatch(absl::Span<const Eigen::Vector3d> p, Eigen::Vector2d* uv,
                    uint8_t* valid) const override {
    for (size_t i = 0; i < p.size(); ++i) valid[i] = Project(p[i], &uv[i]) && InImage(uv[i]);
  }
  std::vector<double> intrinsics() const override { return {200, 200, 400, 400}; }
  const char* type() const override { return "test_fisheye"; }

 private:
  static bool ProjectPoint(const Eigen::Vector3d& p, Eigen::Vector2d* uv) {
    const double r = p.head<2>().norm();
    if (r == 0.0) {
      *uv = Eigen::Vector2d(400, 400);
      return p.z() > 0;
    }
    const double theta = std::atan2(r, p.z());
    *uv = Eigen::Vector2d(400 + 200 * theta * p.x() / r, 400 + 200 * theta * p.y() / r);
    return true;
  }
  bool Unproject(const Eigen::Vector2d& uv, Eigen::Vector3d* b) const override {
    const Eigen::Vector2d m = (uv - Eigen::Vector2d(400, 400)) / 200;
    const double theta = m.norm();
    if (theta == 0) {
      *b = Eigen::Vector3d::UnitZ();
      return true;
    }
    if (theta >= M_PI) return false;
    *b = Eigen::Vector3d(std::sin(theta) * m.x() / theta, std::sin(theta) * m.y() / theta,
                         std::cos(theta));
    return true;
  }
};

}  // namespace visim::testing

#endif  // VISIM_FEATURES_TEST_TEST_SCENE_H_
