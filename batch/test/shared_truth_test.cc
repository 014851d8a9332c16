// The shared layout of a Monte Carlo batch against the full one: the same data, read by the
// same tools, with the seed-independent files written once.

#include "batch/shared_truth.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "base/input_file.h"
#include "base/json_file.h"
#include "base/status_macros.h"
#include "batch/monte_carlo.h"
#include "batch/plan.h"
#include "batch/test/tree_compare.h"
#include "eval/evaluation.h"
#include "eval/evaluation_report.h"
#include "eval/monte_carlo_stats.h"
#include "eval/trajectory_io.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "reader/visim_folder.h"

namespace visim::batch {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::ReadFileOrDie;
using testing::WriteFileOrDie;

// Two cameras, so the per-camera files are covered for more than cam0.
const nlohmann::json kScene = nlohmann::json::parse(R"({
  "name": "shared_test",
  "trajectory": {"type": "lissajous", "duration_s": 4.0},
  "imu": {"rate_hz": 200},
  "cameras": {"cameras": [{}, {}]},
  "seeds": {"state_init": 3, "perturb": 5, "measurements": 7}
})");
constexpr int kRuns = 3;

std::string TempDir(const std::string& name) {
  const char* tmp = std::getenv("TEST_TMPDIR");
  const std::string dir = std::string(tmp != nullptr ? tmp : "/tmp") + "/" + name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

BatchPlan MakeTestPlan(RunLayout layout, const nlohmann::json& scene = kScene) {
  auto plan = MakePlan(scene, "test scene", "", nullptr, kRuns);
  EXPECT_TRUE(plan.ok()) << plan.status();
  plan->layout = layout;
  return *plan;
}

absl::Status RunBatch(const BatchPlan& plan, const std::string& out) {
  VISIM_RETURN_IF_ERROR(WritePlan(plan, out));
  ExecuteOptions options;
  options.jobs = 2;
  VISIM_RETURN_IF_ERROR(ExecuteRuns(plan, out, options).status());
  return MergeSummaries(plan, out);
}

// Relative paths of the entries below `dir` for which `keep(status)` holds, sorted.
template <typename Keep>
std::set<std::string> EntriesBelow(const std::string& dir, Keep keep) {
  std::set<std::string> out;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir)) {
    if (keep(e.symlink_status())) out.insert(e.path().lexically_relative(dir).generic_string());
  }
  return out;
}

// A full and a shared batch of the same plan, made once for all tests of this file.
class SharedLayoutTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new std::string(TempDir("layouts"));
    ASSERT_TRUE(RunBatch(MakeTestPlan(RunLayout::kFull), *root_ + "/full").ok());
    ASSERT_TRUE(RunBatch(MakeTestPlan(RunLayout::kShared), *root_ + "/shared").ok());
  }
  static std::string Full(const std::string& rel = "") { return *root_ + "/full/" + rel; }
  static std::string Shared(const std::string& rel = "") { return *root_ + "/shared/" + rel; }
  static std::string* root_;
};
std::string* SharedLayoutTest::root_ = nullptr;

