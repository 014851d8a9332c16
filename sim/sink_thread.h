#ifndef VISIM_SIM_SINK_THREAD_H_
#define VISIM_SIM_SINK_THREAD_H_

// Output sinks on threads of their own: formatting and writing the files (most of a run that
// writes them) then runs on the other cores while the simulation goes on.
//
// The caller's OnImu / OnFrame / OnImage copy each event into a batch; full batches go through a
// short queue to the workers. The unit of work is a batch replayed to some of the parts of the
// sinks (OutputSink::Parts: e.g. the IMU file, the ground truth, one camera's features). A part
// replays the batches in order, on one worker at a time, so it sees exactly the calls, in exactly
// the order, that it would see on the caller's thread, and the files are byte for byte the same
// whichever worker ran which batch; different parts run on different workers at once. A free worker
// takes the parts furthest behind (its share of them), so the oldest batch is released first.
//
// Memory is bounded: at most kQueuedBatches batches are in flight (the caller waits when the
// slowest part is that far behind), and batches are reused, so the steady state allocates nothing.
// The sinks are opened before and closed after (Finish()), on the caller's thread.
//
// An exception a part throws on a worker is rethrown on the caller's thread, by the next call
// that hands a batch over or by Finish(), so that the run unwinds as for an exception of its
// own; the parts get no more events after it.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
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
  // `parts` must outlive this object; `workers` threads (at least 1) feed them.
  SinkThread(std::vector<EventSink*> parts, int workers);
  // Stops the workers (if Finish() was not called), rethrowing nothing.
  ~SinkThread();
  SinkThread(const SinkThread&) = delete;
  SinkThread& operator=(const SinkThread&) = delete;

  void OnImu(const ImuSample& sample);
  void OnFrame(const CameraFrame& frame);
  void OnImage(const CameraImage& image);

  // Returns once every event has reached the parts and the workers have ended; rethrows a part's
  // exception.
  void Finish();
  // The workers' CPU seconds (their formatting and writing), summed and of the busiest one, once
  // Finish() has returned. The busiest one's is the writing's share of the wall time when each
  // worker has a core of its own.
  double worker_cpu_s() const { return worker_cpu_s_; }
  double busiest_worker_cpu_s() const { return busiest_worker_cpu_s_; }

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
    size_t parts_left = 0;  // parts that have yet to replay it

    void Clear();
    bool Full() const;
  };
  // A part and how far it got: `next` is the sequence number of the next batch it replays.
  struct Part {
    EventSink* sink;
    uint64_t next = 0;
    bool busy = false;  // a worker is replaying a batch to it
  };
  static constexpr size_t kQueuedBatches = 4;

  void Work();
  // Claims work: of the free parts at the oldest batch any free part has yet to replay, this
  // worker's share (all of them for a lone worker), which it then replays together, event by
  // event, so that each event is read once while it is in the cache. False if there is none.
  bool NextJob(std::vector<Part*>* job);
  // Hands the current batch to the workers (waiting while kQueuedBatches are queued).
  void Flush();
  // Flush() and the workers joined; no exception.
  void Stop();
  // Rethrows the exception a worker caught from a part, if any.
  void RethrowWorkerException();
  static void Replay(const Batch& batch, const std::vector<Part*>& parts);

  std::vector<Part> parts_;
  std::unique_ptr<Batch> current_;

  std::mutex mutex_;
  std::condition_variable queue_changed_;
  // Queued batches in order, from sequence number first_queued_ on, until every part is done.
  std::deque<std::unique_ptr<Batch>> queue_;
  uint64_t first_queued_ = 0;
  std::vector<std::unique_ptr<Batch>> spare_;  // done, for reuse
  bool done_ = false;                          // no more batches will come
  std::exception_ptr worker_exception_;        // the first a part threw; it then gets nothing
  size_t worker_count_ = 1;
  std::vector<std::thread> workers_;
  size_t busy_workers_ = 0;    // replaying a batch
  std::vector<double> cpu_s_;  // per worker, written by it as it ends
  bool finished_ = false;
  double worker_cpu_s_ = 0.0;
  double busiest_worker_cpu_s_ = 0.0;
};

}  // namespace visim

#endif  // VISIM_SIM_SINK_THREAD_H_
