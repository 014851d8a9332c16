#ifndef VISIM_RENDER_CAMERA_EFFECTS_H_
#define VISIM_RENDER_CAMERA_EFFECTS_H_

// The camera effects of a rendered image, each off (or neutral) by default.
//
// Timing: a frame's stamp (its CameraFrame's t_cam, and t_imu on the IMU clock) is the exposure
// centre of the stamp row: row 0 (`stamp_row` "first") or row (height - 1) / 2 ("middle"). Row
// r is exposed centred at t_imu + (r - stamp_row) * line_delay_s (rolling shutter; 0 is a global
// shutter). With exposure_s > 0 the row's radiance is the mean of `subframes` renders at the
// times centre + ((k + 0.5) / subframes - 0.5) * exposure_s, k = 0 .. subframes - 1, each from
// the trajectory's exact pose (motion blur).
//
// Sensor model, per pixel, in this order: radiance L (texture grey in [0, 1]) times the
// vignetting factor 1 - vignetting * (r / r_corner)^2, times gain; electrons e = L * full_well;
// with shot_noise, e += sqrt(e) * N(0, 1); e += read_noise_electrons * N(0, 1); then clipped to
// [0, full_well], response (e / full_well)^(1 / gamma), and quantised to 8 or 16 bit (rounded).
// The normal draws come from the camera's own stream "<camera name>/image_noise" (one 64-bit
// key per frame, then one sub-stream per row), so noise does not depend on the thread count.

#include <string>

#include "plugins/params.h"

namespace visim {

struct CameraEffectsParams {
  double exposure_s = 0.0;
  int subframes = 4;
  double line_delay_s = 0.0;
  std::string stamp_row = "first";
  double vignetting = 0.0;
  double gain = 1.0;
  double gamma = 1.0;
  double full_well_electrons = 10000.0;
  bool shot_noise = false;
  double read_noise_electrons = 0.0;
  int bits = 8;

  template <typename V>
  void Fields(V& v) {
    v("exposure_s", exposure_s,
      Field().NonNegative().Doc("exposure time; > 0 renders motion blur"));
    v("subframes", subframes, Field().Range(1, 64).Doc("poses sampled over the exposure"));
    v("line_delay_s", line_delay_s, Field().NonNegative().Doc("rolling shutter: time per row"));
    v("stamp_row", stamp_row, Field().OneOf({"first", "middle"}).Doc("row the stamp refers to"));
    v("vignetting", vignetting, Field().Range(0.0, 1.0).Doc("brightness lost at the corners"));
    v("gain", gain, Field().Positive().Doc("radiance scale before the sensor"));
    v("gamma", gamma, Field().Positive().Doc("response: output = input^(1/gamma)"));
    v("full_well_electrons", full_well_electrons, Field().Positive().Doc("electrons at white"));
    v("shot_noise", shot_noise, Field().Doc("photon shot noise (Poisson, normal approximation)"));
    v("read_noise_electrons", read_noise_electrons, Field().NonNegative().Doc("read noise sigma"));
    v("bits", bits, Field().Values({8, 16}).Doc("8 or 16 bit output"));
  }

  bool has_noise() const { return shot_noise || read_noise_electrons > 0.0; }
  int effective_subframes() const { return exposure_s > 0.0 ? subframes : 1; }
};

}  // namespace visim

#endif  // VISIM_RENDER_CAMERA_EFFECTS_H_
