#ifndef VISIM_NOISE_NOISE_PROCESS_H_
#define VISIM_NOISE_NOISE_PROCESS_H_

// IMU error processes, composable per channel (gyro, accel) as an ordered list in JSON:
//   "gyro_noise": [{"type": "openvins", "noise_density": 1.6968e-4, "random_walk": 1.9393e-5},
//                  {"type": "saturation", "range": 34.9}]
//
// Each sample goes through two phases, so that a chain of per-channel processes reproduces the
// order of draws of a simulator that interleaves channels (OpenVINS: gyro white x3, accel white
// x3, gyro bias step x3, accel bias step x3, all from one measurement stream):
//   1. AddToSample: every process of the gyro chain, then of the accel chain, corrupts the
//      current sample (and adds its bias part to the true-bias ground truth);
//   2. Propagate: every process of the gyro chain, then of the accel chain, advances its state
//      to the next sample.
// This order forces one call per process and sample (a per-process batch over many samples
// would reorder the draws of the shared stream); the calls are a handful per sample.
//
// Units are continuous-time densities (rad/s/sqrt(Hz), m/s^2/sqrt(Hz), rad/s^2/sqrt(Hz), ...),
// discretised with the sample interval dt: white sigma / sqrt(dt), random walk sigma * sqrt(dt).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "nlohmann/json.hpp"
#include "noise/random_stream.h"
#include "plugins/registry.h"

namespace visim {

class NoiseProcess {
 public:
  static constexpr char kCategory[] = "imu_noise";
  static constexpr char kCategoryDescription[] =
      "IMU error processes (white noise, bias random walk, Gauss-Markov, quantization, ...)";

  virtual ~NoiseProcess() = default;

  // Called once before the first sample with the sample interval [s]. A process may draw its
  // initial state here (e.g. a turn-on bias) from `stream`, the channel's measurement stream.
  virtual void Start(double dt, RandomStream* stream) = 0;

  // Phase 1: corrupts the three axes of this sample in place. A process whose error is a bias
  // (state that an estimator would track) also adds it to `bias`, the ground-truth bias.
  virtual void AddToSample(RandomStream* stream, Eigen::Vector3d* value, Eigen::Vector3d* bias) = 0;

  // Phase 2: advances the process state to the next sample. Stateless processes do nothing.
  virtual void Propagate(RandomStream* stream) {}

  // Run statistics worth reporting (e.g. {"clipped_samples": 12}); empty for most processes.
  // A "warning" string in it is passed on to the run's warnings with the process's JSON path
  // (e.g. a white noise given no density, which adds nothing).
  virtual nlohmann::json Report() const { return nlohmann::json::object(); }
};

// An ordered list of processes applied to one channel (three axes).
class NoiseChain {
 public:
  NoiseChain() = default;
  explicit NoiseChain(std::vector<std::unique_ptr<NoiseProcess>> processes)
      : processes_(std::move(processes)) {}

  // Builds each process from its (already resolved) config; errors name `path[i]`.
  static absl::StatusOr<NoiseChain> Create(absl::Span<const PluginSpec<NoiseProcess>> specs,
                                           const std::string& path);

  void Start(double dt, RandomStream* stream) {
    for (auto& p : processes_) p->Start(dt, stream);
  }
  void AddToSample(RandomStream* stream, Eigen::Vector3d* value, Eigen::Vector3d* bias) {
    for (auto& p : processes_) p->AddToSample(stream, value, bias);
  }
  void Propagate(RandomStream* stream) {
    for (auto& p : processes_) p->Propagate(stream);
  }
  // One entry per process: {"type": ..., plus its Report()}.
  nlohmann::json Report(absl::Span<const PluginSpec<NoiseProcess>> specs) const;

  size_t size() const { return processes_.size(); }
  NoiseProcess& process(size_t i) { return *processes_[i]; }

 private:
  std::vector<std::unique_ptr<NoiseProcess>> processes_;
};

}  // namespace visim

#endif  // VISIM_NOISE_NOISE_PROCESS_H_
