#ifndef VISIM_TRAJECTORY_POSE_FILE_H_
#define VISIM_TRAJECTORY_POSE_FILE_H_

#include <string>
#include <vector>

#include "Eigen/Core"
#include "Eigen/Geometry"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "trajectory/time.h"

namespace visim {

// One recorded pose of the IMU frame in G.
struct StampedPose {
  TimeNs t = 0;
  Eigen::Quaterniond q_GI = Eigen::Quaterniond::Identity();  // unit, Hamilton
  Eigen::Vector3d p_GI = Eigen::Vector3d::Zero();
  int line = 0;  // 1-based line in the file it was read from (0: not from a file), for errors
};

// How strictly a pose file is read.
struct PoseFileOptions {
  size_t min_poses = 2;
  // Why min_poses are needed, for the message (e.g. what the caller builds from them); optional.
  std::string min_poses_reason;
  // A quaternion whose norm is off unit by more than this is an error naming its line. Defects
  // up to kSilentQuaternionNormError are rounding and are normalised silently; larger ones (up
  // to the tolerance) are normalised too, and the reader reports the worst.
  double quaternion_norm_tolerance = kSilentQuaternionNormError;
  static constexpr double kSilentQuaternionNormError = 1e-3;
};

// What a reader noticed in a file it accepted.
struct PoseFileNotes {
  int renormalised_count = 0;     // quaternions off unit by more than the silent bound
  double worst_norm_error = 0.0;  // largest | |q| - 1 | of the file
  int worst_norm_line = 0;        // its line
};

// The warning for a file `path` whose reader normalised quaternions beyond the silent bound
// (notes.renormalised_count > 0), naming the worst line; empty when it normalised none.
std::string NormalisedQuaternionsWarning(const std::string& path, const PoseFileNotes& notes);

// Reads a TUM / OpenVINS pose file: `t x y z qx qy qz qw` per line, space separated, `#`
// comments, extra trailing columns ignored; `t` in seconds, parsed exactly to nanoseconds.
// Errors name the file and line: a non-finite value, a time that does not increase, a quaternion
// whose norm is off by more than the tolerance (1e-3 by default; smaller defects are normalised),
// too few poses.
absl::StatusOr<std::vector<StampedPose>> ReadTumPoseFile(const std::string& path,
                                                         size_t min_poses = 2);

// Reads a EuRoC ground-truth CSV: `timestamp[ns], p_x, p_y, p_z, q_w, q_x, q_y, q_z, ...`, with
// the same checks.
absl::StatusOr<std::vector<StampedPose>> ReadEurocPoseFile(const std::string& path,
                                                           size_t min_poses = 2);

// A pose reader's quaternion check: InvalidArgument (without file and line, which the caller
// adds) when |q|'s defect | |q| - 1 | exceeds `tolerance`, naming the norm, the defect (visible
// when the norm rounds to 1) and, for a defect up to 0.1, the key that accepts it; else `q`
// divided by its norm, and a defect beyond the silent bound noted against `line` in `notes`.
absl::Status NormaliseQuaternion(double tolerance, int line, Eigen::Quaterniond* q,
                                 PoseFileNotes* notes);

// One or more ASCII digits and nothing else: a whole-number stamp (EuRoC's nanoseconds, or a TUM
// time in another unit).
bool IsWholeNumber(absl::string_view token);
// The same with an optional leading '-': an EuRoC stamp, which a trajectory with times before 0
// writes negative.
bool IsWholeNanoseconds(absl::string_view token);

// For a comma-separated line read as TUM: which format it looks like, as a clause to append to
// an error ("; the line is comma-separated ..."); empty for a line with fewer than 7 commas.
std::string CommaSeparatedHint(absl::string_view line);

// A byte order mark, which editors on Windows start UTF-8 files with; not part of the data.
inline constexpr absl::string_view kUtf8ByteOrderMark = "\xEF\xBB\xBF";

// Either format ("tum" or "euroc") with explicit options; `notes` (optional) receives what was
// noticed in an accepted file.
absl::StatusOr<std::vector<StampedPose>> ReadPoseFile(const std::string& path,
                                                      const std::string& format,
                                                      const PoseFileOptions& options,
                                                      PoseFileNotes* notes = nullptr);

}  // namespace visim

#endif  // VISIM_TRAJECTORY_POSE_FILE_H_
