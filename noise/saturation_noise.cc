// `saturation`: clips every axis to [-range, range] and counts what it clipped.
#include <cstdint>
#include <memory>

#include "noise/noise_process.h"

namespace visim {
namespace {

struct SaturationParams {
  double range = 1000.0;
  template <typename V>
  void Fields(V& v) {
    v("range", range, Field().Positive().Doc("measurement range, symmetric [rad/s] or [m/s^2]"));
  }
};

class SaturationNoise : public NoiseProcess {
 public:
  using Params = SaturationParams;
  explicit SaturationNoise(double range) : range_(range) {}
  static absl::StatusOr<std::unique_ptr<SaturationNoise>> Create(const Params& p) {
    return std::make_unique<SaturationNoise>(p.range);
  }
  void Start(double, RandomStream*) override {
    clipped_samples_ = 0;
    clipped_values_ = 0;
  }
  void AddToSample(RandomStream*, Eigen::Vector3d* value, Eigen::Vector3d*) override {
    int clipped = 0;
    for (int i = 0; i < 3; ++i) {
      double& v = (*value)[i];
      if (v > range_) {
        v = range_;
        ++clipped;
      } else if (v < -range_) {
        v = -range_;
        ++clipped;
      }
    }
    clipped_values_ += clipped;
    clipped_samples_ += clipped > 0;
  }
  nlohmann::json Report() const override {
    return {{"clipped_samples", clipped_samples_}, {"clipped_values", clipped_values_}};
  }

 private:
  double range_;
  int64_t clipped_samples_ = 0;  // samples with at least one axis clipped
  int64_t clipped_values_ = 0;   // axis values clipped
};

}  // namespace

VISIM_REGISTER_PLUGIN(NoiseProcess, SaturationNoise, "saturation",
                      "clips each axis to the measurement range and counts clipped samples");

}  // namespace visim
