#include "sim/run_budget.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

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
// Rendered frames held at once per camera: the one being rendered and those queued for writing
// (euroc_images' in_flight is 3 by default).
constexpr double kRenderedFramesInMemory = 4.0;

// What writing and holding one rendered frame of `pixels` pixels costs: the image (8 or 16 bit),
// and the depth (16-bit PNG) and flow (two 16-bit channels) when asked for, raw (PNG only
// shrinks them, so this is an upper estimate); in memory also the renderer's float radiance and
// the float depth and flow.
struct RenderedFrameBytes {
  double written = 0.0;
  double held = 0.0;
};
RenderedFrameBytes BytesPerRenderedFrame(const nlohmann::json& render, double pixels) {
  const nlohmann::json effects = render.value("effects", nlohmann::json::object());
  const double image = effects.is_object() && effects.value("bits", 8) == 16 ? 2.0 : 1.0;
  const bool depth = render.value("depth", false), flow = render.value("flow", false);
  RenderedFrameBytes bytes;
  bytes.written = pixels * (image + (depth ? 2.0 : 0.0) + (flow ? 4.0 : 0.0));
  bytes.held = pixels * (4.0 + image + (depth ? 4.0 : 0.0) + (flow ? 8.0 : 0.0));
  return bytes;
}

int64_t SamplesIn(double seconds, double rate_hz) {
  return static_cast<int64_t>(std::min(9e18, std::floor(seconds * rate_hz)));
}

}  // namespace

int ImageWriters(const SceneParams& scene) {
  int writers = 0;
  for (const auto& output : scene.outputs) {
    if (output.type() == "euroc_images") ++writers;
    if (output.type() == "rosbag" && !output.config.value("image_topic", std::string()).empty()) {
      ++writers;
    }
  }
  return writers;
}

std::string Gigabytes(double bytes) { return absl::StrFormat("%.3g GB", bytes / 1e9); }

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
  if (scene.render.has_value() && scene.cameras.has_value()) {
    // The cameras the renderer draws: those it names, or all.
    const nlohmann::json& render = scene.render->config;
    std::set<std::string> named;
    if (render.contains("cameras") && render["cameras"].is_array()) {
      for (const nlohmann::json& name : render["cameras"]) {
        if (name.is_string()) named.insert(name.get<std::string>());
      }
    }
    const int writers = ImageWriters(scene);
    const std::vector<CameraParams>& cameras = scene.cameras->cameras;
    for (size_t i = 0; i < cameras.size(); ++i) {
      const std::string name = cameras[i].NameAt(i);
      if (!named.empty() && named.count(name) == 0) continue;
      const nlohmann::json& lens = cameras[i].model.config;
      const double pixels = lens.value("width", 0.0) * lens.value("height", 0.0);
      const int64_t frames = SamplesIn(seconds, cameras[i].rate_hz.value_or(scene.camera_rate_hz));
      const RenderedFrameBytes bytes = BytesPerRenderedFrame(render, pixels);
      if (writers > 0) estimate.rendered_frames += frames;
      estimate.output_bytes += static_cast<double>(frames) * writers * bytes.written;
      estimate.memory_bytes += kRenderedFramesInMemory * bytes.held;
    }
  }
  return estimate;
}

absl::Status CheckRunBudget(const RunEstimate& estimate, const RunBudget& budget) {
  const bool output_over = estimate.output_bytes > budget.max_output_bytes;
  const bool memory_over = estimate.memory_bytes > budget.max_memory_bytes;
  if (!output_over && !memory_over) return absl::OkStatus();
  const std::string counts =
      absl::StrCat(estimate.imu_samples, " IMU samples, ", estimate.camera_frames,
                   " camera frames, up to ", estimate.observations_at_most, " observations",
                   estimate.rendered_frames > 0
                       ? absl::StrCat(", ", estimate.rendered_frames, " rendered images")
                       : std::string());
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
