// Bad input to the `simulate` tool: a malformed scene, a missing trajectory file, an unwritable
// output folder, a trajectory too short for the start rule, a trajectory over the platform's
// limits with "on_violation": "error", and an output that fails once the run has begun writing.
// Each gives a clear error and a non-zero exit, and leaves the output folder of an earlier run
// byte-identical (and no staging folder behind).

#include <fcntl.h>
#include <linux/fs.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/e2e_util.h"
#include "tests/tool_runner.h"

namespace visim::e2e {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::visim::testing::Listing;
using ::visim::testing::MakeTempDir;
using ::visim::testing::ReadTextFile;
using ::visim::testing::RunTool;
using ::visim::testing::ToolResult;
using ::visim::testing::WriteTextFile;

constexpr char kSimulate[] = "tools/simulate";

// The trajectory file the example scenes use, absolute (the scenes written here live in a
// temporary folder).
std::string TrajectoryFile() {
  return std::filesystem::absolute("trajectory/testdata/tum_corridor1_t0ns_qnorm.txt").string();
}

std::string GoodScene() {
  return R"({"trajectory": {"type": "bspline_se3", "file": ")" + TrajectoryFile() +
         R"("}, "imu": {"rate_hz": 400}, "duration_s": 2.0})";
}

class BadInputTest : public ::testing::Test {
 protected:
  // An earlier, successful run into dir_/out.
  void SetUp() override {
    dir_ = MakeTempDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    out_ = dir_ + "/out";
    WriteTextFile(dir_ + "/good.json", GoodScene());
    const ToolResult r = Simulate(dir_ + "/good.json", out_);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    before_ = ReadFolder(out_);
    ASSERT_GE(before_.size(), 8u);
    listing_ = Listing(dir_);
  }

  static ToolResult Simulate(const std::string& config, const std::string& out) {
    return RunTool(std::string(kSimulate) + " --config=" + config + " --out=" + out);
  }

  // Runs `scene` (JSON text) into the earlier run's folder and expects a bad-input failure.
  ToolResult FailWith(const std::string& scene) {
    WriteTextFile(dir_ + "/bad.json", scene);
    listing_.insert("bad.json");
    return Simulate(dir_ + "/bad.json", out_);
  }

  void ExpectEarlierOutputIntact() {
    const auto after = ReadFolder(out_);
    ASSERT_EQ(after.size(), before_.size());
    for (const auto& [path, bytes] : before_) {
      auto it = after.find(path);
      ASSERT_NE(it, after.end()) << path << " was removed";
      EXPECT_TRUE(bytes == it->second) << path << " was changed";
    }
    EXPECT_EQ(Listing(dir_), listing_) << "files left beside the output folder";
  }

  std::string dir_, out_;
  std::map<std::string, std::string> before_;
  std::set<std::string> listing_;
};

TEST_F(BadInputTest, MalformedSceneNamesLineAndColumn) {
  const ToolResult r =
      FailWith("{\n  \"trajectory\": {\"type\": \"bspline_se3\"\n  \"imu\": {}\n}\n");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("bad.json:3:"));
  EXPECT_THAT(r.output, HasSubstr("malformed JSON"));
  ExpectEarlierOutputIntact();
}

TEST_F(BadInputTest, InvalidValuesAreAllReportedWithTheirPaths) {
  const ToolResult r =
      FailWith(R"({"trajectory": {"type": "bspline_se3", "file": ")" + TrajectoryFile() +
               R"("}, "imu": {"rate_hz": -400, "gravty": 9.81}})");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("imu.rate_hz"));
  EXPECT_THAT(r.output, HasSubstr("imu.gravty: unknown key"));
  ExpectEarlierOutputIntact();
}

// A value outside a field's allowed set (8 or 16 bits) is reported in the same pass as its
// neighbour's range error, not only once that is fixed.
TEST_F(BadInputTest, RenderEffectsErrorsComeInOnePass) {
  const ToolResult r = FailWith(R"({"trajectory": {"type": "circle"}, "imu": {}, "cameras": {},
      "world": {"type": "room", "min": [-10, -10, -1], "max": [10, 10, 3]},
      "render": {"type": "embree", "effects": {"bits": 12, "gain": -1}}})");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("render.effects.bits: 12 is not one of: 8, 16"));
  EXPECT_THAT(r.output, HasSubstr("render.effects.gain: -1 is out of range: must be > 0"));
  ExpectEarlierOutputIntact();
}

