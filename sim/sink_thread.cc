#include "sim/sink_thread.h"

#include <algorithm>
#include <cstring>
#include <utility>

#include "base/stopwatch.h"

namespace visim {
namespace {

// A batch goes to the workers at this many events (about 5 ms of a 400 Hz IMU and 10 Hz camera
// run's formatting), or sooner with frames or images, whose copies are larger.
constexpr size_t kEventsPerBatch = 2048;
constexpr size_t kFramesPerBatch = 16;
constexpr size_t kImagesPerBatch = 2;

}  // namespace

void SinkThread::Batch::Clear() {
  kinds.clear();
  imu.clear();
  frames.clear();
  images.clear();
  // observations, pixels, depth and flow keep their vectors (and capacity) for the next use.
}

bool SinkThread::Batch::Full() const {
  return kinds.size() >= kEventsPerBatch || frames.size() >= kFramesPerBatch ||
         images.size() >= kImagesPerBatch;
}

SinkThread::SinkThread(std::vector<EventSink*> parts, int workers)
    : current_(std::make_unique<Batch>()) {
  for (EventSink* sink : parts) parts_.push_back(Part{sink});
  worker_count_ = static_cast<size_t>(std::max(1, workers));
  cpu_s_.assign(worker_count_, 0.0);
  for (size_t i = 0; i < worker_count_; ++i) {
    workers_.emplace_back([this, i] {
      Work();
      cpu_s_[i] = ThreadCpuSeconds();  // read by Finish() after join
    });
  }
}

SinkThread::~SinkThread() { Stop(); }

void SinkThread::OnImu(const ImuSample& sample) {
  current_->kinds.push_back(Batch::Kind::kImu);
  current_->imu.push_back(sample);
  if (current_->Full()) {
    Flush();
    RethrowWorkerException();
  }
}

void SinkThread::OnFrame(const CameraFrame& frame) {
  Batch& b = *current_;
  b.kinds.push_back(Batch::Kind::kFrame);
  b.frames.push_back(frame);
  if (b.observations.size() < b.frames.size()) b.observations.emplace_back();
  std::vector<CameraObservation>& copy = b.observations[b.frames.size() - 1];
  if (frame.observations != nullptr) {
    copy.assign(frame.observations->begin(), frame.observations->end());
  } else {
    copy.clear();
  }
  if (b.Full()) {
    Flush();
    RethrowWorkerException();
  }
}

void SinkThread::OnImage(const CameraImage& image) {
  Batch& b = *current_;
  b.kinds.push_back(Batch::Kind::kImage);
  b.images.push_back(image);
  const size_t n = b.images.size();
  if (b.pixels.size() < n) b.pixels.emplace_back();
  if (b.depth.size() < n) b.depth.emplace_back();
  if (b.flow.size() < n) b.flow.emplace_back();
  // Rows packed one after the other: the copy's stride is the row's bytes.
  const size_t row_bytes = static_cast<size_t>(image.width) * (image.bits == 16 ? 2 : 1);
  std::vector<uint8_t>& pixels = b.pixels[n - 1];
  pixels.resize(row_bytes * static_cast<size_t>(image.height));
  for (int r = 0; r < image.height; ++r) {
    std::memcpy(pixels.data() + r * row_bytes,
                static_cast<const uint8_t*>(image.pixels) + r * image.stride_bytes, row_bytes);
  }
  const size_t count = static_cast<size_t>(image.width) * static_cast<size_t>(image.height);
  const auto copy_floats = [](const float* from, size_t size, std::vector<float>* to) {
    if (from == nullptr) return;
    to->assign(from, from + size);
  };
  copy_floats(image.depth_m, count, &b.depth[n - 1]);
  copy_floats(image.flow_px, 2 * count, &b.flow[n - 1]);
  CameraImage& copy = b.images.back();
  copy.pixels = pixels.data();
  copy.stride_bytes = row_bytes;
  copy.depth_m = image.depth_m != nullptr ? b.depth[n - 1].data() : nullptr;
  copy.flow_px = image.flow_px != nullptr ? b.flow[n - 1].data() : nullptr;
  if (b.Full()) {
    Flush();
    RethrowWorkerException();
  }
}

void SinkThread::Flush() {
  if (current_->kinds.empty()) return;
  if (parts_.empty()) {  // nobody to replay it to
    current_->Clear();
    return;
  }
  current_->parts_left = parts_.size();
  std::unique_lock<std::mutex> lock(mutex_);
  queue_changed_.wait(lock, [&] { return queue_.size() < kQueuedBatches; });
  queue_.push_back(std::move(current_));
  if (!spare_.empty()) {
    current_ = std::move(spare_.back());
    spare_.pop_back();
  }
  lock.unlock();
  queue_changed_.notify_all();
  if (current_ == nullptr) current_ = std::make_unique<Batch>();
}

bool SinkThread::NextJob(std::vector<Part*>* job) {
  job->clear();
  const uint64_t end = first_queued_ + queue_.size();
  Part* behind = nullptr;
  size_t free_at_batch = 0;  // free parts at `behind`'s batch
  for (Part& part : parts_) {
    if (part.busy || part.next >= end) continue;
    if (behind == nullptr || part.next < behind->next) {
      behind = &part;
      free_at_batch = 0;
    }
    if (part.next == behind->next) ++free_at_batch;
  }
  if (behind == nullptr) return false;
  // This worker's share of them (all for a lone worker), replayed together event by event.
  const size_t idle = std::max<size_t>(1, worker_count_ - busy_workers_);
  const size_t share = (free_at_batch + idle - 1) / idle;
  for (Part& part : parts_) {
    if (job->size() == share) break;
    if (!part.busy && part.next == behind->next) {
      part.busy = true;
      job->push_back(&part);
    }
  }
  return true;
}

void SinkThread::Work() {
  std::vector<Part*> job;
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    if (!NextJob(&job)) {
      // Done once no more batches will come and no part has one left (a busy part's next batch
      // goes to whichever worker is free when it is released).
      const uint64_t end = first_queued_ + queue_.size();
      const bool caught_up = std::all_of(parts_.begin(), parts_.end(),
                                         [end](const Part& part) { return part.next == end; });
      if (done_ && caught_up) return;
      queue_changed_.wait(lock);
      continue;
    }
    ++busy_workers_;
    Batch* batch = queue_[job.front()->next - first_queued_].get();
    const bool failed = worker_exception_ != nullptr;
    lock.unlock();
    // Once one has thrown, the batches are only released, so the caller is never left waiting.
    std::exception_ptr exception;
    if (!failed) {
      try {
        Replay(*batch, job);
      } catch (...) {
        exception = std::current_exception();
      }
    }
    lock.lock();
    if (exception != nullptr && worker_exception_ == nullptr) worker_exception_ = exception;
    --busy_workers_;
    for (Part* part : job) {
      part->busy = false;
      ++part->next;
    }
    batch->parts_left -= job.size();
    // Batches are released in order: a later one every part is done with waits for the ones
    // before it.
    while (!queue_.empty() && queue_.front()->parts_left == 0) {
      queue_.front()->Clear();
      spare_.push_back(std::move(queue_.front()));
      queue_.pop_front();
      ++first_queued_;
    }
    queue_changed_.notify_all();  // the caller may queue again; another part may be free
  }
}

