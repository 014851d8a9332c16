#include "batch/slurm.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "io/subprocess.h"

namespace visim::batch {
namespace {

// Single-quotes `s` for bash.
std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

bool SafeForDirective(const std::string& s) {
  for (char c : s) {
    if (c == ' ' || c == '\t' || c == '\n' || c == '"' || c == '\'') return false;
  }
  return true;
}

}  // namespace

int64_t ArrayTaskCount(int64_t total_runs, int64_t runs_per_task) {
  if (runs_per_task < 1 || total_runs < 1) return 0;
  return (total_runs + runs_per_task - 1) / runs_per_task;
}

absl::StatusOr<std::string> SbatchScript(const SlurmJobOptions& options,
                                         const std::string& out_root, int64_t total_runs) {
  if (options.runs_per_task < 1) {
    return absl::InvalidArgumentError("--runs_per_task must be at least 1");
  }
  if (options.max_parallel_tasks < 0) {
    return absl::InvalidArgumentError("--max_parallel_tasks must not be negative");
  }
  if (options.cpus_per_task < 1) {
    return absl::InvalidArgumentError("--slurm_cpus_per_task must be at least 1");
  }
  if (!SafeForDirective(out_root)) {
    return absl::InvalidArgumentError(absl::StrCat(
        out_root, ": Slurm's #SBATCH directives cannot take a path with spaces or quotes"));
  }
  const int64_t tasks = ArrayTaskCount(total_runs, options.runs_per_task);
  if (tasks < 1) return absl::InvalidArgumentError("nothing to run");

  std::string array = absl::StrCat("0-", tasks - 1);
  if (options.max_parallel_tasks > 0) absl::StrAppend(&array, "%", options.max_parallel_tasks);

  std::string s = "#!/bin/bash\n";
  absl::StrAppend(&s, "# visim Monte Carlo job array, written by monte_carlo --slurm.\n",
                  "# Array task t runs work items [t*", options.runs_per_task, ", (t+1)*",
                  options.runs_per_task, ") of batch_plan.json (", total_runs,
                  " runs in all);\n# resubmitting this script redoes only unfinished runs.\n");
  absl::StrAppend(&s, "#SBATCH --job-name=", options.job_name, "\n");
  absl::StrAppend(&s, "#SBATCH --array=", array, "\n");
  absl::StrAppend(&s, "#SBATCH --ntasks=1\n");
  absl::StrAppend(&s, "#SBATCH --cpus-per-task=", options.cpus_per_task, "\n");
  absl::StrAppend(&s, "#SBATCH --output=", out_root, "/slurm/task_%A_%a.log\n");
  if (!options.partition.empty()) {
    absl::StrAppend(&s, "#SBATCH --partition=", options.partition, "\n");
  }
  if (!options.time_limit.empty()) {
    absl::StrAppend(&s, "#SBATCH --time=", options.time_limit, "\n");
  }
  for (const std::string& d : options.extra_sbatch) absl::StrAppend(&s, "#SBATCH ", d, "\n");
  absl::StrAppend(&s, "set -eu\n");
  std::vector<std::string> args = {
      ShellQuote(options.worker_binary),
      ShellQuote(absl::StrCat("--plan=", out_root, "/batch_plan.json")),
      ShellQuote(absl::StrCat("--out=", out_root)),
      "--task_index=\"${SLURM_ARRAY_TASK_ID}\"",
      absl::StrCat("--runs_per_task=", options.runs_per_task),
      absl::StrCat("--jobs=", options.cpus_per_task),
  };
  for (const std::string& a : options.worker_args) args.push_back(ShellQuote(a));
  absl::StrAppend(&s, "exec ", absl::StrJoin(args, " \\\n  "), "\n");
  return s;
}

absl::Status SubmitJobArray(const std::string& sbatch_command, const std::string& script,
                            bool wait) {
  std::vector<std::string> argv = {sbatch_command, "--parsable"};
  if (wait) argv.push_back("--wait");
  argv.push_back(script);
  absl::StatusOr<int> code = RunCommand(argv);
  if (!code.ok()) return code.status();
  if (*code != 0) {
    return absl::InternalError(absl::StrCat(
        sbatch_command, " ", wait ? "--wait " : "", script, " exited with ", *code,
        wait ? " (an array task failed or the job could not be submitted; see the task logs "
               "in slurm/, and run the batch again to redo only what is missing)"
             : " (the job was not submitted)"));
  }
  return absl::OkStatus();
}

}  // namespace visim::batch
