// The `monte_carlo` command line: --csv_compression reaches every euroc output of the scene,
// whether the scene names it as an object or as a bare "euroc"; --max_output_gb refuses a batch
// whose estimate is over it before anything is written, and a batch larger than the disk's free
// space is warned about.

#include <filesystem>
#include <map>
#include <set>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/tool_runner.h"

namespace visim::testing {
namespace {

// The folder of the batch's one run.
std::string OnlyRun(const std::string& batch) {
  for (const auto& entry : std::filesystem::directory_iterator(batch)) {
    if (entry.path().filename().string().rfind("run_", 0) == 0) return entry.path().string();
  }
  return "";
}

TEST(MonteCarloToolTest, CsvCompressionReachesBareAndObjectEurocOutputs) {
  for (const char* euroc : {R"("euroc")", R"({"type": "euroc"})"}) {
    const std::string dir = MakeTempDir("mc_gzip");
    WriteTextFile(dir + "/scene.json",
                  std::string(R"({"trajectory": {"type": "circle"}, "imu": {}, "duration_s": 2,
                                  "outputs": [)") +
                      euroc + "]}");
    const ToolResult r = RunTool("tools/monte_carlo --config=" + dir +
                                 "/scene.json --runs=1 --jobs=1 --layout=full "
                                 "--csv_compression=gzip --progress=none --out=" +
                                 dir + "/mc");
    ASSERT_EQ(r.exit_code, 0) << euroc << "\n" << r.output;
    const std::string run = OnlyRun(dir + "/mc");
    ASSERT_FALSE(run.empty()) << r.output;
    EXPECT_TRUE(std::filesystem::exists(run + "/mav0/imu0/data.csv.gz")) << euroc;
    EXPECT_FALSE(std::filesystem::exists(run + "/mav0/imu0/data.csv")) << euroc;
  }
}

using ::testing::HasSubstr;
using ::testing::Not;

// 2 s of a 1000 Hz IMU: 2000 samples, estimated at 400 bytes each (0.0008 GB a run).
constexpr char kSmallScene[] =
    R"({"trajectory": {"type": "circle", "duration_s": 2}, "start_distance_m": 0,
        "imu": {"rate_hz": 1000}, "outputs": ["euroc"]})";

TEST(MonteCarloToolTest, BatchOverTheOutputLimitIsRefusedBeforeAnythingIsWritten) {
  const std::string dir = MakeTempDir("mc_limit");
  WriteTextFile(dir + "/scene.json", kSmallScene);
  const std::string command = "tools/monte_carlo --config=" + dir +
                              "/scene.json --runs=10 --jobs=1 --progress=none --out=" + dir + "/mc";
  const ToolResult over = RunTool(command + " --max_output_gb=0.005");
  EXPECT_EQ(over.exit_code, 2) << over.output;
  EXPECT_THAT(over.output, HasSubstr("the batch would write about 0.008 GB (10 runs; an upper "
                                     "estimate of plain files, which the shared layout shrinks), "
                                     "over the limit of 0.005 GB"));
  EXPECT_THAT(over.output, HasSubstr("(--max_output_gb)"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/mc"));
  const ToolResult within = RunTool(command + " --max_output_gb=0.01");
  EXPECT_EQ(within.exit_code, 0) << within.output;
  EXPECT_THAT(within.output, Not(HasSubstr("warning")));
  // Resumed, only the runs still to do count: none for the complete batch, 5 when it grows to 15.
  const ToolResult again = RunTool(command + " --max_output_gb=1e-9");
  EXPECT_EQ(again.exit_code, 0) << again.output;
  const std::string grown = "tools/monte_carlo --config=" + dir +
                            "/scene.json --runs=15 --jobs=1 --progress=none --out=" + dir + "/mc";
  const ToolResult refused = RunTool(grown + " --max_output_gb=0.003");
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_THAT(refused.output, HasSubstr("about 0.004 GB (5 of 15 runs still to do;"));
  EXPECT_EQ(RunTool(grown + " --max_output_gb=0.005").exit_code, 0);
  for (const char* limit : {"0", "-1", "nan"}) {
    const ToolResult bad = RunTool(command + " --max_output_gb=" + limit);
    EXPECT_EQ(bad.exit_code, 2) << limit << "\n" << bad.output;
    EXPECT_THAT(bad.output, HasSubstr("expected a number of GB above 0")) << limit;
  }
}

TEST(MonteCarloToolTest, OutputLimitCountsEverySweepSetting) {
  const std::string dir = MakeTempDir("mc_limit_sweep");
  WriteTextFile(dir + "/scene.json", kSmallScene);
  // The second setting runs 4 s: its runs are estimated at twice the first's.
  WriteTextFile(dir + "/sweep.json",
                R"([{"name": "short", "patch": {}},
                    {"name": "long", "patch": {"trajectory": {"duration_s": 4}}}])");
  const ToolResult r =
      RunTool("tools/monte_carlo --config=" + dir + "/scene.json --sweep=" + dir +
              "/sweep.json --runs=5 --progress=none --max_output_gb=0.001 --out=" + dir + "/mc");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("about 0.012 GB (10 runs in 2 batches;"));
}

// A failing sweep setting is named in the message, in either layout.
TEST(MonteCarloToolTest, AFailingSweepSettingIsNamed) {
  const std::string dir = MakeTempDir("mc_bad_setting");
  WriteTextFile(dir + "/scene.json", kSmallScene);
  WriteTextFile(dir + "/sweep.json", R"([{"name": "ok", "patch": {}}, {"name": "crawl",
      "patch": {"dynamics": {"max_speed_m_s": 0.01, "on_violation": "error"}}}])");
  for (const std::string layout : {"shared", "full"}) {
    const ToolResult r =
        RunTool("tools/monte_carlo --config=" + dir + "/scene.json --sweep=" + dir +
                "/sweep.json --runs=2 --jobs=1 --progress=none --layout=" + layout +
                " --out=" + dir + "/mc_" + layout);
    EXPECT_NE(r.exit_code, 0) << r.output;
    const std::string run = layout == "shared" ? "the batch's shared files (run 0): " : "run 0: ";
    EXPECT_THAT(r.output, HasSubstr("monte_carlo: sweep setting \"crawl\", " + run))
        << layout << "\n"
        << r.output;
    EXPECT_THAT(r.output, HasSubstr("(limit 0.01; ")) << layout;
  }
}

