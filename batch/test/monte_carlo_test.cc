// Monte Carlo batches: run k is the same whether run alone or in a batch with any number of
// threads; a batch killed midway resumes to the same result; the summaries hold the documented
// seeds.

#include "batch/monte_carlo.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>

#include "base/json_file.h"
#include "batch/plan.h"
#include "batch/slurm.h"
#include "batch/sweep.h"
#include "batch/test/tree_compare.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "noise/seed_set.h"
#include "sim/run.h"
#include "sim/scene.h"

namespace visim::batch {
namespace {

namespace fs = std::filesystem;
using testing::CompareTrees;
using ::testing::HasSubstr;
using testing::ReadFileOrDie;
using testing::WriteFileOrDie;

// The example plugin keeps this test independent of the built-in trajectories; the IMU's noise
// makes every run's measurements depend on its seeds.
const nlohmann::json kScene = nlohmann::json::parse(R"({
  "name": "mc_test",
  "trajectory": {"type": "figure_eight", "duration_s": 4.0},
  "imu": {"rate_hz": 200},
  "seeds": {"state_init": 3, "perturb": 5, "measurements": 7}
})");

std::string TempDir(const std::string& name) {
  const char* tmp = std::getenv("TEST_TMPDIR");
  const std::string dir = std::string(tmp != nullptr ? tmp : "/tmp") + "/" + name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

BatchPlan MakeTestPlan(int64_t runs, const std::vector<SweepSetting>* sweep = nullptr) {
  auto plan = MakePlan(kScene, "test scene", "", sweep, runs);
  EXPECT_TRUE(plan.ok()) << plan.status();
  return *plan;
}

// `plan` begun in a fresh folder `name` with only its first run done (as if it were interrupted).
std::string BatchWithItsFirstRunDone(const BatchPlan& plan, const std::string& name) {
  const std::string out = TempDir(name);
  EXPECT_TRUE(WritePlan(plan, out).ok());
  ExecuteOptions first;
  first.end_item = 1;
  EXPECT_TRUE(ExecuteRuns(plan, out, first).ok());
  return out;
}

void RunBatch(const BatchPlan& plan, const std::string& out, int jobs) {
  ASSERT_TRUE(WritePlan(plan, out).ok());
  ExecuteOptions options;
  options.jobs = jobs;
  auto result = ExecuteRuns(plan, out, options);
  ASSERT_TRUE(result.ok()) << result.status();
  ASSERT_TRUE(MergeSummaries(plan, out).ok());
}

TEST(MonteCarloTest, RunFolderNamesSortAndHaveFourDigits) {
  EXPECT_EQ(RunFolderName(7, 10), "run_0007");
  EXPECT_EQ(RunFolderName(9999, 10000), "run_9999");
  EXPECT_EQ(RunFolderName(7, 10001), "run_00007");
}

TEST(MonteCarloTest, RunSeedsFollowTheDocumentedDerivation) {
  for (int64_t k : {0, 1, 5}) {
    const nlohmann::json seeds = RunSeedsJson(kScene, k);
    EXPECT_EQ(seeds["run_index"].get<int64_t>(), k);
    EXPECT_EQ(seeds["state_init"].get<uint64_t>(), RunSeed(3, k));
    EXPECT_EQ(seeds["perturb"].get<uint64_t>(), RunSeed(5, k));
    EXPECT_EQ(seeds["measurements"].get<uint64_t>(), RunSeed(7, k));
  }
  EXPECT_EQ(RunSeedsJson(kScene, 0)["measurements"].get<uint64_t>(), 7u);  // run 0 = the scene
}

// A run_index the scene or a sweep patch sets is replaced by each run's own: the user hears so.
TEST(MonteCarloTest, ARunIndexInTheSceneIsWarnedAbout) {
  nlohmann::json scene = kScene;
  EXPECT_TRUE(RunIndexWarnings(scene, nullptr).empty());
  scene["seeds"]["run_index"] = 7;
  const std::vector<std::string> warnings = RunIndexWarnings(scene, nullptr);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], ::testing::HasSubstr("the scene sets seeds.run_index to 7, which the "
                                                "batch replaces: run k uses seeds.run_index = k"));
  const std::vector<SweepSetting> sweep = {{"plain", nlohmann::json::object()},
                                           {"indexed", {{"seeds", {{"run_index", 3}}}}}};
  const std::vector<std::string> swept = RunIndexWarnings(kScene, &sweep);
  ASSERT_EQ(swept.size(), 1u);
  EXPECT_THAT(swept[0], ::testing::HasSubstr("sweep setting indexed sets seeds.run_index to 3"));
}

