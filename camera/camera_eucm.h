#ifndef VISIM_CAMERA_CAMERA_EUCM_H_
#define VISIM_CAMERA_CAMERA_EUCM_H_

#include <memory>

#include "absl/status/statusor.h"
#include "camera/camera_model_impl.h"
#include "plugins/config_errors.h"

namespace visim {

// Extended unified camera model (Khomutenko, Garcia, Martinet 2016), distortion [alpha, beta]:
//   rho = sqrt(beta (X^2 + Y^2) + Z^2), den = alpha rho + (1 - alpha) Z, (x_d, y_d) = (X, Y) / den
// Valid for Z > -w rho with w = alpha <= 0.5 ? alpha / (1 - alpha) : (1 - alpha) / alpha.
// alpha = 0 is the pinhole; the inverse is closed form.
struct EucmParams : CameraIntrinsicsParams {
  EucmParams() {
    fx = 460.76484651566468;
    fy = 459.4051018049483;
    cx = 365.8937161309615;
    cy = 249.33499869752445;
    distortion = {0.5903365915227143, 1.127468196965374};
  }
  template <typename V>
  void Fields(V& v) {
    CommonFields(v);
    v("distortion", distortion, Field().Size(2).Doc("[alpha, beta], alpha in [0, 1], beta > 0"));
  }
  void Validate(const std::string& path, ConfigErrors* errors) const;
};

class EucmCamera : public CameraModelImpl<EucmCamera> {
 public:
  using Params = EucmParams;
  static absl::StatusOr<std::unique_ptr<EucmCamera>> Create(const Params& params);
  const char* type() const override { return "eucm"; }
  LensNames names() const override;

  template <typename T>
  bool ProjectT(const Eigen::Matrix<T, 3, 1>& p, Eigen::Matrix<T, 2, 1>* uv) const {
    using std::sqrt;
    const T r2 = p.x() * p.x() + p.y() * p.y();
    const T rho2 = T(beta_) * r2 + p.z() * p.z();
    if (!(rho2 > T(0.0))) return false;
    const T rho = sqrt(rho2);
    if (!(p.z() > T(-w_) * rho)) return false;
    const T den = T(alpha_) * rho + T(1.0 - alpha_) * p.z();
    if (!(den > T(0.0))) return false;
    const T inv = T(1.0) / den;
    *uv = ToPixel(T(p.x() * inv), T(p.y() * inv));
    return true;
  }
  bool UnprojectImpl(const Eigen::Vector2d& uv, Eigen::Vector3d* bearing) const;

 private:
  explicit EucmCamera(const Params& p);

  double alpha_, beta_;
  double w_;
};

}  // namespace visim

#endif  // VISIM_CAMERA_CAMERA_EUCM_H_