// A run folder changed since its run wrote it (a file deleted, a shared link broken: a partial
// copy, a clean-up gone wrong) is not taken as complete: the merge names it, and a resume makes
// it again, to the same bytes.
TEST(MonteCarloToolTest, DamagedRunIsNamedByTheMergeAndMadeAgainOnResume) {
  const std::string dir = MakeTempDir("mc_damaged");
  WriteTextFile(dir + "/scene.json", kSmallScene);
  const std::string batch = dir + "/mc";
  const std::string command = "tools/monte_carlo --config=" + dir +
                              "/scene.json --runs=3 --jobs=1 --progress=none --out=" + batch;
  ASSERT_EQ(RunTool(command).exit_code, 0);
  const std::string imu = batch + "/run_0001/mav0/imu0/data.csv";
  const std::string imu_before = ReadTextFile(imu);
  std::filesystem::remove(imu);
  std::filesystem::remove(batch + "/run_0002/mav0/state_groundtruth_estimate0/data.csv");  // a link
  const ToolResult merge = RunTool("tools/monte_carlo --merge_only --out=" + batch);
  EXPECT_NE(merge.exit_code, 0) << merge.output;
  EXPECT_THAT(merge.output, HasSubstr("2 run(s) not complete (run_0001, run_0002)"));
  EXPECT_THAT(merge.output, HasSubstr("run_0001/mav0 holds "));
  const ToolResult resumed = RunTool(command);
  EXPECT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_THAT(resumed.output, HasSubstr("resumed: 1 run(s) were complete"));
  EXPECT_THAT(resumed.output, HasSubstr("2 run folder(s) had changed since they were written, and "
                                        "were made again"));
  EXPECT_TRUE(ReadTextFile(imu) == imu_before);
  EXPECT_TRUE(
      std::filesystem::exists(batch + "/run_0002/mav0/state_groundtruth_estimate0/data.csv"));
  // A file of the user's inside a run folder is not deleted to remake the run: the resume stops
  // and says what to do.
  WriteTextFile(batch + "/run_0000/mav0/notes.txt", "mine");
  const ToolResult kept = RunTool(command);
  EXPECT_EQ(kept.exit_code, 2) << kept.output;
  EXPECT_THAT(kept.output, HasSubstr("run_0000/mav0 holds "));
  EXPECT_THAT(kept.output, HasSubstr("files were added there; move yours out"));
  EXPECT_EQ(ReadTextFile(batch + "/run_0000/mav0/notes.txt"), "mine");
}