TEST(MonteCarloTest, ResultsDoNotDependOnTheNumberOfJobsOrOnRunningAlone) {
  const BatchPlan plan = MakeTestPlan(6);
  const std::string one = TempDir("jobs1"), three = TempDir("jobs3");
  RunBatch(plan, one, 1);
  RunBatch(plan, three, 3);
  EXPECT_THAT(CompareTrees(one, three), ::testing::IsEmpty());

  // Run 4 on its own, as a user would simulate the scene with seeds.run_index = 4.
  const std::string alone = TempDir("alone") + "/run";
  auto scene = ReadScene(SceneJsonForRun(kScene, 4), "alone", "");
  ASSERT_TRUE(scene.ok()) << scene.status();
  RunOptions options;
  options.out_dir = alone;
  ASSERT_TRUE(RunScene(*scene, options).ok());
  EXPECT_THAT(CompareTrees(alone, one + "/run_0004"), ::testing::IsEmpty());

  // Different runs really differ: in their seeds, and in the noise of their measurements.
  EXPECT_NE(ReadFileOrDie(one + "/run_0000/resolved_config.json"),
            ReadFileOrDie(one + "/run_0001/resolved_config.json"));
  const std::string imu = "/mav0/imu0/data.csv";
  if (fs::exists(one + "/run_0000" + imu)) {
    EXPECT_NE(ReadFileOrDie(one + "/run_0000" + imu), ReadFileOrDie(one + "/run_0001" + imu));
  }
}

TEST(MonteCarloTest, BatchSummaryListsEveryRunWithSeedsAndAggregates) {
  const BatchPlan plan = MakeTestPlan(3);
  const std::string out = TempDir("summary");
  RunBatch(plan, out, 2);
  auto summary = ReadJsonFile(out + "/batch_summary.json");
  ASSERT_TRUE(summary.ok()) << summary.status();
  EXPECT_EQ((*summary)["runs"].get<int64_t>(), 3);
  EXPECT_EQ((*summary)["scene"].get<std::string>(), "mc_test");
  ASSERT_EQ((*summary)["per_run"].size(), 3u);
  // The times are in batch_timing.json, so that batch_summary.json is reproducible.
  auto timings = ReadJsonFile(out + "/batch_timing.json");
  ASSERT_TRUE(timings.ok()) << timings.status();
  EXPECT_EQ(WithoutTimings(*summary), *summary);
  ASSERT_EQ((*timings)["per_run"].size(), 3u);
  EXPECT_TRUE((*timings)["aggregates"]["time_s"].contains("total"));
  for (int64_t k = 0; k < 3; ++k) {
    const nlohmann::json& run = (*summary)["per_run"][k];
    EXPECT_EQ(run["run_index"].get<int64_t>(), k);
    EXPECT_EQ(run["dir"].get<std::string>(), RunFolderName(k, 3));
    EXPECT_EQ(run["seeds"], RunSeedsJson(kScene, k));
    // Whatever the run reported (read back from its own summary) is carried over unchanged.
    auto own = ReadJsonFile(out + "/" + RunFolderName(k, 3) + "/summary.json");
    ASSERT_TRUE(own.ok());
    for (const char* key : {"counts", "built"}) {
      if (own->contains(key)) {
        EXPECT_EQ(run[key], (*own)[key]) << key;
      }
    }
    auto timing = ReadJsonFile(out + "/" + RunFolderName(k, 3) + "/timing.json");
    ASSERT_TRUE(timing.ok()) << timing.status();
    EXPECT_EQ((*timings)["per_run"][k]["dir"].get<std::string>(), RunFolderName(k, 3));
    EXPECT_EQ((*timings)["per_run"][k]["time_s"], *timing);
  }
}