TEST_F(SharedLayoutTest, TheSeedIndependentFilesAreSharedAndTheRestIsPerRun) {
  const std::set<std::string> shared =
      EntriesBelow(Shared("shared"), [](fs::file_status s) { return fs::is_regular_file(s); });
  const std::set<std::string> expected_shared = {"calibration/camchain-imucam.yaml",
                                                 "calibration/camchain-imucam_perturbed.yaml",
                                                 "calibration/imu.yaml",
                                                 "calibration/imu_perturbed.yaml",
                                                 "calibration/kalibr_imu_chain.yaml",
                                                 "calibration/kalibr_imu_chain_perturbed.yaml",
                                                 "calibration/kalibr_imucam_chain.yaml",
                                                 "calibration/kalibr_imucam_chain_perturbed.yaml",
                                                 "calibration/perturbed.json",
                                                 "calibration/true.json",
                                                 "groundtruth_tum.txt",
                                                 "manifest.json",
                                                 "mav0/cam0/data.csv",
                                                 "mav0/cam0/sensor.yaml",
                                                 "mav0/cam1/data.csv",
                                                 "mav0/cam1/sensor.yaml",
                                                 "mav0/state_groundtruth_estimate0/data.csv",
                                                 "resolved_config.json",
                                                 "summary.json",
                                                 "timing.json"};
  EXPECT_EQ(shared, expected_shared);
  const std::set<std::string> expected_own = {"mav0/cam0/features.csv",
                                              "mav0/cam1/features.csv",
                                              "mav0/imu0/data.csv",
                                              "mav0/imu0/sensor.yaml",
                                              "mav0/pointcloud0/data.csv",
                                              "mav0/state_groundtruth_estimate0/biases.csv",
                                              "resolved_config.json",
                                              "summary.json",
                                              "timing.json"};
  for (int k = 0; k < kRuns; ++k) {
    const std::string run = Shared(RunFolderName(k, kRuns));
    EXPECT_EQ(EntriesBelow(run, [](fs::file_status s) { return fs::is_regular_file(s); }),
              expected_own)
        << run;
    const std::set<std::string> links =
        EntriesBelow(run, [](fs::file_status s) { return fs::is_symlink(s); });
    std::set<std::string> expected_links = expected_shared;
    for (const char* record :
         {"manifest.json", "resolved_config.json", "summary.json", "timing.json"}) {
      expected_links.erase(record);
    }
    EXPECT_EQ(links, expected_links) << run;
    // The run's summary.json names what it links to.
    const nlohmann::json summary = nlohmann::json::parse(ReadFileOrDie(run + "/summary.json"));
    ASSERT_TRUE(summary.contains("shared_files")) << run;
    EXPECT_EQ(summary["shared_files"]["folder"], "../shared");
    const std::vector<std::string> listed = summary["shared_files"]["paths"];
    EXPECT_EQ(std::set<std::string>(listed.begin(), listed.end()), links) << run;
    for (const std::string& link : links) {
      // Relative, so the batch folder can be moved or copied (cp -a, rsync -l) as a whole.
      const std::string target = fs::read_symlink(run + "/" + link).string();
      EXPECT_EQ(target.rfind("../", 0), 0u) << link << " -> " << target;
      EXPECT_TRUE(fs::equivalent(run + "/" + link, Shared("shared/" + link))) << link;
    }
  }
}

// Every file a run holds, its own or linked, has the bytes of the full layout's file of the same
// path (which also proves the shared files do not depend on the seed: runs 1 and 2 link to what
// run 0 wrote); the ground truth joined from its two parts is the 17-column file byte for byte.
TEST_F(SharedLayoutTest, EveryRunHoldsTheFullLayoutsData) {
  for (int k = 0; k < kRuns; ++k) {
    const std::string name = RunFolderName(k, kRuns);
    const std::string full = Full(name), shared = Shared(name);
    for (const fs::directory_entry& e : fs::recursive_directory_iterator(shared)) {
      if (!e.is_regular_file()) continue;
      const std::string rel = e.path().lexically_relative(shared).generic_string();
      if (rel == "summary.json" || rel == "resolved_config.json" || rel == "timing.json" ||
          rel == "mav0/state_groundtruth_estimate0/data.csv" ||
          rel == "mav0/state_groundtruth_estimate0/biases.csv") {
        continue;  // the record of what the run wrote, and the split ground truth (below)
      }
      EXPECT_EQ(ReadFileOrDie(shared + "/" + rel), ReadFileOrDie(full + "/" + rel))
          << name << "/" << rel;
    }
    const std::string gt = "/mav0/state_groundtruth_estimate0/";
    const std::vector<std::string> pose_velocity =
        absl::StrSplit(ReadFileOrDie(shared + gt + "data.csv"), '\n');
    const std::vector<std::string> biases =
        absl::StrSplit(ReadFileOrDie(shared + gt + "biases.csv"), '\n');
    ASSERT_EQ(pose_velocity.size(), biases.size());
    std::string joined;
    for (size_t i = 0; i < biases.size(); ++i) {
      if (biases[i].empty()) continue;
      const size_t comma = biases[i].find(',');
      ASSERT_EQ(pose_velocity[i].substr(0, pose_velocity[i].find(',')), biases[i].substr(0, comma))
          << "row " << i;
      absl::StrAppend(&joined, pose_velocity[i], biases[i].substr(comma), "\n");
    }
    EXPECT_EQ(joined, ReadFileOrDie(full + gt + "data.csv")) << name;
  }
  EXPECT_EQ(ReadFileOrDie(Shared("batch_summary.json")), ReadFileOrDie(Full("batch_summary.json")));
}

