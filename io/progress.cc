#include "io/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace visim {
namespace {

using Clock = std::chrono::steady_clock;

// The bar redraws at most this often: a terminal that redraws on every event slows the run.
constexpr std::chrono::milliseconds kBarRedraw(100);
constexpr int kBarWidth = 30;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// Whole amounts (runs, settings) without decimals; fractional ones (simulated seconds) short.
std::string Amount(double v) {
  if (v == std::floor(v) || std::abs(v) >= 1e4) return absl::StrFormat("%.0f", v);
  return absl::StrFormat("%.4g", v);
}

}  // namespace

absl::StatusOr<ProgressMode> ParseProgressMode(absl::string_view name) {
  if (name == "auto") return ProgressMode::kAuto;
  if (name == "bar") return ProgressMode::kBar;
  if (name == "lines") return ProgressMode::kLines;
  if (name == "none") return ProgressMode::kNone;
  return absl::InvalidArgumentError(
      absl::StrCat("--progress=", name, ": expected auto, bar, lines or none"));
}

ProgressOutput ProgressOutput::Stderr() {
  ProgressOutput output;
  output.write = [](const std::string& text) {
    std::fputs(text.c_str(), stderr);
    std::fflush(stderr);
  };
  output.now = [] { return Clock::now(); };
  output.is_terminal = isatty(STDERR_FILENO) == 1;
  return output;
}

std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) return "?";
  if (seconds < 60.0) return absl::StrFormat("%.1f s", seconds);
  const int64_t whole = static_cast<int64_t>(std::llround(seconds));
  if (whole < 3600) return absl::StrFormat("%d min %02d s", whole / 60, whole % 60);
  return absl::StrFormat("%d h %02d min", whole / 3600, (whole % 3600) / 60);
}

ProgressReporter::ProgressReporter(std::string label, double total, std::string unit,
                                   const ProgressOptions& options, ProgressOutput output)
    : label_(std::move(label)),
      total_(total),
      unit_(std::move(unit)),
      output_(std::move(output)),
      mode_(options.mode == ProgressMode::kAuto
                ? (output_.is_terminal ? ProgressMode::kBar : ProgressMode::kLines)
                : options.mode),
      line_interval_s_(std::max(0.0, options.line_interval_s)),
      start_(output_.now()),
      last_report_(start_) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (mode_ == ProgressMode::kBar) ReportLocked(/*force=*/true);
}

ProgressReporter::~ProgressReporter() { Finish(); }

void ProgressReporter::Advance(double amount) {
  std::lock_guard<std::mutex> lock(mutex_);
  done_ += amount;
  ReportLocked(/*force=*/false);
}

void ProgressReporter::Skip(double amount) {
  std::lock_guard<std::mutex> lock(mutex_);
  done_ += amount;
  skipped_ += amount;
  ReportLocked(/*force=*/false);
}

void ProgressReporter::Set(double done) {
  std::lock_guard<std::mutex> lock(mutex_);
  done_ = done;
  ReportLocked(/*force=*/false);
}

void ProgressReporter::Finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_ || mode_ == ProgressMode::kNone) {
    finished_ = true;
    return;
  }
  if (mode_ == ProgressMode::kBar) {
    ReportLocked(/*force=*/true);  // the last state, even within the redraw interval
    finished_ = true;
    output_.write("\n");
    return;
  }
  finished_ = true;
  const double elapsed = Seconds(output_.now() - start_);
  // kLines: a closing line only when the job was long enough to have reported at all.
  if (!reported_) return;
  const double own = done_ - skipped_;
  const bool complete = done_ >= total_;
  std::string line =
      absl::StrCat(label_, ": ", complete ? "done, " : "stopped at ",
                   complete ? "" : absl::StrFormat("%.0f%%, ", 100.0 * done_ / total_),
                   Amount(done_), "/", Amount(total_), " ", unit_, " in ", FormatDuration(elapsed));
  if (elapsed > 0.0 && own > 0.0) {
    absl::StrAppend(&line, " (", absl::StrFormat("%.3g", own / elapsed), " ", unit_, "/s)");
  }
  output_.write(line + "\n");
}

void ProgressReporter::Note(const std::string& line) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (mode_ != ProgressMode::kBar || finished_) {
    output_.write(line + "\n");
    return;
  }
  output_.write("\r\033[K" + line + "\n");
  ReportLocked(/*force=*/true);
}

std::string ProgressReporter::StatusLocked(double elapsed_s) const {
  const double fraction = total_ > 0.0 ? std::clamp(done_ / total_, 0.0, 1.0) : 1.0;
  std::string text =
      absl::StrFormat("%3.0f%% (%s/%s %s)", 100.0 * fraction, Amount(done_), Amount(total_), unit_);
  const double own = done_ - skipped_;
  if (elapsed_s > 0.0 && own > 0.0) {
    const double rate = own / elapsed_s;
    absl::StrAppend(&text, ", ", absl::StrFormat("%.3g", rate), " ", unit_, "/s, ",
                    FormatDuration(std::max(0.0, total_ - done_) / rate), " left");
  }
  absl::StrAppend(&text, ", ", FormatDuration(elapsed_s), " elapsed");
  return text;
}

void ProgressReporter::ReportLocked(bool force) {
  if (finished_ || mode_ == ProgressMode::kNone) return;
  const Clock::time_point now = output_.now();
  const double since_last = Seconds(now - last_report_);
  if (mode_ == ProgressMode::kBar) {
    if (!force && now - last_report_ < kBarRedraw) return;
    last_report_ = now;
    const double fraction = total_ > 0.0 ? std::clamp(done_ / total_, 0.0, 1.0) : 1.0;
    const int filled = static_cast<int>(fraction * kBarWidth);
    std::string bar(filled, '=');
    bar.resize(kBarWidth, ' ');
    // \033[K clears what a longer earlier line left behind.
    output_.write(
        absl::StrCat("\r", label_, " [", bar, "] ", StatusLocked(Seconds(now - start_)), "\033[K"));
    return;
  }
  if (!force && since_last < line_interval_s_) return;
  last_report_ = now;
  reported_ = true;
  output_.write(absl::StrCat(label_, ": ", StatusLocked(Seconds(now - start_)), "\n"));
}

}  // namespace visim