TEST(MonteCarloTest, AggregatesAreMeanMedianMinMaxOfTheRuns) {
  PlannedBatch batch;
  batch.scene = kScene;
  batch.runs = 3;
  const std::vector<nlohmann::json> runs = {
      {{"counts", {{"imu", 10}}}, {"time_s", {{"total", 1.0}}}},
      {{"counts", {{"imu", 30}}}, {"time_s", {{"total", 2.0}}}},
      {{"counts", {{"imu", 20}}}, {"time_s", {{"total", 6.0}}}}};
  const nlohmann::json summary = BatchSummaryJson(batch, runs);
  const nlohmann::json& imu = summary["aggregates"]["counts"]["imu"];
  EXPECT_DOUBLE_EQ(imu["sum"].get<double>(), 60.0);
  EXPECT_DOUBLE_EQ(imu["mean"].get<double>(), 20.0);
  EXPECT_DOUBLE_EQ(imu["median"].get<double>(), 20.0);
  EXPECT_DOUBLE_EQ(imu["min"].get<double>(), 10.0);
  EXPECT_DOUBLE_EQ(imu["max"].get<double>(), 30.0);
  const nlohmann::json& total = summary["aggregates"]["time_s"]["total"];
  EXPECT_DOUBLE_EQ(total["mean"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(total["median"].get<double>(), 2.0);
}

TEST(MonteCarloTest, ResumingAKilledBatchSkipsCompleteRunsAndRedoesTheInterruptedOne) {
  const BatchPlan plan = MakeTestPlan(5);
  const std::string reference = TempDir("reference");
  RunBatch(plan, reference, 1);

  // The state a kill leaves: runs 0 and 1 complete, run 2 half-written in its staging folder
  // (and a stale "previous output" folder of run 3 from an interrupted swap), no summary.
  const std::string out = TempDir("killed");
  ASSERT_TRUE(WritePlan(plan, out).ok());
  ExecuteOptions first_two;
  first_two.end_item = 2;
  ASSERT_TRUE(ExecuteRuns(plan, out, first_two).ok());
  fs::create_directories(out + "/run_0002.partial-4242");
  WriteFileOrDie(out + "/run_0002.partial-4242/summary.json", "{\"half\":");
  fs::create_directories(out + "/run_0003.old-4242");
  // A marker shows whether a complete run is kept (a redone run would replace its folder).
  WriteFileOrDie(out + "/run_0001/kept.marker", "");

  auto resumed = ExecuteRuns(plan, out, ExecuteOptions{});
  ASSERT_TRUE(resumed.ok()) << resumed.status();
  EXPECT_EQ(resumed->skipped, 2);
  EXPECT_EQ(resumed->ran, 3);
  EXPECT_EQ(resumed->cleaned_leftovers, 2);
  EXPECT_TRUE(fs::exists(out + "/run_0001/kept.marker"));
  fs::remove(out + "/run_0001/kept.marker");
  ASSERT_TRUE(MergeSummaries(plan, out).ok());
  EXPECT_THAT(CompareTrees(reference, out), ::testing::IsEmpty());
}

TEST(MonteCarloTest, ALeftoverOfAnotherTasksRunIsLeftAlone) {
  const BatchPlan plan = MakeTestPlan(4);
  const std::string out = TempDir("foreign");
  ASSERT_TRUE(WritePlan(plan, out).ok());
  fs::create_directories(out + "/run_0003.partial-99");  // run 3 belongs to another task
  ExecuteOptions task0;
  task0.end_item = 2;
  auto result = ExecuteRuns(plan, out, task0);
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(result->cleaned_leftovers, 0);
  EXPECT_TRUE(fs::exists(out + "/run_0003.partial-99"));
}

// A second process running the same runs into the same folder would remove the first one's
// staging folders as an interrupted run's: it is refused while the first holds the runs' lock,
// and runs other than those still go ahead (array tasks own disjoint runs).
TEST(MonteCarloTest, RunsAnotherProcessIsRunningAreRefused) {
  const BatchPlan plan = MakeTestPlan(4);
  const std::string out = TempDir("locked");
  ASSERT_TRUE(WritePlan(plan, out).ok());
  // The other process: a lock on runs 1 and 2 through a file description of its own.
  const int other = open((out + "/" + kMonteCarloLockFile).c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(other, 0);
  struct flock range = {};
  range.l_type = F_WRLCK;
  range.l_whence = SEEK_SET;
  range.l_start = 1;
  range.l_len = 2;
  ASSERT_EQ(fcntl(other, F_OFD_SETLK, &range), 0);
  fs::create_directories(out + "/run_0001.partial-99");  // its run in progress
  auto refused = ExecuteRuns(plan, out, ExecuteOptions{});
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(refused.status().message()),
              HasSubstr("another process is running runs 1 to 2 of this batch"));  // its runs
  EXPECT_TRUE(fs::exists(out + "/run_0001.partial-99"));
  ExecuteOptions last;
  last.first_item = 3;
  auto result = ExecuteRuns(plan, out, last);
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->ran, 1);
  close(other);  // the other process ends: the runs are free again
  auto resumed = ExecuteRuns(plan, out, ExecuteOptions{});
  ASSERT_TRUE(resumed.ok()) << resumed.status();
  EXPECT_EQ(resumed->cleaned_leftovers, 1);
  EXPECT_EQ(resumed->ran, 3);
}

// A caught signal (the cancel flag) stops the batch: no run is left half written, the finished
// ones stay, and the same batch again resumes to the end.
TEST(MonteCarloTest, ACancelledBatchKeepsItsFinishedRunsAndResumes) {
  const BatchPlan plan = MakeTestPlan(3);
  const std::string out = BatchWithItsFirstRunDone(plan, "cancelled");
  std::atomic<bool> cancel{true};
  ExecuteOptions interrupted;
  interrupted.cancel = &cancel;
  auto stopped = ExecuteRuns(plan, out, interrupted);
  ASSERT_FALSE(stopped.ok());
  EXPECT_EQ(stopped.status().code(), absl::StatusCode::kCancelled);
  EXPECT_THAT(std::string(stopped.status().message()), HasSubstr("resumes"));
  EXPECT_TRUE(fs::exists(out + "/run_0000/summary.json"));
  EXPECT_FALSE(fs::exists(out + "/run_0001"));
  cancel = false;
  auto resumed = ExecuteRuns(plan, out, interrupted);
  ASSERT_TRUE(resumed.ok()) << resumed.status();
  EXPECT_EQ(resumed->skipped, 1);
  EXPECT_EQ(resumed->ran, 2);
}

TEST(MonteCarloTest, MergeNamesTheMissingRuns) {
  const BatchPlan plan = MakeTestPlan(3);
  const std::string out = BatchWithItsFirstRunDone(plan, "missing");
  const absl::Status merged = MergeSummaries(plan, out);
  EXPECT_EQ(merged.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(merged.message()), HasSubstr("run_0001, run_0002"));
  EXPECT_FALSE(fs::exists(out + "/batch_summary.json"));
}

TEST(MonteCarloTest, AFolderOfAnotherSceneIsNotResumed) {
  const std::string out = TempDir("other_scene");
  ASSERT_TRUE(WritePlan(MakeTestPlan(2), out).ok());
  nlohmann::json other = kScene;
  other["trajectory"]["duration_s"] = 5.0;
  auto plan = MakePlan(other, "other", "", nullptr, 2);
  ASSERT_TRUE(plan.ok());
  EXPECT_EQ(WritePlan(*plan, out).code(), absl::StatusCode::kFailedPrecondition);
  // More runs of the same scene extend the batch; fewer would leave the others on disk outside
  // its summary.
  EXPECT_TRUE(WritePlan(MakeTestPlan(4), out).ok());
  const absl::Status fewer = WritePlan(MakeTestPlan(3), out);
  EXPECT_EQ(fewer.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(fewer.message()),
              HasSubstr("holds a batch planned for 4 runs; --runs=3 cannot shrink it (run 3 "
                        "would fall outside its summary)"));
  EXPECT_TRUE(WritePlan(MakeTestPlan(4), out).ok());
}

// A folder that is not a batch (a simulate output, a folder of data) is not written into; an
// empty one is.
TEST(MonteCarloTest, AFolderThatIsNotABatchIsNotWrittenInto) {
  const std::string out = TempDir("not_a_batch");
  WriteFileOrDie(out + "/notes.txt", "precious");
  const absl::Status refused = WritePlan(MakeTestPlan(2), out);
  EXPECT_EQ(refused.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(refused.message()),
              HasSubstr("exists and is not a Monte Carlo batch (no batch_plan.json; it holds 1 "
                        "entry: notes.txt)"));
  EXPECT_FALSE(fs::exists(out + "/batch_plan.json"));
  EXPECT_TRUE(WritePlan(MakeTestPlan(2), TempDir("empty_folder")).ok());
  // The batch's own lock, taken before its plan is written, is not a foreign entry.
  const std::string fresh = TempDir("locked_first");
  auto lock = BatchLock::Acquire(fresh, 0, 2);
  ASSERT_TRUE(lock.ok()) << lock.status();
  EXPECT_TRUE(WritePlan(MakeTestPlan(2), fresh).ok());
  ExecuteOptions locked;
  locked.items_locked = true;
  auto result = ExecuteRuns(MakeTestPlan(2), fresh, locked);
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->ran, 2);
}

