#ifndef VISIM_TRAJECTORY_POSE_FILE_H_
#define VISIM_TRAJECTORY_POSE_FILE_H_

#include <string>
#include <vector>

#include "Eigen/Core"
#include "Eigen/Geometry"
#include "absl/status/statusor.h"
#include "trajectory/time.h"

namespace visim {

// One recorded pose of the IMU frame in G.
struct StampedPose {
  TimeNs t = 0;
  Eigen::Quaterniond q_GI = Eigen::Quaterniond::Identity();  // unit, Hamilton
  Eigen::Vector3d p_GI = Eigen::Vector3d::Zero();
};

// Reads a TUM / OpenVINS pose file: `t x y z qx qy qz qw` per line, space separated, `#`
// comments, extra trailing columns ignored; `t` in seconds, parsed exactly to nanoseconds.
// Errors name the file and line: a non-finite value, a time that does not increase, a quaternion
// whose norm is off by more than 1e-3 (smaller defects are normalised), too few poses.
absl::StatusOr<std::vector<StampedPose>> ReadTumPoseFile(const std::string& path,
                                                         size_t min_poses = 2);

// Reads a EuRoC ground-truth CSV: `timestamp[ns], p_x, p_y, p_z, q_w, q_x, q_y, q_z, ...`, with
// the same checks.
absl::StatusOr<std::vector<StampedPose>> ReadEurocPoseFile(const std::string& path,
                                                           size_t min_poses = 2);

}  // namespace visim

#endif  // VISIM_TRAJECTORY_POSE_FILE_H_