// 20 s along x at 20 Hz, with a 1000 m jump at 10 s when `teleport` (over any platform's limits).
std::string Poses(bool teleport) {
  std::string text = "# t x y z qx qy qz qw\n";
  for (int i = 0; i <= 400; ++i) {
    const double t = 0.05 * i;
    text += std::to_string(t) + " " + std::to_string(t + (teleport && i >= 200 ? 1000.0 : 0.0)) +
            " 0 1 0 0 0 1\n";
  }
  return text;
}

// A scene of `poses` whose dynamics check fails the run when they teleport.
std::string StrictScene(const std::string& poses) {
  return R"({"trajectory": {"type": "bspline_se3", "file": ")" + poses +
         R"("}, "imu": {"rate_hz": 200}, "start_distance_m": 0, "duration_s": 12,
             "dynamics": {"on_violation": "error"}, "outputs": ["euroc"]})";
}

// Every path under `dir` with its bytes (a link as where it leads).
std::map<std::string, std::string> Tree(const std::string& dir) {
  std::map<std::string, std::string> tree;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    const std::string path = entry.path().string().substr(dir.size());
    if (entry.is_symlink()) {
      tree[path] = std::filesystem::read_symlink(entry.path()).string();
    } else if (entry.is_regular_file()) {
      tree[path] = ReadTextFile(entry.path().string());
    } else {
      tree[path] = "(folder)";
    }
  }
  return tree;
}

