#ifndef VISIM_SIM_PERTURBATION_H_
#define VISIM_SIM_PERTURBATION_H_

#include "absl/status/status.h"
#include "nlohmann/json.hpp"
#include "noise/random_stream.h"
#include "plugins/params.h"
#include "trajectory/time.h"

namespace visim {

// OpenVINS's `sim_do_perturbation`: the calibration handed to an estimator is the true one plus
// Gaussian errors of these standard deviations (OpenVINS's magnitudes by default). The
// measurements always use the true calibration; both are written out.
struct PerturbationParams {
  bool enabled = false;
  double time_offset_s = 0.01;
  // false: one error added to every camera's time offset, as OpenVINS perturbs its one
  // calib_camimu_dt (cameras on one trigger share their clock's error); true: each camera's own.
  bool time_offset_per_camera = false;
  double focal_center_px = 1.0;  // fx, fy, cx, cy
  double distortion = 0.005;     // every distortion coefficient
  double extrinsic_rotation_rad = 0.001;
  double extrinsic_translation_m = 0.01;
  double imu_intrinsics = 0.004;       // the used triangle of Tw and Ta, and R_IMUtoGYRO/ACC angles
  double gravity_sensitivity = 0.004;  // every entry of Tg

  template <typename V>
  void Fields(V& v) {
    v("enabled", enabled, Field().Doc("write a perturbed calibration next to the true one"));
    v("time_offset_s", time_offset_s, Field().NonNegative().Max(kMaxSeconds));
    v("time_offset_per_camera", time_offset_per_camera,
      Field().Doc("draw each camera's time offset error on its own (default: one for the rig, "
                  "as OpenVINS's single calib_camimu_dt)"));
    v("focal_center_px", focal_center_px, Field().NonNegative());
    v("distortion", distortion, Field().NonNegative());
    v("extrinsic_rotation_rad", extrinsic_rotation_rad, Field().NonNegative());
    v("extrinsic_translation_m", extrinsic_translation_m, Field().NonNegative());
    v("imu_intrinsics", imu_intrinsics, Field().NonNegative());
    v("gravity_sensitivity", gravity_sensitivity, Field().NonNegative());
  }
};

// Perturbs a calibration JSON ({"imu": {...}, "cameras": [{"model": {...}, "T_IC": 4x4,
// "time_offset_s": x}, ...]}) in place, drawing from `stream` in a fixed order: the rig's time
// offset error (unless time_offset_per_camera), then per camera its time offset error (with
// time_offset_per_camera), the intrinsics its lens declares (CameraModel::perturbable_intrinsics():
// fx fy cx cy, then the distortion, for the built-in lenses), rotation (3), translation (3); then
// the IMU. The perturbed lenses and IMU are checked again by their own rules: InvalidArgument names
// the value the perturbation pushed out of range (e.g. an EUCM alpha outside [0, 1]), and
// FailedPrecondition names a lens that declares no perturbable intrinsics.
absl::Status PerturbCalibration(const PerturbationParams& params, RandomStream* stream,
                                nlohmann::json* calibration);

}  // namespace visim

#endif  // VISIM_SIM_PERTURBATION_H_
