#ifndef VISIM_SIM_RUN_H_
#define VISIM_SIM_RUN_H_

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "io/progress.h"
#include "nlohmann/json.hpp"
#include "sim/run_budget.h"
#include "sim/scene.h"

namespace visim {

struct RunOptions {
  std::string out_dir;           // replaced as a whole on success; empty writes nothing
  ProgressOptions progress;      // simulated time done, on stderr (io/progress.h); none by default
  bool camera_lookahead = true;  // SimulatorOptions::camera_lookahead
  // Threads that format and write the outputs, fed copies of the events (sim/sink_thread.h; the
  // files are identical either way): 0 writes them on the calling thread; kAutoOutputThreads one
  // thread a core but the first, at least one and at most one per part of the sinks
  // (OutputSink::Parts).
  static constexpr int kAutoOutputThreads = -1;
  int output_threads = kAutoOutputThreads;
  RunBudget budget;        // SimulatorOptions::budget
  bool overwrite = false;  // replace out_dir even if it is not an earlier visim output
  // Files the run reads besides the scene's own inputs (SceneParams::inputs), such as the scene
  // file: out_dir must hold none of them either (CheckOutputHoldsNoInput), with `overwrite` too.
  std::vector<InputFileRef> inputs;
  // When set (by a signal handler), the run stops at the next measurement with Cancelled and
  // its staging folder is removed; nothing is swapped in.
  const std::atomic<bool>* cancel = nullptr;
  // Called with the staging folder once every output file of the run is in it, and with the
  // summary that summary.json will hold (written next, with the folder's entries, then
  // timing.json), before the folder is swapped into place; an error fails the run. A Monte Carlo
  // batch links its shared files there and names them in the summary (batch/shared_truth.h), so
  // a run folder appears complete with its links or not at all.
  std::function<absl::Status(const std::string& staging_dir, nlohmann::json* summary)>
      before_commit;
};

struct RunSummary {
  // Counts, built components, outputs, and "time_s" per stage. Written as summary.json without
  // "time_s" (so the folder is reproducible byte for byte) plus timing.json with it.
  nlohmann::json json;
  std::string one_line;  // for the terminal
  // What the run noticed (Simulator::Warnings), one line each, for stderr; also in the json.
  std::vector<std::string> warnings;
};

// Builds the scene's components and runs it, writing the outputs into options.out_dir.
absl::StatusOr<RunSummary> RunScene(const SceneParams& scene, const RunOptions& options);

// Whether the run folder `dir` still holds what its run wrote: summary.json lists each top-level
// entry with its files and their bytes ("contents"; links are counted, not followed, and must
// lead to a file). NotFound without a summary.json (no complete run there), DataLoss naming the
// first entry that differs (a file deleted or cut short since, a link whose file is gone), or
// FailedPrecondition when an entry holds more files than the run wrote (someone's own, which
// making the run again would delete). A summary from before "contents" counts as complete.
absl::Status CheckRunFolder(const std::string& dir);

}  // namespace visim

#endif  // VISIM_SIM_RUN_H_