TEST_F(BadInputTest, PixelNoiseBeyondAnyImageIsRefused) {
  const ToolResult r =
      FailWith(R"({"trajectory": {"type": "bspline_se3", "file": ")" + TrajectoryFile() +
               R"("}, "cameras": {"cameras": [{"pixel_noise_sigma": 1e308}]}})");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("cameras.cameras[0].pixel_noise_sigma: 1e+308 is out of range"));
  ExpectEarlierOutputIntact();
}

TEST_F(BadInputTest, MissingTrajectoryFileIsNamed) {
  const ToolResult r = FailWith(
      R"({"trajectory": {"type": "bspline_se3", "file": "no_such_trajectory.txt"}, "imu": {}})");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("no_such_trajectory.txt: cannot open"));
  ExpectEarlierOutputIntact();
}

TEST_F(BadInputTest, TrajectoryTooShortForTheStartRule) {
  const ToolResult r = FailWith(R"({"trajectory": {"type": "bspline_se3", "file": ")" +
                                TrajectoryFile() + R"("}, "imu": {}, "start_distance_m": 100000})");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("start_distance_m"));
  EXPECT_THAT(r.output, HasSubstr("start rule"));
  ExpectEarlierOutputIntact();
}

TEST_F(BadInputTest, OutputFailingAfterTheRunStartedLeavesNothingHalfWritten) {
  // The TUM sink rejects a file name with a folder in it when it is built, i.e. after the
  // staging folder exists and the EuRoC sink has opened its files.
  const ToolResult r =
      FailWith(R"({"trajectory": {"type": "bspline_se3", "file": ")" + TrajectoryFile() +
               R"("}, "imu": {}, "duration_s": 2.0, "outputs": [{"type": "euroc"},
                                   {"type": "tum_groundtruth", "file": "sub/gt.txt"}]})");
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("sub/gt.txt"));
  ExpectEarlierOutputIntact();
}

TEST_F(BadInputTest, TwoOutputsOfOneTypeAreRefused) {
  // They wrote the same files over each other, and one summary entry was lost.
  const ToolResult r =
      FailWith(R"({"trajectory": {"type": "bspline_se3", "file": ")" + TrajectoryFile() +
               R"("}, "imu": {}, "duration_s": 2.0, "outputs": [{"type": "euroc"},
                  {"type": "tum_groundtruth"}, {"type": "euroc", "compression": "gzip"}]})");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("outputs[2]: a second \"euroc\" output (outputs[0] is one)"));
  ExpectEarlierOutputIntact();
}

// An empty --out (an unset variable in a script) ran the scene and wrote nothing.
TEST_F(BadInputTest, AnEmptyOutputFolderIsRefused) {
  const ToolResult r = RunTool(std::string(kSimulate) + " --config=" + dir_ + "/good.json --out=");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--out is empty"));
  ExpectEarlierOutputIntact();
}

TEST_F(BadInputTest, OutputBelowARegularFileIsUnwritable) {
  WriteTextFile(dir_ + "/a_file", "not a folder");
  listing_.insert("a_file");
  const ToolResult r = Simulate(dir_ + "/good.json", dir_ + "/a_file/out");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("cannot create output folder"));
  ExpectEarlierOutputIntact();
  EXPECT_EQ(ReadTextFile(dir_ + "/a_file"), "not a folder");
}

TEST_F(BadInputTest, OutputThatIsARegularFileIsNotReplaced) {
  WriteTextFile(dir_ + "/a_file", "not a folder");
  listing_.insert("a_file");
  const ToolResult r = Simulate(dir_ + "/good.json", dir_ + "/a_file");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("not a folder"));
  EXPECT_EQ(ReadTextFile(dir_ + "/a_file"), "not a folder");
  ExpectEarlierOutputIntact();
}

