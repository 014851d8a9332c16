#ifndef VISIM_BATCH_SLURM_H_
#define VISIM_BATCH_SLURM_H_

// Running a batch plan on a Slurm cluster as one job array.
//
// Array task t runs the work items [t * runs_per_task, (t + 1) * runs_per_task) of the plan
// (see plan.h) by calling the same monte_carlo binary in worker mode; Slurm starts only about one
// task a second, so a task runs a block of runs rather than one. `--array=0-M%K` throttles the
// job to K tasks at a time. The output folder must be on a file system every node sees. When
// the array is done, MergeSummaries (monte_carlo.h) builds the batch summaries exactly as a local
// batch does; the run folders do not depend on where a run was executed.

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace visim::batch {

struct SlurmJobOptions {
  std::string worker_binary;             // absolute path of the monte_carlo binary
  std::vector<std::string> worker_args;  // passed through to each worker (e.g. --plugin=...)
  int64_t runs_per_task = 10;
  int max_parallel_tasks = 0;  // the %K of --array; 0 leaves it to the scheduler
  int cpus_per_task = 1;       // also the worker's --jobs
  std::string job_name = "visim_mc";
  std::string partition;                  // empty: the cluster's default
  std::string time_limit;                 // e.g. "02:00:00"; empty: the partition's default
  std::vector<std::string> extra_sbatch;  // more directives, e.g. "--mem=2G"
};

// ceil(total_runs / runs_per_task).
int64_t ArrayTaskCount(int64_t total_runs, int64_t runs_per_task);

// The sbatch script of the job array for the plan in `out_root`. InvalidArgument for a path
// Slurm's directive parser cannot take (whitespace or quotes) or bad counts.
absl::StatusOr<std::string> SbatchScript(const SlurmJobOptions& options,
                                         const std::string& out_root, int64_t total_runs);

// Submits `script` with `sbatch_command` and, when `wait` is set, blocks until every array task
// has ended (`sbatch --wait`, which fails if any task failed).
absl::Status SubmitJobArray(const std::string& sbatch_command, const std::string& script,
                            bool wait);

}  // namespace visim::batch

#endif  // VISIM_BATCH_SLURM_H_
