#ifndef VISIM_BATCH_PROGRESS_H_
#define VISIM_BATCH_PROGRESS_H_

#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace visim::batch {

// A one-line progress bar on stderr, drawn only when stderr is a terminal (logs and CI output
// stay clean). Thread-safe: worker threads call Advance() as their runs finish.
class ProgressBar {
 public:
  // `enabled` false (or stderr not a terminal) makes every call a no-op.
  ProgressBar(std::string label, int64_t total, bool enabled);
  ~ProgressBar();

  // One more item done; `skipped` counts it as found complete on disk.
  void Advance(bool skipped = false);
  // Ends the line (called by the destructor too).
  void Finish();

 private:
  void DrawLocked();

  std::string label_;
  int64_t total_;
  bool enabled_;
  bool finished_ = false;
  int64_t done_ = 0;
  int64_t skipped_ = 0;
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
};

}  // namespace visim::batch

#endif  // VISIM_BATCH_PROGRESS_H_
