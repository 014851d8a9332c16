#ifndef VISIM_RENDER_ROW_WORKERS_H_
#define VISIM_RENDER_ROW_WORKERS_H_

// A fixed set of threads that run a function over blocks of image rows. Each row's result may
// depend only on the row (never on which thread ran it or in what order), so an image is
// byte-identical for any thread count. An exception thrown by the function on any thread ends
// the call and comes out of Run() on the calling thread (a user's world plugin may throw; on a
// worker thread that would otherwise terminate the process and leave a half-written folder).

#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace visim {

class RowWorkers {
 public:
  // `threads` >= 1 in all, the calling thread included.
  explicit RowWorkers(int threads);
  ~RowWorkers();
  RowWorkers(const RowWorkers&) = delete;
  RowWorkers& operator=(const RowWorkers&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }

  // Calls work(worker, row_begin, row_end) over [0, rows) in blocks of `block` rows, `worker`
  // in [0, threads()) naming the calling thread (for per-thread scratch); returns when all are
  // done. If a call throws, no further block is started, and once the running ones have ended
  // the first exception is rethrown here; the workers stay usable.
  void Run(int rows, int block, const std::function<void(int, int, int)>& work);

 private:
  void Loop(int worker);
  void Drain(int worker);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  const std::function<void(int, int, int)>* work_ = nullptr;
  int rows_ = 0, block_ = 1, next_block_ = 0, busy_ = 0;
  long generation_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;  // the first exception of the current Run
};

}  // namespace visim

#endif  // VISIM_RENDER_ROW_WORKERS_H_