TEST_F(BadInputTest, FolderThatIsNotAVisimOutputIsNotReplaced) {
  // `--out=$HOME/data` deleted that folder and put the run there.
  const std::string data = dir_ + "/data";
  std::filesystem::create_directories(data + "/raw");
  WriteTextFile(data + "/notes.txt", "precious");
  listing_.insert("data");
  const ToolResult r = Simulate(dir_ + "/good.json", data);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr(data + ": exists and is not a visim output (no summary.json; "
                                         "it holds 2 entries, e.g. notes.txt, raw)"));
  EXPECT_THAT(r.output, HasSubstr("--overwrite"));
  EXPECT_EQ(ReadTextFile(data + "/notes.txt"), "precious");
  ExpectEarlierOutputIntact();
  // An earlier output (this fixture's out_) and an empty folder are replaced without asking;
  // --overwrite replaces the data folder.
  std::filesystem::create_directory(dir_ + "/empty");
  listing_.insert("empty");
  EXPECT_EQ(Simulate(dir_ + "/good.json", dir_ + "/empty").exit_code, 0);
  const ToolResult forced = RunTool(std::string(kSimulate) + " --config=" + dir_ +
                                    "/good.json --out=" + data + " --overwrite");
  EXPECT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_FALSE(std::filesystem::exists(data + "/notes.txt"));
  EXPECT_TRUE(std::filesystem::exists(data + "/summary.json"));
}

// A user's files put inside an earlier output (an estimator's results beside the data) went with
// it when the folder was replaced: summary.json lists what the run wrote, and anything else stops
// the replacement unless --overwrite.
TEST_F(BadInputTest, AnEarlierOutputHoldingTheUsersFilesIsNotReplaced) {
  const nlohmann::json summary = nlohmann::json::parse(ReadTextFile(out_ + "/summary.json"));
  ASSERT_TRUE(summary.contains("entries"));
  std::set<std::string> entries(summary["entries"].begin(), summary["entries"].end());
  EXPECT_EQ(entries, Listing(out_));
  WriteTextFile(out_ + "/path_est.txt", "0 0 0 0 0 0 0 1\n");
  std::filesystem::create_directory(out_ + "/ov_results");
  before_ = ReadFolder(out_);
  const ToolResult r = Simulate(dir_ + "/good.json", out_);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr(out_ + ": is an earlier visim output, but holds 2 entries its "
                                         "run did not write (ov_results, path_est.txt)"));
  EXPECT_THAT(r.output, HasSubstr("--overwrite"));
  ExpectEarlierOutputIntact();
  const ToolResult forced = RunTool(std::string(kSimulate) + " --config=" + dir_ +
                                    "/good.json --out=" + out_ + " --overwrite");
  EXPECT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_FALSE(std::filesystem::exists(out_ + "/path_est.txt"));
}

TEST_F(BadInputTest, SignalsRemoveTheStagingFolder) {
  // SIGINT, SIGTERM and SIGHUP left OUT.partial-PID behind (hundreds of MB each).
  WriteTextFile(dir_ + "/long.json",
                R"({"trajectory": {"type": "circle", "duration_s": 10000}, "start_distance_m": 0,
                    "imu": {"rate_hz": 1000}})");
  listing_.insert("long.json");
  for (const char* signal_name : {"INT", "TERM", "HUP"}) {
    // The tool runs in the background; the signal goes once its staging folder exists.
    const ToolResult r =
        RunTool(std::string(kSimulate) + " --config=" + dir_ + "/long.json --out=" + out_ +
                " & pid=$!; for i in $(seq 600); do ls -d " + out_ +
                ".partial-* >/dev/null 2>&1 && break; sleep 0.05; done; kill -" + signal_name +
                " $pid; wait $pid; echo exit=$?");
    EXPECT_THAT(r.output, HasSubstr("exit=")) << signal_name;
    EXPECT_THAT(r.output, Not(HasSubstr("exit=0"))) << signal_name << r.output;
    ExpectEarlierOutputIntact();
  }
}

