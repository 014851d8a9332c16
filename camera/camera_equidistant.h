#ifndef VISIM_CAMERA_CAMERA_EQUIDISTANT_H_
#define VISIM_CAMERA_CAMERA_EQUIDISTANT_H_

#include <memory>

#include "absl/status/statusor.h"
#include "camera/camera_model_impl.h"

namespace visim {

// Kannala-Brandt equidistant fisheye (OpenCV's cv::fisheye, OpenVINS's `equidistant`):
//   theta = atan2(r, Z) with r = sqrt(X^2 + Y^2), angle from the optical axis (0..pi)
//   theta_d = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 + k4 theta^8)
//   (x_d, y_d) = theta_d / r * (X, Y)
// Because theta comes from atan2 (not atan(r / Z)), points at and past 90 degrees project.
// Valid for theta below the model's limit: the first angle where d(theta_d)/d(theta) = 0 (the
// lens folds over past it), and never the direction straight behind (theta = pi).
struct EquidistantParams : CameraIntrinsicsParams {
  EquidistantParams() {
    width = 512;
    height = 512;
    fx = 190.978;
    fy = 190.978;
    cx = 254.932;
    cy = 256.897;
    distortion = {0.0034823894, 0.000715034845, -0.0020532361, 0.000202936736};
  }
  template <typename V>
  void Fields(V& v) {
    CommonFields(v);
    v("distortion", distortion, Field().Size(4).Doc("[k1, k2, k3, k4]"));
  }
};

class EquidistantCamera : public CameraModelImpl<EquidistantCamera> {
 public:
  using Params = EquidistantParams;
  static absl::StatusOr<std::unique_ptr<EquidistantCamera>> Create(const Params& params);
  const char* type() const override { return "equidistant"; }
  LensNames names() const override;

  // Largest valid angle from the optical axis [rad].
  double max_theta() const { return max_theta_; }

  template <typename T>
  bool ProjectT(const Eigen::Matrix<T, 3, 1>& p, Eigen::Matrix<T, 2, 1>* uv) const {
    using std::atan2;
    using std::sqrt;
    const T r2 = p.x() * p.x() + p.y() * p.y();
    // Within 1e-8 rad of the axis theta_d / r = 1 / Z to double precision (the next term is
    // O(theta^2)); this branch also keeps the Jacobian finite on the axis itself.
    if (r2 <= T(1e-16) * p.z() * p.z()) {
      if (!(p.z() > T(0.0))) return false;  // on the axis behind the camera, or the origin
      const T inv_z = T(1.0) / p.z();
      *uv = ToPixel(T(p.x() * inv_z), T(p.y() * inv_z));
      return true;
    }
    const T r = sqrt(r2);
    const T theta = atan2(r, p.z());
    if (!(theta < T(max_theta_))) return false;
    const T theta2 = theta * theta;
    const T theta_d =
        theta *
        (T(1.0) + theta2 * (T(k1_) + theta2 * (T(k2_) + theta2 * (T(k3_) + theta2 * T(k4_)))));
    const T scale = theta_d / r;
    *uv = ToPixel(T(p.x() * scale), T(p.y() * scale));
    return true;
  }
  bool UnprojectImpl(const Eigen::Vector2d& uv, Eigen::Vector3d* bearing) const;

 private:
  explicit EquidistantCamera(const Params& p);

  double k1_, k2_, k3_, k4_;
  double max_theta_;
};

}  // namespace visim

#endif  // VISIM_CAMERA_CAMERA_EQUIDISTANT_H_
