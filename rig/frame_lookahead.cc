#include "rig/frame_lookahead.h"

#include <pthread.h>
#include <time.h>

#include <chrono>
#include <utility>

#include "base/status_macros.h"
#include "base/stopwatch.h"

namespace visim {
namespace {

// Waits until done() holds, yielding. With `nap`, after a while it sleeps in short naps instead:
// the worker, when it is a whole ring ahead of a caller busy elsewhere (writing files), should not
// keep a core busy. The caller never naps: it waits only for a frame in progress, microseconds
// away, and a nap of the worker cannot make it wait (the ring holds far more frames than the
// caller can use up in one nap).
template <typename Done>
void WaitUntil(const Done& done, bool nap) {
  for (int spins = 0; !done(); ++spins) {
    if (nap && spins >= 256) {
      std::this_thread::sleep_for(std::chrono::microseconds(20));
    } else {
      std::this_thread::yield();
    }
  }
}

}  // namespace

FrameLookahead::FrameLookahead(const CameraModel* camera, const Eigen::Matrix3d& R_IC,
                               const Eigen::Vector3d& p_IC, VisibilityLimits limits,
                               TimeNs time_offset_ns, std::vector<TimeNs> stamps,
                               const Trajectory* trajectory, const FeatureMap* map)
    : camera_(camera),
      R_IC_(R_IC),
      p_IC_(p_IC),
      limits_(limits),
      time_offset_ns_(time_offset_ns),
      stamps_(std::move(stamps)),
      trajectory_(trajectory),
      map_(map) {
  VISIM_CHECK(camera != nullptr && trajectory != nullptr && map != nullptr);
  worker_ = std::thread([this] {
    Work();
    worker_cpu_at_finish_s_.store(ThreadCpuSeconds(), std::memory_order_relaxed);
    worker_finished_.store(true, std::memory_order_release);
  });
  worker_clock_valid_ = pthread_getcpuclockid(worker_.native_handle(), &worker_clock_) == 0;
}

double FrameLookahead::WorkerCpuSeconds() const {
  if (!worker_finished_.load(std::memory_order_acquire)) {
    timespec t{};
    // Fails only when the thread has just ended; then the recorded figure below is set.
    if (worker_clock_valid_ && clock_gettime(worker_clock_, &t) == 0 &&
        !worker_finished_.load(std::memory_order_acquire)) {
      return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
    }
    while (!worker_finished_.load(std::memory_order_acquire)) std::this_thread::yield();
  }
  return worker_cpu_at_finish_s_.load(std::memory_order_relaxed);
}

FrameLookahead::~FrameLookahead() {
  stop_.store(true, std::memory_order_relaxed);
  worker_.join();
}

void FrameLookahead::Work() {
  // The worker's own query: its buffers and its cached cells are its own.
  VisibilityQuery query(camera_, limits_);
  for (size_t k = 0; k < stamps_.size(); ++k) {
    WaitUntil(
        [&] {
          return stop_.load(std::memory_order_relaxed) ||
                 k - consumed_.load(std::memory_order_acquire) < kSlots;
        },
        /*nap=*/true);
    if (stop_.load(std::memory_order_relaxed)) return;
    Frame& frame = slots_[k % kSlots];
    frame.t_cam = stamps_[k];
    Kinematics pose;
    frame.has_pose = trajectory_->Evaluate(stamps_[k] + time_offset_ns_, Derivatives::kPose, &pose);
    frame.visible.clear();
    if (frame.has_pose) {
      const absl::Span<const VisiblePoint> visible =
          query.Find(*map_, pose.R_GI * R_IC_, pose.p_GI + pose.R_GI * p_IC_);
      frame.visible.assign(visible.begin(), visible.end());
    }
    produced_.store(k + 1, std::memory_order_release);
  }
}

const FrameLookahead::Frame* FrameLookahead::Take(TimeNs t_cam) {
  VISIM_CHECK(!holding_) << "FrameLookahead::Take() twice without Release()";
  while (next_ < stamps_.size() && stamps_[next_] < t_cam) {
    // A frame the caller skipped: wait until it is ready, then give its slot back.
    WaitUntil([&] { return produced_.load(std::memory_order_acquire) > next_; }, /*nap=*/false);
    ++next_;
    consumed_.store(next_, std::memory_order_release);
  }
  if (next_ >= stamps_.size() || stamps_[next_] != t_cam) return nullptr;
  WaitUntil([&] { return produced_.load(std::memory_order_acquire) > next_; }, /*nap=*/false);
  holding_ = true;
  return &slots_[next_ % kSlots];
}

void FrameLookahead::Release() {
  VISIM_CHECK(holding_) << "FrameLookahead::Release() without Take()";
  holding_ = false;
  ++next_;
  consumed_.store(next_, std::memory_order_release);
}

}  // namespace visim
