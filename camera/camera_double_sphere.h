#ifndef VISIM_CAMERA_CAMERA_DOUBLE_SPHERE_H_
#define VISIM_CAMERA_CAMERA_DOUBLE_SPHERE_H_

#include <memory>

#include "absl/status/statusor.h"
#include "camera/camera_model_impl.h"
#include "plugins/config_errors.h"

namespace visim {

// Double sphere (Usenko, Demmel, Cremers 2018), distortion [xi, alpha]:
//   d1 = |p|, k = xi d1 + Z, d2 = sqrt(X^2 + Y^2 + k^2), den = alpha d2 + (1 - alpha) k
//   (x_d, y_d) = (X, Y) / den
// Valid for Z > -w2 d1 with w1 = alpha <= 0.5 ? alpha / (1 - alpha) : (1 - alpha) / alpha and
// w2 = (w1 + xi) / sqrt(2 w1 xi + xi^2 + 1). The inverse is closed form.
struct DoubleSphereParams : CameraIntrinsicsParams {
  DoubleSphereParams() {
    width = 512;
    height = 512;
    fx = 158.28600034966977;
    fy = 158.2743455478755;
    cx = 254.96116578191653;
    cy = 256.8894939313809;
    distortion = {-0.17734370605109668, 0.5929828214159577};
  }
  template <typename V>
  void Fields(V& v) {
    CommonFields(v);
    v("distortion", distortion, Field().Size(2).Doc("[xi, alpha], xi in [-1, 1], alpha in [0, 1)"));
  }
  void Validate(const std::string& path, ConfigErrors* errors) const;
};

class DoubleSphereCamera : public CameraModelImpl<DoubleSphereCamera> {
 public:
  using Params = DoubleSphereParams;
  static absl::StatusOr<std::unique_ptr<DoubleSphereCamera>> Create(const Params& params);
  const char* type() const override { return "double_sphere"; }
  LensNames names() const override;

  template <typename T>
  bool ProjectT(const Eigen::Matrix<T, 3, 1>& p, Eigen::Matrix<T, 2, 1>* uv) const {
    using std::sqrt;
    const T r2 = p.x() * p.x() + p.y() * p.y();
    const T d1_2 = r2 + p.z() * p.z();
    if (!(d1_2 > T(0.0))) return false;
    const T d1 = sqrt(d1_2);
    if (!(p.z() > T(-w2_) * d1)) return false;
    const T k = T(xi_) * d1 + p.z();
    const T d2 = sqrt(r2 + k * k);
    const T den = T(alpha_) * d2 + T(1.0 - alpha_) * k;
    if (!(den > T(0.0))) return false;
    const T inv = T(1.0) / den;
    *uv = ToPixel(T(p.x() * inv), T(p.y() * inv));
    return true;
  }
  bool UnprojectImpl(const Eigen::Vector2d& uv, Eigen::Vector3d* bearing) const;

 private:
  explicit DoubleSphereCamera(const Params& p);

  double xi_, alpha_;
  double w2_;
};

}  // namespace visim

#endif  // VISIM_CAMERA_CAMERA_DOUBLE_SPHERE_H_
