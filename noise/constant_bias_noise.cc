// `constant_bias`: a turn-on bias, either given or drawn once per run (N(0, sigma^2) per axis,
// from the measurement stream when the IMU starts).
#include <memory>
#include <optional>

#include "noise/noise_process.h"

namespace visim {
namespace {

struct ConstantBiasParams {
  std::optional<Eigen::Vector3d> value;
  double sigma = 0.0;
  template <typename V>
  void Fields(V& v) {
    v("value", value, Field().Doc("the bias of each axis (instead of sigma)"));
    v("sigma", sigma, Field().NonNegative().Doc("std of the bias drawn once per run"));
  }
  void Validate(const std::string& path, ConfigErrors* errors) const {
    if (value.has_value() && sigma != 0.0) {
      errors->Add(path, "give either \"value\" or \"sigma\", not both");
    }
  }
};

class ConstantBiasNoise : public NoiseProcess {
 public:
  using Params = ConstantBiasParams;
  explicit ConstantBiasNoise(const Params& p) : params_(p) {}
  static absl::StatusOr<std::unique_ptr<ConstantBiasNoise>> Create(const Params& p) {
    return std::make_unique<ConstantBiasNoise>(p);
  }
  void Start(double, RandomStream* stream) override {
    if (params_.value.has_value()) {
      bias_ = *params_.value;
    } else {
      for (int i = 0; i < 3; ++i)
        bias_[i] = params_.sigma == 0.0 ? 0.0 : params_.sigma * stream->Normal();
    }
  }
  void AddToSample(RandomStream*, Eigen::Vector3d* value, Eigen::Vector3d* bias) override {
    *value += bias_;
    *bias += bias_;
  }

 private:
  Params params_;
  Eigen::Vector3d bias_ = Eigen::Vector3d::Zero();
};

}  // namespace

VISIM_REGISTER_PLUGIN(NoiseProcess, ConstantBiasNoise, "constant_bias",
                      "turn-on bias, given or drawn once per run");

}  // namespace visim
