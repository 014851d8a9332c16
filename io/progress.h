#ifndef VISIM_IO_PROGRESS_H_
#define VISIM_IO_PROGRESS_H_

// The one progress reporter of every long-running tool (simulate, monte_carlo, report, allan,
// evaluate). On a terminal it redraws a bar in place; in a log or CI output, where a redrawn bar
// is a pile of carriage returns, it prints one plain line every few seconds instead. Both say the
// percentage, the rate and the estimated time left, on stderr.

#include <chrono>
#include <functional>
#include <mutex>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace visim {

enum class ProgressMode {
  kAuto,   // kBar when stderr is a terminal, else kLines
  kBar,    // one line redrawn in place (at most every 100 ms)
  kLines,  // a new line every `line_interval_s`, and a last one when finished
  kNone,   // silent
};

// "auto", "bar", "lines", "none"; InvalidArgument naming the choices otherwise.
absl::StatusOr<ProgressMode> ParseProgressMode(absl::string_view name);

struct ProgressOptions {
  ProgressMode mode = ProgressMode::kNone;
  // In kLines mode: seconds between lines. A line is printed by the first update after the
  // interval (there is no timer thread), so a stalled step prints nothing until it moves.
  double line_interval_s = 5.0;
};

// Where a reporter writes and what time it is: stderr and the steady clock, or a test's own.
struct ProgressOutput {
  std::function<void(const std::string&)> write;
  std::function<std::chrono::steady_clock::time_point()> now;
  bool is_terminal = false;  // decides kAuto
  static ProgressOutput Stderr();
};

// Counts work done out of a known total, in `unit`s ("runs", "settings", "sim s"). Thread-safe:
// worker threads may call Advance() concurrently.
//
// kLines prints, for example:
//   monte_carlo: 40% (12/30 runs), 2.1 runs/s, 8.6 s left, 5.7 s elapsed
//   monte_carlo: done, 30/30 runs in 14.2 s (2.1 runs/s)
// A job that ends within its first interval prints nothing at all in kLines mode, so short runs
// keep their logs clean.
class ProgressReporter {
 public:
  ProgressReporter(std::string label, double total, std::string unit,
                   const ProgressOptions& options,
                   ProgressOutput output = ProgressOutput::Stderr());
  ~ProgressReporter();  // Finish()
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  // `amount` more done by this process.
  void Advance(double amount = 1.0);
  // `amount` found done already (e.g. runs completed by an earlier, interrupted call): counts
  // toward the percentage but not toward the rate, so the time left stays honest.
  void Skip(double amount);
  // Sets the amount done (for progress measured as a position, such as simulated time).
  void Set(double done);
  // Ends the bar's line, or prints the closing line in kLines mode. Later calls do nothing.
  void Finish();
  // Prints `line` (and a newline) on the same output without breaking a bar: in kBar mode the
  // bar is cleared, the line printed and the bar drawn again below it. In every other mode,
  // kNone too, the line is printed as it is.
  void Note(const std::string& line);

  // kBar, kLines or kNone: kAuto resolved.
  ProgressMode mode() const { return mode_; }

 private:
  void ReportLocked(bool force);
  std::string StatusLocked(double elapsed_s) const;

  const std::string label_;
  const double total_;
  const std::string unit_;
  const ProgressOutput output_;
  const ProgressMode mode_;
  const double line_interval_s_;
  const std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_report_;
  double done_ = 0.0;
  double skipped_ = 0.0;
  bool reported_ = false;  // kLines: at least one line printed
  bool finished_ = false;
  std::mutex mutex_;
};

// "8.6 s", "3 min 20 s", "2 h 05 min": a duration as a person reads it.
std::string FormatDuration(double seconds);

}  // namespace visim

#endif  // VISIM_IO_PROGRESS_H_
