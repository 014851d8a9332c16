#include "render/row_workers.h"

#include <utility>

namespace visim {

RowWorkers::RowWorkers(int threads) {
  for (int i = 1; i < threads; ++i) workers_.emplace_back([this, i] { Loop(i); });
}

RowWorkers::~RowWorkers() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void RowWorkers::Run(int rows, int block, const std::function<void(int, int, int)>& work) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    work_ = &work;
    rows_ = rows;
    block_ = block < 1 ? 1 : block;
    next_block_ = 0;
    busy_ = static_cast<int>(workers_.size());
    ++generation_;
  }
  start_.notify_all();
  Drain(0);
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [this] { return busy_ == 0; });
  work_ = nullptr;
  if (error_ != nullptr) std::rethrow_exception(std::exchange(error_, nullptr));
}

void RowWorkers::Drain(int worker) {
  while (true) {
    int begin;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      begin = next_block_ * block_;
      if (begin >= rows_ || error_ != nullptr) return;
      ++next_block_;
    }
    const int end = begin + block_ < rows_ ? begin + block_ : rows_;
    try {
      (*work_)(worker, begin, end);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (error_ == nullptr) error_ = std::current_exception();
      return;
    }
  }
}

void RowWorkers::Loop(int worker) {
  long seen = 0;
  while (true) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
    }
    Drain(worker);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --busy_;
    }
    done_.notify_all();
  }
}

}  // namespace visim
