#ifndef VISIM_SIM_OUTPUT_SINK_H_
#define VISIM_SIM_OUTPUT_SINK_H_

#include <string>

#include "absl/status/status.h"
#include "nlohmann/json.hpp"
#include "trajectory/time.h"
#include "trajectory/trajectory.h"

namespace visim {

struct ImuSample;
struct CameraFrame;
struct ImuParams;
struct CameraRigParams;
class FeatureMap;

// What a sink may read about the run it writes. Pointers are null for parts the scene lacks.
struct OutputContext {
  std::string dir;  // the (staging) output folder; write only below it
  const Trajectory* trajectory = nullptr;
  TimeRange simulated;  // first to last measurement time (IMU clock)
  const ImuParams* imu = nullptr;
  const CameraRigParams* cameras = nullptr;
  const FeatureMap* map = nullptr;       // complete before the first frame
  nlohmann::json calibration_true;       // {"imu": ..., "cameras": [...]}
  nlohmann::json calibration_perturbed;  // the same layout, perturbed (or equal to the true one)
};

// An output format. The engine calls Open once, then OnImu / OnFrame in time order, then Close.
// Sinks buffer and report write errors from Close, so a hot loop need not check each call.
class OutputSink {
 public:
  static constexpr char kCategory[] = "output";
  static constexpr char kCategoryDescription[] =
      "dataset writers (EuRoC/ASL folder, TUM ground truth, calibration files)";

  virtual ~OutputSink() = default;

  virtual absl::Status Open(const OutputContext& context) = 0;
  virtual void OnImu(const ImuSample& sample) {}
  virtual void OnFrame(const CameraFrame& frame) {}
  // Finishes the files; adds what it wrote to `summary` (e.g. {"euroc": {"imu_rows": N}}).
  virtual absl::Status Close(nlohmann::json* summary) = 0;
};

}  // namespace visim

#endif  // VISIM_SIM_OUTPUT_SINK_H_
