#include "rig/frame_lookahead.h"

#include <pthread.h>
#include <time.h>

#include <utility>

#include "base/prefetch.h"
#include "base/status_macros.h"
#include "base/stopwatch.h"

namespace visim {

FrameLookahead::FrameLookahead(const VisibilityQuery& like, const Eigen::Matrix3d& R_IC,
                               const Eigen::Vector3d& p_IC, TimeNs time_offset_ns,
                               std::vector<TimeNs> stamps, const Trajectory* trajectory,
                               const FeatureMap* map, size_t expected_visible)
    : R_IC_(R_IC),
      p_IC_(p_IC),
      time_offset_ns_(time_offset_ns),
      stamps_(std::move(stamps)),
      trajectory_(trajectory),
      map_(map),
      query_(like, like.limits()) {
  VISIM_CHECK(trajectory != nullptr && map != nullptr);
  // The worker's buffers are allocated here, on the caller's thread, whose heap is backed by huge
  // pages (base/huge_page_heap.h): grown by the worker, they came from its own malloc arena, a
  // 4 KiB page fault at a time (about 300 on tum_corridor, ~8 us each on a virtual machine).
  query_.ReserveBuffers(expected_visible);
  for (Slot& slot : slots_) slot.frame.buffer.reserve(expected_visible);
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

void FrameLookahead::Compute(size_t k, VisibilityQuery* query, Frame* frame) const {
  frame->exception = nullptr;  // the slot's previous frame's
  frame->t_cam = stamps_[k];
  Kinematics pose;
  frame->has_pose = trajectory_->Evaluate(stamps_[k] + time_offset_ns_, Derivatives::kPose, &pose);
  frame->num_visible =
      frame->has_pose
          ? query->FindInto(*map_, pose.R_GI * R_IC_, pose.p_GI + pose.R_GI * p_IC_, &frame->buffer)
          : 0;
}

void FrameLookahead::Work() {
  for (;;) {
    size_t k = claimed_.load(std::memory_order_acquire);
    if (k >= stamps_.size()) return;
    WaitForFreeSlot(k);
    if (stop_.load(std::memory_order_relaxed)) return;
    // The caller may have taken frame k meanwhile (it computes what the worker has not begun).
    if (!claimed_.compare_exchange_strong(k, k + 1, std::memory_order_acq_rel)) continue;
    ComputeReady(k, &query_);
  }
}

void FrameLookahead::AwaitOrClaim(size_t k, bool compute, VisibilityQuery* helper) {
  Slot& slot = slots_[k % kSlots];
  std::atomic<size_t>& ready = slot.ready;
  if (ready.load(std::memory_order_acquire) == k + 1) return;
  // Every frame before k is consumed, so claimed_ >= k: equal means the worker has not started k.
  size_t unclaimed = k;
  if (claimed_.compare_exchange_strong(unclaimed, k + 1, std::memory_order_acq_rel)) {
    if (compute) Compute(k, helper, &slot.frame);
    return;
  }
  // The worker is computing frame k. Waiting for it by yielding spent the caller's CPU on
  // nothing; a frame after k that neither thread has begun is work the worker would do anyway.
  while (ready.load(std::memory_order_acquire) != k + 1) {
    if (!ComputeUnclaimedAfter(k, helper)) std::this_thread::yield();
  }
}

bool FrameLookahead::ComputeUnclaimedAfter(size_t k, VisibilityQuery* helper) {
  size_t c = claimed_.load(std::memory_order_acquire);
  // consumed_ is k here, so frame c's slot is free while c < k + kSlots.
  if (c >= stamps_.size() || c >= k + kSlots) return false;
  if (!claimed_.compare_exchange_strong(c, c + 1, std::memory_order_acq_rel)) return false;
  ComputeReady(c, helper);
  return true;
}

void FrameLookahead::ComputeReady(size_t k, VisibilityQuery* query) {
  Slot& slot = slots_[k % kSlots];
  // An exception would otherwise end the process (on the worker) or skip marking the frame ready
  // (on the caller, which may be computing a frame ahead of its own).
  try {
    Compute(k, query, &slot.frame);
  } catch (...) {
    slot.frame.exception = std::current_exception();
  }
  slot.ready.store(k + 1, std::memory_order_release);
}

const FrameLookahead::Frame* FrameLookahead::Take(TimeNs t_cam, VisibilityQuery* helper) {
  VISIM_CHECK(!holding_) << "FrameLookahead::Take() twice without Release()";
  VISIM_CHECK(helper != nullptr);
  while (next_ < stamps_.size() && stamps_[next_] < t_cam) {
    // A frame the caller skipped: claimed or finished, then its slot goes back.
    AwaitOrClaim(next_, /*compute=*/false, helper);
    ++next_;
    FreeSlot();
  }
  if (next_ >= stamps_.size() || stamps_[next_] != t_cam) return nullptr;
  AwaitOrClaim(next_, /*compute=*/true, helper);
  Frame& frame = slots_[next_ % kSlots].frame;
  if (frame.exception != nullptr) std::rethrow_exception(frame.exception);
  holding_ = true;
  // The worker wrote the frames it computed in its own core's cache: the one after this, when
  // ready, is asked for now, so that it arrives while the caller works on this one.
  const size_t after = next_ + 1;
  if (after < stamps_.size() &&
      slots_[after % kSlots].ready.load(std::memory_order_acquire) == after + 1) {
    const absl::Span<const VisiblePoint> visible = slots_[after % kSlots].frame.visible();
    PrefetchForReading(visible.data(), visible.size() * sizeof(VisiblePoint));
  }
  return &frame;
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
  // The caller moves consumed_ at every frame; reading it at every frame too would carry its
  // cache line between the cores twice a frame. The worker's last reading is enough while it
  // shows a free slot (consumed_ only grows).
  if (k - consumed_seen_ < kSlots) return;
  consumed_seen_ = consumed_.load();
  if (stop_.load() || k - consumed_seen_ < kSlots) return;
  // The ring is full. A slot frees only when the caller finishes a frame, a hundred microseconds
  // or more away, so yielding a few times first hardly ever found one (it was ~1 % of a run's CPU).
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