TEST_F(SharedLayoutTest, VisimsReaderReadsBothLayoutsAlike) {
  for (int k = 0; k < kRuns; ++k) {
    const std::string name = RunFolderName(k, kRuns);
    absl::StatusOr<VisimFolder> full = ReadVisimFolder(Full(name));
    absl::StatusOr<VisimFolder> shared = ReadVisimFolder(Shared(name));
    ASSERT_TRUE(full.ok()) << full.status();
    ASSERT_TRUE(shared.ok()) << shared.status();
    ASSERT_EQ(full->groundtruth.size(), shared->groundtruth.size());
    ASSERT_GT(full->groundtruth.size(), 100u);
    for (size_t i = 0; i < full->groundtruth.size(); ++i) {
      const TrueStateRecord& a = full->groundtruth[i];
      const TrueStateRecord& b = shared->groundtruth[i];
      ASSERT_EQ(a.t_ns, b.t_ns);
      ASSERT_EQ(a.p_GI, b.p_GI);
      ASSERT_EQ(a.q_GI.coeffs(), b.q_GI.coeffs());
      ASSERT_EQ(a.v_GI, b.v_GI);
      ASSERT_EQ(a.gyro_bias, b.gyro_bias);
      ASSERT_EQ(a.accel_bias, b.accel_bias);
    }
    EXPECT_NE(full->groundtruth.back().gyro_bias, Eigen::Vector3d::Zero());
    ASSERT_EQ(full->imu.size(), shared->imu.size());
    ASSERT_EQ(full->frame_events.size(), shared->frame_events.size());
    for (size_t i = 0; i < full->frame_events.size(); ++i) {
      ASSERT_EQ(full->frame_events[i].t_imu_ns, shared->frame_events[i].t_imu_ns);
      ASSERT_EQ(full->frame_events[i].frames.size(), shared->frame_events[i].frames.size());
    }
  }
}

// What the reference reader for clients (tools/visim_reader.py, numpy) prints for a folder.
std::string PythonReaderOutput(const std::string& run_dir) {
  const std::string script =
      absl::StrCat(std::getenv("TEST_SRCDIR"), "/visim/tools/visim_reader.py");
  std::string output;
  // Debian's python3 has numpy and PyYAML (python3-numpy, python3-yaml).
  FILE* pipe = popen(absl::StrCat("/usr/bin/python3 ", script, " ", run_dir, " 2>&1").c_str(), "r");
  if (pipe == nullptr) return "";
  char buffer[4096];
  for (size_t n; (n = fread(buffer, 1, sizeof(buffer), pipe)) > 0;) output.append(buffer, n);
  EXPECT_EQ(pclose(pipe), 0) << output;
  return output;
}

TEST_F(SharedLayoutTest, ThePythonReaderReadsBothLayoutsAlike) {
  const std::string name = RunFolderName(2, kRuns);
  const std::string full = PythonReaderOutput(Full(name));
  EXPECT_THAT(full, HasSubstr(", 16], \"groundtruth_sum\""));
  EXPECT_EQ(PythonReaderOutput(Shared(name)), full);
}

