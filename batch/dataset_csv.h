#ifndef VISIM_BATCH_DATASET_CSV_H_
#define VISIM_BATCH_DATASET_CSV_H_

// Readers of the EuRoC files a run writes (sim/outputs/euroc_output.cc), so the report scores
// what visim wrote, not what it holds in memory. Errors name the file and line.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "Eigen/Geometry"
#include "absl/status/statusor.h"
#include "trajectory/time.h"

namespace visim::batch {

struct ImuRecord {  // mav0/imu0/data.csv
  TimeNs t = 0;
  Eigen::Vector3d w = Eigen::Vector3d::Zero();  // [rad/s]
  Eigen::Vector3d a = Eigen::Vector3d::Zero();  // [m/s^2]
};

struct GroundTruthRecord {  // mav0/state_groundtruth_estimate0/data.csv
  TimeNs t = 0;
  Eigen::Vector3d p_GI = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_GI = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_G = Eigen::Vector3d::Zero();
  Eigen::Vector3d bias_gyro = Eigen::Vector3d::Zero();
  Eigen::Vector3d bias_accel = Eigen::Vector3d::Zero();
};

struct FeatureRecord {  // mav0/cam<i>/features.csv
  TimeNs t_cam = 0;     // frame stamp on the camera clock
  int64_t id = 0;
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();
  Eigen::Vector2d uv_true = Eigen::Vector2d::Zero();
};

absl::StatusOr<std::vector<ImuRecord>> ReadImuCsv(const std::string& path);
absl::StatusOr<std::vector<GroundTruthRecord>> ReadGroundTruthCsv(const std::string& path);
absl::StatusOr<std::vector<FeatureRecord>> ReadFeaturesCsv(const std::string& path);
// mav0/pointcloud0/data.csv: id -> p_G.
absl::StatusOr<std::map<int64_t, Eigen::Vector3d>> ReadPointCloudCsv(const std::string& path);

}  // namespace visim::batch

#endif  // VISIM_BATCH_DATASET_CSV_H_
