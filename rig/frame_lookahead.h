#ifndef VISIM_RIG_FRAME_LOOKAHEAD_H_
#define VISIM_RIG_FRAME_LOOKAHEAD_H_

// The visibility of a camera's upcoming frames, computed on a second thread.
//
// A frame's visible points depend only on its pose and the map, not on earlier frames (the
// selection, the track state and the noise do, and stay on the caller's thread). So a worker can
// run the visibility queries of the frames to come while the caller selects and draws noise for
// the current one: on two cores the camera step then costs about the larger of the two parts
// instead of their sum. The results are the same points in the same order as an inline query
// gives, so outputs do not change.
//
// A ring of kSlots frames, consumed by the caller in order: the worker runs at most kSlots frames
// ahead. Each frame is claimed by one of the two threads (an atomic counter): a frame the worker
// has not started when the caller needs it, the caller computes itself with its own query rather
// than wait (when the two parts take about as long, neither thread then idles on the other);
// while the worker computes the frame the caller needs, the caller computes the next frame
// neither has begun. The worker, on a full ring, sleeps until the caller frees half of it
// (frame_lookahead.cc).

#include <time.h>

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "Eigen/Core"
#include "absl/types/span.h"
#include "camera/camera_model.h"
#include "features/feature_map.h"
#include "features/visibility.h"
#include "trajectory/time.h"
#include "trajectory/trajectory.h"

namespace visim {

class FrameLookahead {
 public:
  struct Frame {
    TimeNs t_cam = 0;
    bool has_pose = false;  // false when the trajectory has no pose at the frame's time
    // The visible points are the first num_visible of buffer, whose size is a capacity (see
    // VisibilityQuery::FindInto).
    std::vector<VisiblePoint> buffer;
    size_t num_visible = 0;
    // What the trajectory or the lens (a user plugin's) threw computing it on the worker, for
    // Take() to rethrow on the caller's thread.
    std::exception_ptr exception;
    absl::Span<const VisiblePoint> visible() const { return {buffer.data(), num_visible}; }
  };

  // Starts the worker on the frames stamped `stamps` (camera clock, increasing), each observed at
  // IMU time stamp + time_offset_ns with the camera at (R_IC, p_IC) on the IMU, through a query
  // like `like` (its camera and limits; the caller may go on using `like`). The camera,
  // trajectory and map must outlive this object and stay unchanged. The buffers are allocated
  // here for `expected_visible` points a frame (frames with more grow them).
  FrameLookahead(const VisibilityQuery& like, const Eigen::Matrix3d& R_IC,
                 const Eigen::Vector3d& p_IC, TimeNs time_offset_ns, std::vector<TimeNs> stamps,
                 const Trajectory* trajectory, const FeatureMap* map, size_t expected_visible);
  // Stops the worker and waits for it.
  ~FrameLookahead();
  FrameLookahead(const FrameLookahead&) = delete;
  FrameLookahead& operator=(const FrameLookahead&) = delete;

  // The frame stamped t_cam, or null when t_cam is not among the frames still ahead. Frames
  // before t_cam are dropped. A frame the worker has not started is computed here with `helper`,
  // the caller's own query of this camera (same limits); one in progress is waited for. Valid
  // until Release(). Rethrows what computing the frame threw.
  const Frame* Take(TimeNs t_cam, VisibilityQuery* helper);
  // Done with the frame Take() returned: its slot goes back to the worker.
  void Release();

  const Trajectory* trajectory() const { return trajectory_; }
  const FeatureMap* map() const { return map_; }

  // CPU seconds the worker thread has used so far (queries and waiting), for timing.json.
  double WorkerCpuSeconds() const;

 private:
  static constexpr size_t kSlots = 32;
  void Work();
  // Frame k's pose and visible points, with `query`, into `frame`.
  void Compute(size_t k, VisibilityQuery* query, Frame* frame) const;
  // Frame k (claimed by the calling thread) computed into its slot and marked ready for the
  // caller; the worker's frames and those the caller computes ahead of its own.
  void ComputeReady(size_t k, VisibilityQuery* query);
  // Caller: makes frame k (= next_) ready in its slot: the worker's result, or computed here with
  // `helper` if the worker has not claimed it (`compute` false: a skipped frame, claimed only).
  void AwaitOrClaim(size_t k, bool compute, VisibilityQuery* helper);
  // Caller, while the worker computes frame k: claims and computes the first frame after k
  // neither thread has begun, if its slot is free. False when there is none.
  bool ComputeUnclaimedAfter(size_t k, VisibilityQuery* helper);
  // Worker: returns once frame k has a free slot (or on stop); on a full ring it sleeps until
  // half of it is free.
  void WaitForFreeSlot(size_t k);
  // Caller: gives slot next_ - 1 back (consumed_ = next_) and wakes a sleeping worker.
  void FreeSlot();
  void WakeWorker();

  // Each group below that one thread writes while the other reads starts a cache line of its
  // own: a line holding fields of both threads' hot paths travels between the cores at every
  // write (the lookahead's handoffs cost several percent of a run that way).
  static constexpr size_t kCacheLine = 64;

  // Read by both threads, written only by the constructor.
  Eigen::Matrix3d R_IC_;
  Eigen::Vector3d p_IC_;
  TimeNs time_offset_ns_;
  std::vector<TimeNs> stamps_;
  const Trajectory* trajectory_;
  const FeatureMap* map_;

  // The worker's own: its query (its buffers and its cached cells) and its last reading of
  // consumed_.
  alignas(kCacheLine) VisibilityQuery query_;
  size_t consumed_seen_ = 0;

  // Frame k lives in slots_[k % kSlots], ready once its `ready` holds k + 1 (release; the reader
  // acquires).
  struct alignas(kCacheLine) Slot {
    Frame frame;
    std::atomic<size_t> ready{0};
  };
  Slot slots_[kSlots];
  // Frames [0, claimed_) have been taken by one of the threads. Frames [0, consumed_) the caller
  // is done with, so their slots may be written again.
  alignas(kCacheLine) std::atomic<size_t> claimed_{0};
  alignas(kCacheLine) std::atomic<size_t> consumed_{0};
  alignas(kCacheLine) std::atomic<bool> stop_{false};
  std::atomic<bool> worker_sleeping_{false};
  std::atomic<size_t> wake_at_consumed_{0};  // a sleeping worker wants consumed_ >= this
  std::mutex sleep_mutex_;
  std::condition_variable slot_freed_;
  // The worker's CPU seconds once it has finished (its clock is gone with the thread).
  std::atomic<bool> worker_finished_{false};
  std::atomic<double> worker_cpu_at_finish_s_{0.0};
  clockid_t worker_clock_{};  // the running worker's CPU clock
  bool worker_clock_valid_ = false;
  // The caller's own.
  alignas(kCacheLine) size_t next_ = 0;  // index of the next frame not yet taken or dropped
  bool holding_ = false;
  std::thread worker_;
};

}  // namespace visim

#endif  // VISIM_RIG_FRAME_LOOKAHEAD_H_