// `evaluate`'s numbers (its summary.json) for an estimate against a run's EuRoC ground truth.
std::string EvaluateAgainst(const std::string& run_dir, const std::string& estimate_path) {
  const std::string gt_path = run_dir + "/mav0/state_groundtruth_estimate0/data.csv";
  absl::StatusOr<eval::EvalTrajectory> gt =
      eval::ReadTrajectory(gt_path, eval::TrajectoryFormat::kAuto);
  absl::StatusOr<eval::EvalTrajectory> est =
      eval::ReadTrajectory(estimate_path, eval::TrajectoryFormat::kTum);
  EXPECT_TRUE(gt.ok()) << gt.status();
  EXPECT_TRUE(est.ok()) << est.status();
  if (!gt.ok() || !est.ok()) return "";
  eval::EvaluationOptions options;
  options.rpe_lengths_m = {1.0, 2.0};
  absl::StatusOr<eval::RunEvaluation> run = eval::EvaluateRun(*gt, *est, options);
  EXPECT_TRUE(run.ok()) << run.status();
  if (!run.ok()) return "";
  EXPECT_GT(run->ate.position_m.rmse, 1e-4);  // a real error, not a trivial match
  const std::vector<eval::RunEvaluation> runs = {*run};
  const std::vector<std::string> names = {"estimate"};
  return eval::SummaryJson(names, runs, eval::AggregateRuns(runs, options.confidence), options)
      .dump();
}

TEST_F(SharedLayoutTest, EvaluateGivesBitIdenticalNumbersOnBothLayouts) {
  // An "estimate": run 1's TUM ground truth every 5th pose, bent by a slow drift.
  const std::string name = RunFolderName(1, kRuns);
  const std::vector<std::string> lines =
      absl::StrSplit(ReadFileOrDie(Full(name + "/groundtruth_tum.txt")), '\n');
  std::string estimate;
  for (size_t i = 1; i < lines.size(); i += 5) {
    std::vector<double> v;
    for (absl::string_view field : absl::StrSplit(lines[i], ' ', absl::SkipEmpty())) {
      double x = 0.0;
      ASSERT_TRUE(absl::SimpleAtod(field, &x));
      v.push_back(x);
    }
    if (v.size() != 8) continue;
    absl::StrAppend(&estimate, absl::StrFormat("%.9f %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n",
                                               v[0], v[1] + 0.01 * i * 1e-2, v[2], v[3] - 0.002,
                                               v[4], v[5], v[6], v[7]));
  }
  const std::string path = *root_ + "/estimate.txt";
  WriteFileOrDie(path, estimate);
  const std::string full = EvaluateAgainst(Full(name), path);
  ASSERT_FALSE(full.empty());
  EXPECT_EQ(EvaluateAgainst(Shared(name), path), full);
}