TEST(MonteCarloTest, SweepExpandsIntoOneBatchPerSetting) {
  auto sweep = ParseSweep(nlohmann::json::parse(R"([
      {"name": "short", "patch": {"trajectory": {"duration_s": 2.0}}},
      {"name": "long", "patch": {"trajectory": {"duration_s": 6.0}}}])"),
                          "sweep");
  ASSERT_TRUE(sweep.ok());
  const BatchPlan plan = MakeTestPlan(2, &*sweep);
  ASSERT_EQ(plan.batches.size(), 2u);
  EXPECT_EQ(plan.TotalRuns(), 4);
  EXPECT_EQ(plan.Locate(3), std::make_pair(size_t{1}, int64_t{1}));
  const std::string out = TempDir("sweep");
  RunBatch(plan, out, 2);
  for (const char* name : {"short", "long"}) {
    EXPECT_TRUE(fs::exists(std::string(out) + "/" + name + "/batch_summary.json")) << name;
  }
  auto resolved = ReadJsonFile(out + "/long/run_0001/resolved_config.json");
  ASSERT_TRUE(resolved.ok());
  EXPECT_DOUBLE_EQ((*resolved)["trajectory"]["duration_s"].get<double>(), 6.0);
  auto summary = ReadJsonFile(out + "/sweep_summary.json");
  ASSERT_TRUE(summary.ok());
  EXPECT_EQ((*summary)["batches"].size(), 2u);
}

