#include "batch/progress.h"

#include <unistd.h>

#include <cstdio>

namespace visim::batch {

ProgressBar::ProgressBar(std::string label, int64_t total, bool enabled)
    : label_(std::move(label)),
      total_(total),
      enabled_(enabled && isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (enabled_) DrawLocked();
}

ProgressBar::~ProgressBar() { Finish(); }

void ProgressBar::Advance(bool skipped) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  if (skipped) ++skipped_;
  if (enabled_ && !finished_) DrawLocked();
}

void ProgressBar::Finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!enabled_ || finished_) return;
  finished_ = true;
  std::fputc('\n', stderr);
  std::fflush(stderr);
}

void ProgressBar::DrawLocked() {
  constexpr int kWidth = 30;
  const double fraction = total_ > 0 ? static_cast<double>(done_) / total_ : 1.0;
  const int filled = static_cast<int>(fraction * kWidth);
  char bar[kWidth + 1];
  for (int i = 0; i < kWidth; ++i) bar[i] = i < filled ? '=' : ' ';
  bar[kWidth] = '\0';
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "\r%s [%s] %lld/%lld runs", label_.c_str(), bar,
               static_cast<long long>(done_), static_cast<long long>(total_));
  if (skipped_ > 0) std::fprintf(stderr, " (%lld already done)", static_cast<long long>(skipped_));
  std::fprintf(stderr, " %.1f s", elapsed);
  std::fflush(stderr);
}

}  // namespace visim::batch