TEST(SharedTruthTest, AMissingOrChangedSharedFileIsNamed) {
  const std::string out = TempDir("broken");
  const BatchPlan plan = MakeTestPlan(RunLayout::kShared);
  ASSERT_TRUE(RunBatch(plan, out).ok());
  const std::string frames = out + "/shared/mav0/cam1/data.csv";
  const std::string kept = ReadFileOrDie(frames);
  fs::remove(frames);
  absl::Status merged = MergeSummaries(plan, out);
  EXPECT_EQ(merged.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(merged.message(), HasSubstr(frames + ": missing"));
  absl::Status resumed = ExecuteRuns(plan, out, ExecuteOptions()).status();
  EXPECT_THAT(resumed.message(), HasSubstr(frames + ": missing"));
  // A reader that opens the run's link says where it leads.
  const std::string link = out + "/run_0001/mav0/cam1/data.csv";
  EXPECT_THAT(
      CheckInputFile(link).message(),
      HasSubstr(link + ": cannot open file: it links to ../../../shared/mav0/cam1/data.csv"));
  absl::StatusOr<VisimFolder> folder = ReadVisimFolder(out + "/run_0001");
  EXPECT_THAT(folder.status().message(), HasSubstr(link));

  WriteFileOrDie(frames, kept);
  EXPECT_TRUE(MergeSummaries(plan, out).ok());
  const std::string truth = out + "/shared/mav0/state_groundtruth_estimate0/data.csv";
  std::ofstream(truth, std::ios::app) << "1,2,3\n";
  merged = MergeSummaries(plan, out);
  EXPECT_THAT(merged.message(), HasSubstr(truth + ": changed since the batch wrote it"));
  resumed = ExecuteRuns(plan, out, ExecuteOptions()).status();
  EXPECT_THAT(resumed.message(), HasSubstr(truth + ": changed"));
}

TEST(SharedTruthTest, AWholeMissingSharedFolderIsWrittenAgainByteForByte) {
  const std::string out = TempDir("rewrite");
  const BatchPlan plan = MakeTestPlan(RunLayout::kShared);
  ASSERT_TRUE(RunBatch(plan, out).ok());
  const std::string before = ReadFileOrDie(out + "/shared/manifest.json");
  fs::remove_all(out + "/shared");
  EXPECT_THAT(MergeSummaries(plan, out).message(), HasSubstr(out + "/shared: missing"));
  // The runs are complete, so resuming only writes the shared folder again.
  absl::StatusOr<ExecuteResult> resumed = ExecuteRuns(plan, out, ExecuteOptions());
  ASSERT_TRUE(resumed.ok()) << resumed.status();
  EXPECT_EQ(resumed->skipped, kRuns);
  EXPECT_EQ(ReadFileOrDie(out + "/shared/manifest.json"), before);
  EXPECT_TRUE(MergeSummaries(plan, out).ok());
}

TEST(SharedTruthTest, AStaleStagingFolderOfADeadProcessIsRemoved) {
  const std::string out = TempDir("stale");
  const BatchPlan plan = MakeTestPlan(RunLayout::kShared);
  ASSERT_TRUE(WritePlan(plan, out).ok());  // a batch begun, then killed
  char host[256] = {};
  ASSERT_EQ(gethostname(host, sizeof(host) - 1), 0);
  // PIDs above the kernel's pid_max (4194304 at most) belong to no process.
  const std::string stale = absl::StrCat(out, "/shared.partial-", host, "-999999999");
  fs::create_directories(stale + "/shared/mav0");
  const std::string other_host = out + "/shared.partial-elsewhere-1";
  fs::create_directories(other_host);
  ASSERT_TRUE(RunBatch(plan, out).ok());
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(other_host));  // maybe still being written on that host
}

TEST(SharedTruthTest, APerturbedCalibrationStaysWithItsRun) {
  nlohmann::json scene = kScene;
  scene["perturbation"] = {{"enabled", true}};
  const std::string out = TempDir("perturbed");
  ASSERT_TRUE(RunBatch(MakeTestPlan(RunLayout::kShared, scene), out).ok());
  EXPECT_FALSE(fs::exists(out + "/shared/calibration"));
  EXPECT_TRUE(
      fs::is_regular_file(fs::symlink_status(out + "/run_0001/calibration/perturbed.json")));
  EXPECT_NE(ReadFileOrDie(out + "/run_0001/calibration/perturbed.json"),
            ReadFileOrDie(out + "/run_0002/calibration/perturbed.json"));
}

TEST(SharedTruthTest, ThePlanRecordsTheLayoutAndAResumeMustKeepIt) {
  const BatchPlan shared = MakeTestPlan(RunLayout::kShared);
  EXPECT_EQ(PlanToJson(shared)["layout"], "shared");
  // A full plan is written as before the shared layout existed, and an old plan reads as full.
  const BatchPlan full = MakeTestPlan(RunLayout::kFull);
  EXPECT_FALSE(PlanToJson(full).contains("layout"));
  absl::StatusOr<BatchPlan> read = PlanFromJson(PlanToJson(full), "plan");
  ASSERT_TRUE(read.ok());
  EXPECT_EQ(read->layout, RunLayout::kFull);
  nlohmann::json bad = PlanToJson(shared);
  bad["layout"] = "compact";
  EXPECT_THAT(PlanFromJson(bad, "plan.json").status().message(), HasSubstr("\"compact\""));

  const std::string out = TempDir("relayout");
  ASSERT_TRUE(WritePlan(full, out).ok());
  absl::Status status = WritePlan(shared, out);
  EXPECT_EQ(status.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(status.message(), HasSubstr("--layout=full"));
}

}  // namespace
}  // namespace visim::batch
