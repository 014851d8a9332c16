#ifndef VISIM_READER_VISIM_FOLDER_H_
#define VISIM_READER_VISIM_FOLDER_H_

// The reference reader of a visim output folder for an estimator's file-based runner: the IMU
// samples and the camera frames in time order on the IMU clock, frames of several cameras taken
// at the same IMU time joined into one event (the stereo join: a camera's stamp plus its
// time_offset_s is its IMU-clock time), and the true state that initialises an estimator (the
// ground-truth row at the first IMU stamp). tools/visim_reader.py is the same in Python.
//
//   absl::StatusOr<VisimFolder> run = ReadVisimFolder("visim_out");
//   run->Replay([](const ImuRecord& imu) { ... }, [](const FrameEvent& frames) { ... });

#include <cstdint>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "Eigen/Geometry"
#include "absl/status/statusor.h"

namespace visim {

struct ImuRecord {
  int64_t t_ns = 0;
  Eigen::Vector3d w = Eigen::Vector3d::Zero();  // [rad/s]
  Eigen::Vector3d a = Eigen::Vector3d::Zero();  // [m/s^2]
};

struct FeatureRecord {
  uint64_t id = 0;
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();  // noisy pixel
};

struct FrameRecord {
  int camera = 0;
  int64_t stamp_ns = 0;  // on the camera's clock, as in mav0/cam<i>/data.csv
  std::vector<FeatureRecord> features;
};

// The frames of every camera taken at one IMU-clock time, in camera order.
struct FrameEvent {
  int64_t t_imu_ns = 0;
  std::vector<FrameRecord> frames;
};

struct TrueStateRecord {
  int64_t t_ns = 0;
  Eigen::Vector3d p_GI = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_GI = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_GI = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();
};

struct VisimFolder {
  std::vector<ImuRecord> imu;                // time order
  std::vector<FrameEvent> frame_events;      // time order
  std::vector<TrueStateRecord> groundtruth;  // one per IMU sample

  // The ground truth at the first IMU stamp; NotFound without IMU or ground truth there.
  absl::StatusOr<TrueStateRecord> InitialState() const;

  // Calls on_imu(const ImuRecord&) and on_frames(const FrameEvent&) in time order, the IMU
  // sample first at equal times (as visim::Simulator::Next hands them out).
  template <typename OnImu, typename OnFrames>
  void Replay(OnImu on_imu, OnFrames on_frames) const {
    size_t i = 0, j = 0;
    while (i < imu.size() || j < frame_events.size()) {
      if (j == frame_events.size() || (i < imu.size() && imu[i].t_ns <= frame_events[j].t_imu_ns)) {
        on_imu(imu[i++]);
      } else {
        on_frames(frame_events[j++]);
      }
    }
  }
};

// Reads mav0/imu0/data.csv, mav0/state_groundtruth_estimate0/data.csv and, for every
// mav0/cam<i>/, its data.csv (every frame), features.csv and sensor.yaml (time_offset_s). A
// missing IMU or camera folder is simply absent; a malformed file is InvalidArgument naming
// file:line.
absl::StatusOr<VisimFolder> ReadVisimFolder(const std::string& dir);

}  // namespace visim

#endif  // VISIM_READER_VISIM_FOLDER_H_
