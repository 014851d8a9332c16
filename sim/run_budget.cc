#include "sim/run_budget.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace visim {
namespace {

// Bytes per written record, rounded up from the longest lines the sinks write: an IMU sample
// is a line of data.csv plus one of the ground-truth state (about 320 bytes with shortest
// round-trip numbers); an observation is one features.csv line; a frame one data.csv line.
constexpr double kBytesPerImuSample = 400.0;
constexpr double kBytesPerObservation = 100.0;
constexpr double kBytesPerFrame = 40.0;
// Memory per frame held for the run: the lookahead's stamp list and its visibility results.
constexpr double kMemoryPerFrame = 64.0;

int64_t SamplesIn(double seconds, double rate_hz) {
  return static_cast<int64_t>(std::min(9e18, std::floor(seconds * rate_hz)));
}

std::string Gigabytes(double bytes) { return absl::StrFormat("%.3g GB", bytes / 1e9); }

}  // namespace

RunEstimate EstimateRun(const SceneParams& scene, TimeNs start, TimeNs end) {
  RunEstimate estimate;
  const double seconds = std::max(0.0, NanosToSeconds(end) - NanosToSeconds(start));
  if (scene.imu.has_value()) estimate.imu_samples = SamplesIn(seconds, scene.imu->rate_hz);
  if (scene.cameras.has_value()) {
    for (const CameraParams& camera : scene.cameras->cameras) {
      estimate.camera_frames += SamplesIn(seconds, camera.rate_hz.value_or(scene.camera_rate_hz));
    }
    estimate.observations_at_most = static_cast<int64_t>(
        std::min(9e18, static_cast<double>(estimate.camera_frames) * scene.cameras->num_pts));
  }
  estimate.output_bytes = estimate.imu_samples * kBytesPerImuSample +
                          estimate.camera_frames * kBytesPerFrame +
                          estimate.observations_at_most * kBytesPerObservation;
  estimate.memory_bytes = estimate.camera_frames * kMemoryPerFrame;
  return estimate;
}

absl::Status CheckRunBudget(const RunEstimate& estimate, const RunBudget& budget) {
  const bool output_over = estimate.output_bytes > budget.max_output_bytes;
  const bool memory_over = estimate.memory_bytes > budget.max_memory_bytes;
  if (!output_over && !memory_over) return absl::OkStatus();
  const std::string counts =
      absl::StrCat(estimate.imu_samples, " IMU samples, ", estimate.camera_frames,
                   " camera frames, up to ", estimate.observations_at_most, " observations");
  if (output_over) {
    return absl::InvalidArgumentError(absl::StrCat(
        "the run would write about ", Gigabytes(estimate.output_bytes), " (", counts,
        "), over the limit of ", Gigabytes(budget.max_output_bytes),
        ": shorten duration_s, lower the rates, or raise the limit (--max_output_gb)"));
  }
  return absl::InvalidArgumentError(
      absl::StrCat("the run would hold about ", Gigabytes(estimate.memory_bytes), " in memory (",
                   counts, "), over the limit of ", Gigabytes(budget.max_memory_bytes),
                   ": shorten duration_s, lower the rates, or raise the limit (--max_memory_gb)"));
}

}  // namespace visim