// A new batch whose scene fails before any run is complete (the dynamics check refuses the
// trajectory; a scene that simulates nothing) removes what it wrote (its plan, its lock file, the
// settings' folders and shared/ folders, the folders it created), so that the fixed scene runs
// into the same --out; a folder the user made stays.
TEST(MonteCarloToolTest, ANewBatchThatFailsBeforeAnyRunLeavesNothingBehind) {
  // Normal, as the resolved input paths the messages name.
  const std::string dir =
      std::filesystem::path(MakeTempDir("mc_failed_new")).lexically_normal().string();
  WriteTextFile(dir + "/poses.txt", Poses(true));
  WriteTextFile(dir + "/scene.json", StrictScene("poses.txt"));
  // The first setting runs (its shared folder is written), the second fails.
  WriteTextFile(dir + "/good.txt", Poses(false));
  WriteTextFile(dir + "/sweep.json", R"([{"name": "good", "patch": {"trajectory": {"file": ")" +
                                         dir + R"(/good.txt"}}}, {"name": "bad", "patch": {}}])");
  WriteTextFile(dir + "/nothing.json", R"({"trajectory": {"type": "circle"}, "outputs": []})");
  const std::string tool = "tools/monte_carlo --runs=2 --jobs=1 --progress=none ";
  for (const std::string& args :
       {"--config=" + dir + "/scene.json", "--config=" + dir + "/scene.json --layout=full",
        "--config=" + dir + "/scene.json --sweep=" + dir + "/sweep.json",
        "--config=" + dir + "/nothing.json"}) {
    const ToolResult r = RunTool(tool + args + " --out=" + dir + "/new/mc");
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
    EXPECT_THAT(r.output, HasSubstr("; no run had finished, so " + dir + "/new/mc is as it was"))
        << args;
    EXPECT_FALSE(std::filesystem::exists(dir + "/new")) << args;
  }
  std::filesystem::create_directory(dir + "/mine");
  const ToolResult mine = RunTool(tool + "--config=" + dir + "/scene.json --out=" + dir + "/mine");
  EXPECT_EQ(mine.exit_code, 2) << mine.output;
  EXPECT_TRUE(std::filesystem::is_directory(dir + "/mine"));
  EXPECT_TRUE(std::filesystem::is_empty(dir + "/mine"));

  // Fixed, the same command runs into the same folder.
  WriteTextFile(dir + "/poses.txt", Poses(false));
  const ToolResult fixed = RunTool(tool + "--config=" + dir + "/scene.json --out=" + dir + "/mine");
  EXPECT_EQ(fixed.exit_code, 0) << fixed.output;
  EXPECT_TRUE(std::filesystem::exists(dir + "/mine/batch_summary.json"));
}

// A batch that was there before is never removed by a failing command: a scene of a different
// batch is refused with every file of the earlier one as it was.
TEST(MonteCarloToolTest, AFailingSceneLeavesAnEarlierBatchAsItWas) {
  // Normal, as the resolved input paths the messages name.
  const std::string dir =
      std::filesystem::path(MakeTempDir("mc_failed_earlier")).lexically_normal().string();
  WriteTextFile(dir + "/poses.txt", Poses(false));
  WriteTextFile(dir + "/scene.json", StrictScene("poses.txt"));
  const std::string tool =
      "tools/monte_carlo --runs=2 --jobs=1 --progress=none --out=" + dir + "/mc";
  ASSERT_EQ(RunTool(tool + " --config=" + dir + "/scene.json").exit_code, 0);
  const auto before = Tree(dir + "/mc");
  WriteTextFile(dir + "/teleport.txt", Poses(true));
  WriteTextFile(dir + "/bad.json", StrictScene("teleport.txt"));
  const ToolResult r = RunTool(tool + " --config=" + dir + "/bad.json");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("holds a batch of a different scene or sweep"));
  EXPECT_THAT(r.output, Not(HasSubstr("is as it was")));
  EXPECT_TRUE(Tree(dir + "/mc") == before);
}

// The runs read the scene's files again and again: an --out holding one (the scene, the sweep, a
// pose file in a subfolder) is refused before anything is written.
TEST(MonteCarloToolTest, AnOutputFolderHoldingAnInputIsRefused) {
  // Normal, as the resolved input paths the messages name.
  const std::string dir =
      std::filesystem::path(MakeTempDir("mc_out_holds_input")).lexically_normal().string();
  std::filesystem::create_directories(dir + "/mc/poses");
  WriteTextFile(dir + "/mc/poses/good.txt", Poses(false));
  WriteTextFile(dir + "/scene.json", StrictScene("mc/poses/good.txt"));
  const ToolResult pose = RunTool("tools/monte_carlo --config=" + dir +
                                  "/scene.json --runs=1 --progress=none --out=" + dir + "/mc");
  EXPECT_EQ(pose.exit_code, 2) << pose.output;
  EXPECT_THAT(pose.output, HasSubstr(dir + "/mc: is or holds " + dir +
                                     "/mc/poses/good.txt, which this run reads (trajectory.file)"));
  std::filesystem::create_directory(dir + "/sweeps");
  WriteTextFile(dir + "/sweeps/sweep.json", R"([{"name": "a", "patch": {}}])");
  WriteTextFile(dir + "/plain.json", kSmallScene);
  const ToolResult sweep =
      RunTool("tools/monte_carlo --config=" + dir + "/plain.json --sweep=" + dir +
              "/sweeps/sweep.json --runs=1 --progress=none --out=" + dir + "/sweeps");
  EXPECT_EQ(sweep.exit_code, 2) << sweep.output;
  EXPECT_THAT(sweep.output, HasSubstr("/sweeps/sweep.json, which this run reads (--sweep)"));
  EXPECT_EQ(Listing(dir + "/sweeps"), std::set<std::string>{"sweep.json"});
  EXPECT_EQ(Listing(dir + "/mc"), std::set<std::string>{"poses"});
}