TEST(MonteCarloTest, ABadSweepSettingFailsBeforeAnythingRuns) {
  auto sweep = ParseSweep(
      nlohmann::json::parse(R"([{"name": "bad", "patch": {"trajectory": {"speed": 1}}}])"), "s");
  ASSERT_TRUE(sweep.ok());
  auto plan = MakePlan(kScene, "scene.json", "", &*sweep, 2);
  ASSERT_FALSE(plan.ok());
  EXPECT_THAT(std::string(plan.status().message()), HasSubstr("bad"));
  EXPECT_THAT(std::string(plan.status().message()), HasSubstr("trajectory.speed"));
}

TEST(MonteCarloTest, SceneErrorsNameTheSceneLineExceptWhereTheSweepSetsTheValue) {
  const std::string text =
      "{\"trajectory\": {\"type\": \"figure_eight\", \"duration_s\": 4.0},\n"
      "  \"imu\": {\"rate_hz\": -200, \"gravity\": -1}}\n";
  const nlohmann::json scene = nlohmann::json::parse(text);
  const JsonLines lines(text);
  const PathLocator locate = [&lines](absl::string_view path) { return lines.Describe(path); };
  auto alone = MakePlan(scene, "scene.json", "", nullptr, 2, locate);
  ASSERT_FALSE(alone.ok());
  EXPECT_THAT(std::string(alone.status().message()),
              HasSubstr("imu.rate_hz: -200 is out of range: must be > 0 (line 2)"));
  // The setting gives rate_hz: its error is not the scene file's line; gravity's still is.
  auto sweep = ParseSweep(
      nlohmann::json::parse(R"([{"name": "s", "patch": {"imu": {"rate_hz": -5}}}])"), "s");
  ASSERT_TRUE(sweep.ok());
  auto swept = MakePlan(scene, "scene.json", "", &*sweep, 2, locate);
  ASSERT_FALSE(swept.ok());
  const std::string message(swept.status().message());
  EXPECT_THAT(message, HasSubstr("imu.rate_hz: -5 is out of range: must be > 0\n"));
  EXPECT_THAT(message, HasSubstr("imu.gravity: -1 is out of range"));
  EXPECT_THAT(message, HasSubstr("(line 2)"));
}

TEST(SlurmScriptTest, ArrayCoversEveryRunInBlocksWithTheThrottle) {
  SlurmJobOptions options;
  options.worker_binary = "/opt/visim/monte_carlo";
  options.runs_per_task = 3;
  options.max_parallel_tasks = 2;
  options.worker_args = {"--plugin=/opt/it's.so"};
  auto script = SbatchScript(options, "/data/mc", 10);
  ASSERT_TRUE(script.ok()) << script.status();
  EXPECT_EQ(ArrayTaskCount(10, 3), 4);
  EXPECT_THAT(*script, HasSubstr("#SBATCH --array=0-3%2\n"));
  EXPECT_THAT(*script, HasSubstr("#SBATCH --output=/data/mc/slurm/task_%A_%a.log\n"));
  EXPECT_THAT(*script, HasSubstr("--task_index=\"${SLURM_ARRAY_TASK_ID}\""));
  EXPECT_THAT(*script, HasSubstr("--runs_per_task=3"));
  EXPECT_THAT(*script, HasSubstr("'--plan=/data/mc/batch_plan.json'"));
  EXPECT_THAT(*script, HasSubstr("'--plugin=/opt/it'\\''s.so'"));
  EXPECT_FALSE(SbatchScript(options, "/data/my runs", 10).ok());
  options.runs_per_task = 0;
  EXPECT_FALSE(SbatchScript(options, "/data/mc", 10).ok());
}

}  // namespace
}  // namespace visim::batch
