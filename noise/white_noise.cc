// `white`: zero-mean white noise of density sigma, discretised as sigma / sqrt(dt).
#include <cmath>
#include <memory>

#include "absl/strings/str_cat.h"
#include "noise/noise_process.h"
#include "noise/units.h"

namespace visim {
namespace {

struct WhiteNoiseParams {
  WhiteDensityKeys density;
  template <typename V>
  void Fields(V& v) {
    density.Fields(v);
  }
  void Validate(const std::string& path, ConfigErrors* errors) const { density.Si(path, errors); }
};

class WhiteNoise : public NoiseProcess {
 public:
  using Params = WhiteNoiseParams;
  WhiteNoise(double density, bool density_given)
      : density_(density), density_given_(density_given) {}
  static absl::StatusOr<std::unique_ptr<WhiteNoise>> Create(const Params& p) {
    return std::make_unique<WhiteNoise>(p.density.Si("", nullptr), p.density.any_given());
  }
  nlohmann::json Report() const override {
    if (density_given_) return nlohmann::json::object();
    return {{"warning", absl::StrCat("no noise_density (or another of its keys) given, so it adds "
                                     "no noise; ",
                                     kNoDensityAdvice)}};
  }
  void Start(double dt, RandomStream*) override { scale_ = density_ / std::sqrt(dt); }
  void AddToSample(RandomStream* stream, Eigen::Vector3d* value, Eigen::Vector3d*) override {
    double n[3];
    stream->Normals(n, 3);
    for (int i = 0; i < 3; ++i) (*value)[i] += scale_ * n[i];
  }

 private:
  double density_;
  bool density_given_;
  double scale_ = 0.0;
};

}  // namespace

VISIM_REGISTER_PLUGIN(NoiseProcess, WhiteNoise, "white",
                      "white noise of a continuous-time density (sigma / sqrt(dt) per sample)");

}  // namespace visim
