#include "rig/frame_lookahead.h"

#include <pthread.h>
#include <time.h>

#include <utility>

#include "base/status_macros.h"
#include "base/stopwatch.h"

namespace visim {
namespace {

// The caller waits only for a frame in progress, microseconds away: it yields until done().
template <typename Done>
void YieldUntil(const Done& done) {
  while (!done()) std::this_thread::yield();
}

// Yields the worker tries before it sleeps on a full ring.
constexpr int kSpinsBeforeSleep = 16;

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
  stop_.store(true);
  WakeWorker();
  worker_.join();
}

void FrameLookahead::Work() {
  // The worker's own query: its buffers and its cached cells are its own.
  VisibilityQuery query(camera_, limits_);
  for (size_t k = 0; k < stamps_.size(); ++k) {
    WaitForFreeSlot(k);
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
    YieldUntil([&] { return produced_.load(std::memory_order_acquire) > next_; });
    ++next_;
    FreeSlot();
  }
  if (next_ >= stamps_.size() || stamps_[next_] != t_cam) return nullptr;
  YieldUntil([&] { return produced_.load(std::memory_order_acquire) > next_; });
  holding_ = true;
  return &slots_[next_ % kSlots];
}

void FrameLookahead::Release() {
  VISIM_CHECK(holding_) << "FrameLookahead::Release() without Take()";
  holding_ = false;
  ++next_;
  FreeSlot();
}

// A worker a whole ring ahead sleeps until the caller has freed half the ring, instead of
// polling: while the caller writes files for seconds, a worker napping 20 us at a time woke ~10^4
// times a second and spent more CPU than the queries it takes off the caller; waking it for
// every freed slot would cost a context switch per frame. So it sleeps until consumed_ reaches
// `wake_at_consumed_` and then fills half a ring in one go. The handshake: the worker announces
// its sleep, then tests the ring (inside wait); the caller frees a slot, then tests for a
// sleeper. Both are sequentially consistent, so one of them sees the other.
void FrameLookahead::WaitForFreeSlot(size_t k) {
  auto free = [&] { return stop_.load() || k - consumed_.load() < kSlots; };
  for (int spins = 0; spins < kSpinsBeforeSleep; ++spins) {
    if (free()) return;
    std::this_thread::yield();
  }
  const size_t wake_at = k + 1 - kSlots / 2;
  auto half_free = [&] { return stop_.load() || consumed_.load() >= wake_at; };
  std::unique_lock<std::mutex> lock(sleep_mutex_);
  wake_at_consumed_.store(wake_at);
  worker_sleeping_.store(true);
  slot_freed_.wait(lock, half_free);
  worker_sleeping_.store(false);
}

void FrameLookahead::FreeSlot() {
  consumed_.store(next_);
  if (worker_sleeping_.load() && next_ >= wake_at_consumed_.load()) WakeWorker();
}

void FrameLookahead::WakeWorker() {
  std::lock_guard<std::mutex> lock(sleep_mutex_);
  slot_freed_.notify_one();
}

}  // namespace visim
