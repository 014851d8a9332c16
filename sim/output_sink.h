#ifndef VISIM_SIM_OUTPUT_SINK_H_
#define VISIM_SIM_OUTPUT_SINK_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "nlohmann/json.hpp"
#include "trajectory/time.h"
#include "trajectory/trajectory.h"

namespace visim {

struct ImuSample;
struct CameraFrame;

// A rendered camera image, delivered after the CameraFrame of the same camera and stamp. The
// pixels belong to the engine and are valid only during the call.
struct CameraImage {
  int camera_id = 0;
  TimeNs t_cam = 0;  // the frame's stamp on the camera clock, equal to its CameraFrame's
  int width = 0;
  int height = 0;
  int bits = 8;  // 8 (uint8_t pixels) or 16 (uint16_t pixels), one channel
  const void* pixels = nullptr;
  size_t stride_bytes = 0;  // bytes from one row to the next
  // The renderer's ground truth when its `depth` / `flow` are on, else null: width x height
  // depths [m] and (u, v) flows [px] to the next frame, row-major (render/image_renderer.h).
  const float* depth_m = nullptr;
  const float* flow_px = nullptr;
};

struct ImuParams;
struct CameraRigParams;
class FeatureMap;

// What a sink may read about the run it writes. Pointers are null for parts the scene lacks.
struct OutputContext {
  std::string dir;  // the (staging) output folder; write only below it
  const Trajectory* trajectory = nullptr;
  TimeRange simulated;  // first to last measurement time (IMU clock)
  // The first and last stamp any output writes: `simulated`, widened by the cameras' frames in
  // their own clocks (t_imu - time_offset_s), the first frame one period after the start.
  TimeRange stamps;
  const ImuParams* imu = nullptr;
  const CameraRigParams* cameras = nullptr;
  const FeatureMap* map = nullptr;       // complete before the first frame
  nlohmann::json calibration_true;       // {"imu": ..., "cameras": [...]}
  nlohmann::json calibration_perturbed;  // the same layout, perturbed (or equal to the true one)
};

// What receives a run's events, in time order: an output sink, or one part of a sink that writes
// its own files (OutputSink::Parts).
class EventSink {
 public:
  virtual ~EventSink() = default;

  virtual void OnImu(const ImuSample& sample) {}
  virtual void OnFrame(const CameraFrame& frame) {}
  // Only when the scene renders images: called once per rendered frame, after its OnFrame.
  virtual void OnImage(const CameraImage& image) {}
};

// An output format. The engine calls Open once, then OnImu / OnFrame in time order, then Close.
// Sinks buffer and report write errors from Close, so a hot loop need not check each call.
class OutputSink : public EventSink {
 public:
  static constexpr char kCategory[] = "output";
  static constexpr char kCategoryDescription[] =
      "dataset writers (EuRoC/ASL folder, TUM ground truth, calibration files)";

  virtual absl::Status Open(const OutputContext& context) = 0;
  // Where the events go: the parts of the sink that write independently of each other (each its
  // own files, no state in common), so that output threads can feed them at the same time
  // (sim/sink_thread.h). Each part gets every event, in order, from one thread at a time; the
  // sink's own OnImu / OnFrame / OnImage are called only if it is one of its parts. Asked once,
  // after Open; the parts live until Close. The default is the sink itself as its one part; a sink
  // that does nothing per event may return none.
  virtual std::vector<EventSink*> Parts() { return {this}; }
  // Finishes the files; adds what it wrote to `summary` (e.g. {"euroc": {"imu_rows": N}}).
  virtual absl::Status Close(nlohmann::json* summary) = 0;
};

}  // namespace visim

#endif  // VISIM_SIM_OUTPUT_SINK_H_
