// `openvins`: white noise plus a bias random walk in the order of draws of OpenVINS's simulator
// (ov_msckf::Simulator::get_next_imu): per sample, the white noise of the three axes is drawn
// when the sample is corrupted, the three bias steps when the state is propagated, and the bias
// of the first sample is zero. With the gyro chain called before the accel chain in each phase
// this gives OpenVINS's sequence: gyro white x3, accel white x3, gyro bias x3, accel bias x3.
// The arithmetic is OpenVINS's too: (true + bias) + (sigma / sqrt(dt)) * n and
// bias + (sigma_b * sqrt(dt)) * n.
#include <cmath>
#include <memory>

#include "absl/strings/str_cat.h"
#include "noise/noise_process.h"
#include "noise/units.h"

namespace visim {
namespace {

struct OpenVinsNoiseParams {
  WhiteDensityKeys white;
  RandomWalkKeys walk;
  template <typename V>
  void Fields(V& v) {
    white.Fields(v);
    walk.Fields(v);
  }
  void Validate(const std::string& path, ConfigErrors* errors) const {
    white.Si(path, errors);
    walk.Si(path, errors);
  }
};

class OpenVinsNoise : public NoiseProcess {
 public:
  using Params = OpenVinsNoiseParams;
  OpenVinsNoise(double white, double walk, bool any_given)
      : white_(white), walk_(walk), any_given_(any_given) {}
  static absl::StatusOr<std::unique_ptr<OpenVinsNoise>> Create(const Params& p) {
    return std::make_unique<OpenVinsNoise>(p.white.Si("", nullptr), p.walk.Si("", nullptr),
                                           p.white.any_given() || p.walk.any_given());
  }
  nlohmann::json Report() const override {
    if (any_given_) return nlohmann::json::object();
    return {{"warning",
             absl::StrCat("neither a noise density nor a random walk given (e.g. "
                          "gyroscope_noise_density and gyroscope_random_walk), so it adds no "
                          "noise; ",
                          kNoDensityAdvice)}};
  }
  void Start(double dt, RandomStream*) override {
    white_scale_ = white_ / std::sqrt(dt);
    walk_step_ = walk_ * std::sqrt(dt);
    bias_.setZero();
  }
  void AddToSample(RandomStream* stream, Eigen::Vector3d* value, Eigen::Vector3d* bias) override {
    double n[3];
    stream->Normals(n, 3);
    for (int i = 0; i < 3; ++i) (*value)[i] = ((*value)[i] + bias_[i]) + white_scale_ * n[i];
    *bias += bias_;
  }
  void Propagate(RandomStream* stream) override {
    double n[3];
    stream->Normals(n, 3);
    for (int i = 0; i < 3; ++i) bias_[i] += walk_step_ * n[i];
  }

 private:
  double white_;
  double walk_;
  bool any_given_;
  double white_scale_ = 0.0;
  double walk_step_ = 0.0;
  Eigen::Vector3d bias_ = Eigen::Vector3d::Zero();
};

}  // namespace

VISIM_REGISTER_PLUGIN(
    NoiseProcess, OpenVinsNoise, "openvins",
    "OpenVINS's IMU noise: white noise + bias random walk, in its order of draws");

}  // namespace visim
