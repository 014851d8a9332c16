#ifndef VISIM_SIM_SINK_THREAD_H_
#define VISIM_SIM_SINK_THREAD_H_

// Output sinks on a thread of their own: formatting and writing the files (most of a run that
// writes them) then runs on the second core while the simulation goes on.
//
// The caller's OnImu / OnFrame / OnImage copy each event into a batch; full batches go through a
// short queue to the worker, which replays them to the sinks. The sinks see exactly the calls, in
// exactly the order, that they would see on the caller's thread, so the files are byte for byte
// the same. Memory is bounded: at most kQueuedBatches batches are in flight (the caller waits when
// the worker is that far behind), and batches are reused, so the steady state allocates nothing.
//
// The sinks are opened before and closed after (Finish()), on the caller's thread.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "imu/imu.h"
#include "rig/camera_rig.h"
#include "sim/camera_frame.h"
#include "sim/output_sink.h"

namespace visim {

class SinkThread {
 public:
  // `sinks` must be open and outlive this object.
  explicit SinkThread(std::vector<OutputSink*> sinks);
  // Finishes (if Finish() was not called).
  ~SinkThread();
  SinkThread(const SinkThread&) = delete;
  SinkThread& operator=(const SinkThread&) = delete;

  void OnImu(const ImuSample& sample);
  void OnFrame(const CameraFrame& frame);
  void OnImage(const CameraImage& image);

  // Returns once every event has reached the sinks and the worker has ended.
  void Finish();
  // The worker's CPU seconds (its formatting and writing), once Finish() has returned.
  double worker_cpu_s() const { return worker_cpu_s_; }

 private:
  // Events in call order: kind[i] says which list the i-th comes from.
  struct Batch {
    enum class Kind : uint8_t { kImu, kFrame, kImage };
    std::vector<Kind> kinds;
    std::vector<ImuSample> imu;
    // Each frame's observations pointer is set to its copy in `observations` when replayed (a
    // pointer taken earlier would move as that list grows).
    std::vector<CameraFrame> frames;
    // One vector per frame, reused batch after batch.
    std::vector<std::vector<CameraObservation>> observations;
    // Images with their pixels (and depth and flow) copied: rows packed, stride = row bytes.
    std::vector<CameraImage> images;
    std::vector<std::vector<uint8_t>> pixels;
    std::vector<std::vector<float>> depth, flow;

    void Clear();
    bool Full() const;
  };
  static constexpr size_t kQueuedBatches = 4;

  void Work();
  // Hands the current batch to the worker (waiting while kQueuedBatches are queued).
  void Flush();
  void Replay(const Batch& batch);

  std::vector<OutputSink*> sinks_;
  std::unique_ptr<Batch> current_;

  std::mutex mutex_;
  std::condition_variable queue_changed_;
  std::deque<std::unique_ptr<Batch>> queue_;   // to the worker, in order
  std::vector<std::unique_ptr<Batch>> spare_;  // back from the worker, for reuse
  bool done_ = false;                          // no more batches will come
  std::thread worker_;
  bool finished_ = false;
  double worker_cpu_s_ = 0.0;
};

}  // namespace visim

#endif  // VISIM_SIM_SINK_THREAD_H_
