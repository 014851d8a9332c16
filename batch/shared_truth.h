#ifndef VISIM_BATCH_SHARED_TRUTH_H_
#define VISIM_BATCH_SHARED_TRUTH_H_

// The shared layout of a Monte Carlo batch: what the seeds do not change is written once into
// `<batch>/shared/`, and every run folder links to it with relative symbolic links, so a run
// folder still reads as a whole dataset (every tool opens a link as the file it points to).
//
// Seed-independent, in shared/ (the batch's run 0 writes them; every run would write the same
// bytes): the pose and velocity columns of the EuRoC ground truth
// (mav0/state_groundtruth_estimate0/data.csv, its first 11 columns), the camera frame lists
// (mav0/cam<i>/data.csv), the cameras' sensor.yaml, the TUM ground truth, and the calibration
// folder unless the scene perturbs the calibration. Per run: the IMU samples, the biases
// (state_groundtruth_estimate0/biases.csv: the gyro and accelerometer random walks come from the
// measurement seed), the feature observations and the point cloud (the map comes from the
// state_init seed), imu0/sensor.yaml, a perturbed calibration, any other output (images, bags),
// summary.json, resolved_config.json and timing.json.
//
// shared/manifest.json lists every shared file with its size and CRC-32, so a shared file that
// went missing or changed is reported by name before a batch resumes or merges.

#include <atomic>
#include <string>

#include "absl/status/status.h"
#include "nlohmann/json.hpp"
#include "sim/scene.h"

namespace visim::batch {

inline constexpr char kSharedDirName[] = "shared";
inline constexpr char kSharedManifestName[] = "manifest.json";

// Which part of a scene's outputs a folder writes: the seed-independent files (the shared folder)
// or the rest (a run).
enum class OutputShare { kShared, kPerRun };

// Rewrites scene->outputs to write only that part. Shared files are written uncompressed (they
// are written once, and every reader of the ground truth opens them as they are).
void SelectOutputs(OutputShare share, SceneParams* scene);

// Makes sure `batch_dir`/shared holds the batch's shared files: an existing folder is verified
// (VerifySharedTruth); otherwise it is written from run 0 of `batch_scene` into a staging folder
// (`shared.partial-HOST-PID`) that is renamed into place complete with its manifest. Two processes
// racing here (Slurm array tasks) both write the same bytes; the first rename wins and the other
// verifies it. Stale staging folders of dead processes on this host are removed.
// `cancel` (when set, by a signal handler) stops the writing with Cancelled, its staging folder
// removed (RunOptions::cancel).
absl::Status EnsureSharedTruth(const nlohmann::json& batch_scene, const std::string& batch_dir,
                               const std::atomic<bool>* cancel = nullptr);

// Checks every file of `batch_dir`/shared/manifest.json: FailedPrecondition naming the first
// missing or changed one (and what to do about it).
absl::Status VerifySharedTruth(const std::string& batch_dir);

// Links every shared file into `run_dir` (a folder directly inside `batch_dir`, e.g. a run's
// staging folder) as a relative link `../shared/...`, where the run has no file of that path or
// one with the same bytes (then the copy is replaced by the link), and names them in the run's
// `summary` ("shared_files").
absl::Status LinkSharedFiles(const std::string& batch_dir, const std::string& run_dir,
                             nlohmann::json* summary);

}  // namespace visim::batch

#endif  // VISIM_BATCH_SHARED_TRUTH_H_
