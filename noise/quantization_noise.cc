// `quantization`: rounds every axis to the nearest multiple of the LSB (ties to even, the IEEE
// default rounding, so the result is the same everywhere).
#include <cmath>
#include <memory>

#include "noise/noise_process.h"

namespace visim {
namespace {

struct QuantizationParams {
  double lsb = 1e-4;
  template <typename V>
  void Fields(V& v) {
    v("lsb", lsb, Field().Positive().Doc("size of one least significant bit [rad/s] or [m/s^2]"));
  }
};

class QuantizationNoise : public NoiseProcess {
 public:
  using Params = QuantizationParams;
  explicit QuantizationNoise(double lsb) : lsb_(lsb) {}
  static absl::StatusOr<std::unique_ptr<QuantizationNoise>> Create(const Params& p) {
    return std::make_unique<QuantizationNoise>(p.lsb);
  }
  void Start(double, RandomStream*) override {}
  void AddToSample(RandomStream*, Eigen::Vector3d* value, Eigen::Vector3d*) override {
    for (int i = 0; i < 3; ++i) (*value)[i] = std::nearbyint((*value)[i] / lsb_) * lsb_;
  }

 private:
  double lsb_;
};

}  // namespace

VISIM_REGISTER_PLUGIN(NoiseProcess, QuantizationNoise, "quantization",
                      "rounds each axis to a multiple of the LSB");

}  // namespace visim