TEST(MonteCarloToolTest, BatchLargerThanTheFreeDiskSpaceIsWarnedAbout) {
  const std::string dir = MakeTempDir("mc_disk");
  // 1e9 s of a 1000 Hz IMU: about 400 TB a run, more than any disk here has free. The Slurm script
  // is only written (nothing runs), and the full layout has no shared files to write first.
  WriteTextFile(dir + "/scene.json",
                R"({"trajectory": {"type": "circle", "duration_s": 1e9}, "start_distance_m": 0,
                    "imu": {"rate_hz": 1000}, "outputs": ["euroc"]})");
  const ToolResult r = RunTool("tools/monte_carlo --config=" + dir +
                               "/scene.json --runs=2 --layout=full --slurm --slurm_submit=false "
                               "--max_output_gb=1e9 --progress=none --out=" +
                               dir + "/mc");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("monte_carlo: warning: the batch may write up to 8e+05 GB (2 "
                                  "runs; an upper estimate), and "));
  EXPECT_THAT(r.output, HasSubstr(dir + "/mc has "));
  EXPECT_THAT(r.output, HasSubstr(" GB free"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/mc/slurm/job.sbatch"));
}

// A user plugin's exception mid-run (tests/plugins/faulty_plugins.h) fails the batch with the
// exception's message and the run it came from: in the shared layout the batch's shared files,
// written first from run 0, in the full layout run 0 itself. The run's half-written folder goes
// as on any failed run.
TEST(MonteCarloToolTest, PluginExceptionDuringARunFailsItNamingTheRunAndLeavesNoPartialFolder) {
  for (const std::string layout : {"shared", "full"}) {
    const std::string dir = MakeTempDir("mc_throws_" + layout);
    WriteTextFile(dir + "/scene.json",
                  R"({"trajectory": {"type": "circle"}, "duration_s": 2,
                      "imu": {"gyro_noise": [{"type": "faulty", "fault": "run_throws"}]},
                      "outputs": ["euroc"]})");
    const ToolResult r =
        RunTool("tools/monte_carlo --plugin=tests/faulty_plugins.so --config=" + dir +
                "/scene.json --runs=1 --jobs=1 --progress=none --layout=" + layout +
                " --out=" + dir + "/mc");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    const std::string run = layout == "shared" ? "the batch's shared files (run 0)" : "run 0";
    EXPECT_THAT(r.output, HasSubstr("monte_carlo: " + run +
                                    ": a plugin threw an exception during the run: noise table "
                                    "index 100; no output written"))
        << layout;
    EXPECT_THAT(r.output, Not(HasSubstr("terminate called")));
    if (std::filesystem::exists(dir + "/mc")) {
      for (const auto& entry : std::filesystem::recursive_directory_iterator(dir + "/mc")) {
        EXPECT_THAT(entry.path().string(), Not(HasSubstr("partial"))) << r.output;
        EXPECT_THAT(entry.path().string(), Not(HasSubstr("imu0"))) << r.output;
      }
    }
  }
}

}  // namespace
}  // namespace visim::testing