void SinkThread::Replay(const Batch& batch, const std::vector<Part*>& parts) {
  size_t imu = 0, frame = 0, image = 0;
  for (const Batch::Kind kind : batch.kinds) {
    switch (kind) {
      case Batch::Kind::kImu: {
        const ImuSample& sample = batch.imu[imu++];
        for (Part* part : parts) part->sink->OnImu(sample);
        break;
      }
      case Batch::Kind::kFrame: {
        CameraFrame event = batch.frames[frame];
        event.observations = &batch.observations[frame];
        ++frame;
        for (Part* part : parts) part->sink->OnFrame(event);
        break;
      }
      case Batch::Kind::kImage: {
        const CameraImage& i = batch.images[image++];
        for (Part* part : parts) part->sink->OnImage(i);
        break;
      }
    }
  }
}

void SinkThread::RethrowWorkerException() {
  std::exception_ptr exception;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    exception = worker_exception_;
  }
  if (exception != nullptr) std::rethrow_exception(exception);
}

void SinkThread::Finish() {
  Stop();
  RethrowWorkerException();
}

void SinkThread::Stop() {
  if (finished_) return;
  finished_ = true;
  Flush();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
  }
  queue_changed_.notify_all();
  for (std::thread& worker : workers_) worker.join();
  for (const double cpu_s : cpu_s_) {
    worker_cpu_s_ += cpu_s;
    busiest_worker_cpu_s_ = std::max(busiest_worker_cpu_s_, cpu_s);
  }
}

}  // namespace visim
