#ifndef VISIM_SIM_RUN_BUDGET_H_
#define VISIM_SIM_RUN_BUDGET_H_

// An estimate, made before a run starts, of what it will write and hold in memory, so a scene
// that would fill the disk (an IMU at 1e5 Hz for a day) is refused with the figures instead of
// running for hours.

#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "sim/scene.h"
#include "trajectory/time.h"

namespace visim {

struct RunEstimate {
  int64_t imu_samples = 0;
  int64_t camera_frames = 0;         // over all cameras
  int64_t observations_at_most = 0;  // camera_frames x num_pts
  int64_t rendered_frames = 0;       // images written (frames of the rendered cameras)
  double output_bytes = 0.0;         // upper estimate of the dataset files
  double memory_bytes = 0.0;         // per-frame buffers held for the run (map excluded)
};

// Limits a run must stay under; a tool raises them with its --max_output_gb / --max_memory_gb.
struct RunBudget {
  double max_output_bytes = 20e9;
  double max_memory_bytes = 8e9;
};

// Counts and sizes of simulating `scene` over [start, end].
RunEstimate EstimateRun(const SceneParams& scene, TimeNs start, TimeNs end);

// "0.12 GB": bytes as the limits' messages give them (three significant digits).
std::string Gigabytes(double bytes);

// The outputs that write each rendered frame: euroc_images, and a rosbag with an image topic.
int ImageWriters(const SceneParams& scene);

// InvalidArgument, with the estimate in the message, when the estimate exceeds a limit.
absl::Status CheckRunBudget(const RunEstimate& estimate, const RunBudget& budget);

}  // namespace visim

#endif  // VISIM_SIM_RUN_BUDGET_H_
