// `random_walk`: a bias driven by white noise of density sigma_b, stepped by sigma_b * sqrt(dt).
#include <cmath>
#include <memory>

#include "absl/strings/str_cat.h"
#include "noise/noise_process.h"
#include "noise/units.h"

namespace visim {
namespace {

struct RandomWalkParams {
  RandomWalkKeys density;
  Eigen::Vector3d initial = Eigen::Vector3d::Zero();
  template <typename V>
  void Fields(V& v) {
    density.Fields(v);
    v("initial", initial, Field().Doc("bias at the first sample"));
  }
  void Validate(const std::string& path, ConfigErrors* errors) const { density.Si(path, errors); }
};

class RandomWalkNoise : public NoiseProcess {
 public:
  using Params = RandomWalkParams;
  RandomWalkNoise(double density, const Eigen::Vector3d& initial, bool adds_nothing)
      : density_(density), bias_(initial), adds_nothing_(adds_nothing) {}
  static absl::StatusOr<std::unique_ptr<RandomWalkNoise>> Create(const Params& p) {
    return std::make_unique<RandomWalkNoise>(p.density.Si("", nullptr), p.initial,
                                             !p.density.any_given() && p.initial.isZero());
  }
  nlohmann::json Report() const override {
    if (!adds_nothing_) return nlohmann::json::object();
    return {{"warning", absl::StrCat("no random_walk (or another of its keys) and no initial "
                                     "bias given, so it adds nothing; ",
                                     kNoDensityAdvice)}};
  }
  void Start(double dt, RandomStream*) override { step_ = density_ * std::sqrt(dt); }
  void AddToSample(RandomStream*, Eigen::Vector3d* value, Eigen::Vector3d* bias) override {
    *value += bias_;
    *bias += bias_;
  }
  void Propagate(RandomStream* stream) override {
    double n[3];
    stream->Normals(n, 3);
    for (int i = 0; i < 3; ++i) bias_[i] += step_ * n[i];
  }

 private:
  double density_;
  Eigen::Vector3d bias_;
  bool adds_nothing_;
  double step_ = 0.0;
};

}  // namespace

VISIM_REGISTER_PLUGIN(NoiseProcess, RandomWalkNoise, "random_walk",
                      "bias random walk of a diffusion density (sigma_b * sqrt(dt) per step)");

}  // namespace visim