TEST_F(BadInputTest, StaleStagingFoldersOfDeadProcessesAreSwept) {
  // A SIGKILLed run cannot clean up; the next run into the same --out does. PID 2^22 + 1 is
  // above Linux's largest PID, so no process has it; the test's own PID is alive and kept.
  const std::string dead = out_ + ".partial-4194305";
  const std::string alive = out_ + ".partial-" + std::to_string(getpid());
  std::filesystem::create_directories(dead + "/mav0");
  std::filesystem::create_directories(alive);
  WriteTextFile(dead + "/mav0/data.csv", "half written");
  const ToolResult r = Simulate(dir_ + "/good.json", out_);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dead));
  EXPECT_TRUE(std::filesystem::exists(alive));
  std::filesystem::remove_all(alive);
  // The rerun replaced the earlier output (timing.json differs), so only the listing is checked.
  EXPECT_EQ(Listing(dir_), listing_) << "files left beside the output folder";
}

// A process killed between the commit's two renames left the earlier output aside as
// OUT.old-PID and no OUT: the next run puts it back before anything else (here a run that then
// fails, so the earlier output is what stays).
TEST_F(BadInputTest, AnEarlierOutputLeftAsideByAKilledCommitIsPutBack) {
  std::filesystem::rename(out_, out_ + ".old-4194305");  // a PID no process has (see above)
  const ToolResult r =
      FailWith(R"({"trajectory": {"type": "bspline_se3", "file": ")" + TrajectoryFile() +
               R"("}, "imu": {}, "duration_s": 2.0, "outputs": [{"type": "euroc"},
                                   {"type": "tum_groundtruth", "file": "sub/gt.txt"}]})");
  EXPECT_NE(r.exit_code, 0) << r.output;
  ExpectEarlierOutputIntact();
}

// An --out that is a link (an output kept on another disk) is written through the link: the
// folder it leads to gets the run, and the link stays a link.
TEST_F(BadInputTest, ALinkedOutputFolderIsWrittenThroughTheLink) {
  std::filesystem::create_directories(dir_ + "/disk");
  std::filesystem::create_directory_symlink("disk/out", dir_ + "/linked");
  listing_.insert("disk");
  listing_.insert("linked");
  for (int run = 0; run < 2; ++run) {  // into a folder that does not exist yet, then over it
    const ToolResult r = Simulate(dir_ + "/good.json", dir_ + "/linked");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(std::filesystem::is_symlink(dir_ + "/linked"));
    EXPECT_TRUE(std::filesystem::exists(dir_ + "/disk/out/summary.json"));
    EXPECT_EQ(Listing(dir_ + "/disk"), std::set<std::string>{"out"});
  }
  EXPECT_EQ(Listing(dir_), listing_) << "files left beside the output folder";
}

// --out=. (or a folder holding the working folder) would pull the folder from under the tool
// after the whole run: it is refused before anything runs.
TEST_F(BadInputTest, TheWorkingFolderIsNotAnOutput) {
  const ToolResult r =
      RunTool("cd " + out_ + " && " + std::filesystem::absolute(kSimulate).string() +
              " --config=" + dir_ + "/good.json --out=.");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("is the folder this tool runs in, or holds it"));
  const ToolResult parent =
      RunTool("cd " + out_ + "/mav0 && " + std::filesystem::absolute(kSimulate).string() +
              " --config=" + dir_ + "/good.json --out=" + out_);
  EXPECT_EQ(parent.exit_code, 2) << parent.output;
  // Under `bazel run` the tool starts in its runfiles; the user's folder is
  // BUILD_WORKING_DIRECTORY, and --overwrite would have replaced it.
  const ToolResult bazel_run = RunTool("cd " + dir_ + " && BUILD_WORKING_DIRECTORY=" + out_ + " " +
                                       std::filesystem::absolute(kSimulate).string() +
                                       " --config=" + dir_ + "/good.json --out=. --overwrite");
  EXPECT_EQ(bazel_run.exit_code, 2) << bazel_run.output;
  EXPECT_THAT(bazel_run.output, HasSubstr("is the folder this tool runs in, or holds it"));
  ExpectEarlierOutputIntact();
}

