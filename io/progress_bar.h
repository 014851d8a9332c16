#ifndef VISIM_IO_PROGRESS_BAR_H_
#define VISIM_IO_PROGRESS_BAR_H_

#include <chrono>
#include <cstdio>
#include <string>

namespace visim {

// A one-line progress bar on stderr, drawn only when stderr is a terminal (so logs and pipes
// stay clean) and at most every 100 ms.
class ProgressBar {
 public:
  ProgressBar(std::string label, bool enabled);
  ~ProgressBar();
  // `fraction` in [0, 1].
  void Update(double fraction);
  void Finish();

 private:
  std::string label_;
  bool active_;
  std::chrono::steady_clock::time_point last_draw_;
  bool finished_ = false;
};

}  // namespace visim

#endif  // VISIM_IO_PROGRESS_BAR_H_
