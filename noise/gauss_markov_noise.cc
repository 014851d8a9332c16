// `gauss_markov`: a first-order Gauss-Markov bias (bias instability) with correlation time tau
// and steady-state standard deviation sigma, discretised exactly:
//   b[k+1] = phi b[k] + sigma sqrt(1 - phi^2) n,   phi = exp(-dt / tau),
//   1 - phi^2 = -expm1(-2 dt / tau).
// expm1 keeps the driving variance exact when tau >> dt, where 1 - phi*phi would cancel to
// nothing (at tau / dt = 1e15 the process must still behave as a random walk of density
// sigma sqrt(2 / tau)); for tau << dt, phi underflows to 0 and the bias is white of std sigma.
#include <cmath>
#include <memory>
#include <optional>

#include "noise/noise_process.h"
#include "noise/units.h"

namespace visim {
namespace {

struct GaussMarkovParams {
  double sigma = 0.0;  // steady-state std [rad/s] or [m/s^2]
  std::optional<double> bias_instability_deg_per_h;
  double tau = 100.0;  // correlation time [s]
  bool stationary_start = true;
  template <typename V>
  void Fields(V& v) {
    v("sigma", sigma, Field().NonNegative().Doc("steady-state standard deviation of the bias"));
    v("bias_instability_deg_per_h", bias_instability_deg_per_h,
      Field().NonNegative().Doc("datasheet bias instability [deg/h], used as sigma"));
    v("tau", tau, Field().Positive().Doc("correlation time [s]"));
    v("stationary_start", stationary_start,
      Field().Doc("draw the first bias from the steady state (else start at zero)"));
  }
  double SigmaSi(const std::string& path, ConfigErrors* errors) const {
    return ResolveAlternatives(
        path, "sigma", sigma,
        {{"bias_instability_deg_per_h", &bias_instability_deg_per_h, kDegPerHourToRadPerSecond}},
        errors);
  }
  void Validate(const std::string& path, ConfigErrors* errors) const { SigmaSi(path, errors); }
};

class GaussMarkovNoise : public NoiseProcess {
 public:
  using Params = GaussMarkovParams;
  GaussMarkovNoise(double sigma, double tau, bool stationary_start)
      : sigma_(sigma), tau_(tau), stationary_start_(stationary_start) {}
  static absl::StatusOr<std::unique_ptr<GaussMarkovNoise>> Create(const Params& p) {
    return std::make_unique<GaussMarkovNoise>(p.SigmaSi("", nullptr), p.tau, p.stationary_start);
  }
  void Start(double dt, RandomStream* stream) override {
    phi_ = std::exp(-dt / tau_);
    drive_ = sigma_ * std::sqrt(-std::expm1(-2.0 * dt / tau_));
    for (int i = 0; i < 3; ++i) bias_[i] = stationary_start_ ? sigma_ * stream->Normal() : 0.0;
  }
  void AddToSample(RandomStream*, Eigen::Vector3d* value, Eigen::Vector3d* bias) override {
    *value += bias_;
    *bias += bias_;
  }
  void Propagate(RandomStream* stream) override {
    double n[3];
    stream->Normals(n, 3);
    for (int i = 0; i < 3; ++i) bias_[i] = phi_ * bias_[i] + drive_ * n[i];
  }

 private:
  double sigma_;
  double tau_;
  bool stationary_start_;
  double phi_ = 0.0;
  double drive_ = 0.0;
  Eigen::Vector3d bias_ = Eigen::Vector3d::Zero();
};

}  // namespace

VISIM_REGISTER_PLUGIN(NoiseProcess, GaussMarkovNoise, "gauss_markov",
                      "first-order Gauss-Markov bias (exact discretisation, any tau / dt)");

}  // namespace visim