// Makes `dir` unwritable for this process, also as root: file permissions do not bind root, so
// as root the folder gets the immutable attribute (which binds root too). Returns what undoes it.
std::function<void()> MakeUnwritable(const std::string& dir) {
  if (geteuid() != 0) {
    std::filesystem::permissions(dir, std::filesystem::perms::owner_write,
                                 std::filesystem::perm_options::remove);
    return [dir] {
      std::filesystem::permissions(dir, std::filesystem::perms::owner_write,
                                   std::filesystem::perm_options::add);
    };
  }
  const int fd = open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  int flags = 0;
  const bool set = fd >= 0 && ioctl(fd, FS_IOC_GETFLAGS, &flags) == 0 &&
                   (flags |= FS_IMMUTABLE_FL, ioctl(fd, FS_IOC_SETFLAGS, &flags) == 0);
  const int error = errno;
  if (fd >= 0) close(fd);
  if (!set) {
    ADD_FAILURE() << "cannot make " << dir << " immutable as root (" << std::strerror(error)
                  << "): run this test on a file system with the immutable attribute (ext4, xfs)";
    return [] {};
  }
  return [dir] {
    const int undo = open(dir.c_str(), O_RDONLY | O_DIRECTORY);
    int f = 0;
    if (undo >= 0 && ioctl(undo, FS_IOC_GETFLAGS, &f) == 0) {
      f &= ~FS_IMMUTABLE_FL;
      ioctl(undo, FS_IOC_SETFLAGS, &f);
    }
    if (undo >= 0) close(undo);
  };
}

TEST_F(BadInputTest, ReadOnlyParentKeepsTheEarlierOutput) {
  const std::function<void()> restore = MakeUnwritable(dir_);
  const ToolResult r = Simulate(dir_ + "/good.json", out_);
  restore();
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr(dir_));
  ExpectEarlierOutputIntact();
}

// 20 s at 20 Hz along x with a 1000 m jump at 10 s (a teleport between two poses 50 ms apart).
std::string TeleportPoses(const std::string& dir) {
  std::string text = "# t x y z qx qy qz qw\n";
  for (int i = 0; i <= 400; ++i) {
    const double t = 0.05 * i;
    text +=
        std::to_string(t) + " " + std::to_string(t + (i >= 200 ? 1000.0 : 0.0)) + " 0 1 0 0 0 1\n";
  }
  WriteTextFile(dir + "/teleport.txt", text);
  return dir + "/teleport.txt";
}

std::string TeleportScene(const std::string& poses, const std::string& on_violation) {
  return R"({"trajectory": {"type": "bspline_se3", "file": ")" + poses +
         R"("}, "imu": {"rate_hz": 200}, "start_distance_m": 0, "dynamics": {"on_violation": ")" +
         on_violation + R"("}})";
}

TEST_F(BadInputTest, TeleportWithOnViolationErrorIsRefused) {
  const std::string poses = TeleportPoses(dir_);
  listing_.insert("teleport.txt");
  const ToolResult r = FailWith(TeleportScene(poses, "error"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("implausible acceleration"));
  EXPECT_THAT(r.output, HasSubstr("on_violation"));
  ExpectEarlierOutputIntact();
}

// The default ("warn") runs, with one warning line on stderr, and the summary records it.
TEST_F(BadInputTest, TeleportIsWarnedOnStderr) {
  const std::string poses = TeleportPoses(dir_);
  WriteTextFile(dir_ + "/warn.json", TeleportScene(poses, "warn"));
  const ToolResult r = Simulate(dir_ + "/warn.json", dir_ + "/warn_out");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const std::string line = "simulate: warning: trajectory: implausible acceleration";
  const size_t first = r.output.find(line);
  ASSERT_NE(first, std::string::npos) << r.output;
  EXPECT_EQ(r.output.find(line, first + 1), std::string::npos) << "one line per kind";
  EXPECT_THAT(ReadTextFile(dir_ + "/warn_out/summary.json"), HasSubstr("implausible acceleration"));
}

}  // namespace
}  // namespace visim::e2e
