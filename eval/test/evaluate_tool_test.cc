// Runs the built `evaluate` tool as a user would: exit codes, the files it writes, the plot.

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/str_split.h"
#include "eval/evaluation.h"
#include "eval/test/synthetic.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tools/cpp/runfiles/runfiles.h"

namespace visim::eval {
namespace {

using ::testing::HasSubstr;

struct Result {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string TempPath(const std::string& name) {
  return std::string(std::getenv("TEST_TMPDIR")) + "/" + name;
}

std::string ReadAll(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

class EvaluateToolTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::string error;
    runfiles_.reset(bazel::tools::cpp::runfiles::Runfiles::CreateForTest(&error));
    ASSERT_NE(runfiles_, nullptr) << error;
    tool_ = runfiles_->Rlocation("visim/tools/evaluate");

    // Ground truth at 20 Hz; three runs with consistent covariances, in a frame turned about
    // gravity and shifted from the ground truth's (as a VIO's is).
    const std::vector<StampedPose> gt = testing::MakeHelix(400, 50'000'000);
    testing::WriteTumFile(TempPath("gt.txt"), gt);
    const Eigen::Matrix3d R = testing::RotationFromVector(Eigen::Vector3d(0.0, 0.0, 0.9));
    for (int r = 0; r < 3; ++r) {
      testing::Gaussian noise(40 + r);
      EvalTrajectory est;
      for (const StampedPose& truth : gt) {
        const Eigen::Matrix3d P_p = noise.Covariance(1e-4, 4e-4);
        const Eigen::Matrix3d P_o = noise.Covariance(1e-6, 4e-6);
        StampedPose pose = truth;
        pose.p_GI -= P_p.llt().matrixL() * noise.Next3();
        pose.q_GI =
            truth.q_GI *
            Eigen::Quaterniond(testing::RotationFromVector(-(P_o.llt().matrixL() * noise.Next3())));
        est.poses.push_back(pose);
        est.cov_position.push_back(R.transpose() * P_p * R);
        est.cov_orientation.push_back(P_o);
      }
      est.poses = testing::Transform(est.poses, R.transpose(), Eigen::Vector3d(3, 2, 1));
      testing::WriteOpenVinsPathFile(TempPath("est_" + std::to_string(r) + ".txt"), est);
    }
  }

  static Result Run(const std::vector<std::string>& args) {
    std::vector<std::string> argv = {tool_};
    argv.insert(argv.end(), args.begin(), args.end());
    return RunArgv(argv);
  }

  static Result RunArgv(std::vector<std::string> argv) {
    std::vector<char*> c_argv;
    for (std::string& a : argv) c_argv.push_back(a.data());
    c_argv.push_back(nullptr);
    const std::string out_path = TempPath("stdout.txt");
    const std::string err_path = TempPath("stderr.txt");
    const pid_t pid = fork();
    if (pid == 0) {
      const int out = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int err = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(out, STDOUT_FILENO);
      dup2(err, STDERR_FILENO);
      execv(c_argv[0], c_argv.data());
      _exit(127);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    Result result;
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    result.out = ReadAll(out_path);
    result.err = ReadAll(err_path);
    return result;
  }

  static std::unique_ptr<bazel::tools::cpp::runfiles::Runfiles> runfiles_;
  static std::string tool_;
};

std::unique_ptr<bazel::tools::cpp::runfiles::Runfiles> EvaluateToolTest::runfiles_;
std::string EvaluateToolTest::tool_;

TEST_F(EvaluateToolTest, EvaluatesSeveralRunsAndPlots) {
  const std::string out = TempPath("out_mc");
  // Both spellings of a repeated flag: --est=FILE and --est FILE.
  const Result r = Run({"--gt=" + TempPath("gt.txt"), "--est=" + TempPath("est_0.txt"), "--est",
                        TempPath("est_1.txt"), "--est=" + TempPath("est_2.txt"), "--align=se3",
                        "--rpe_lengths=2,5", "--out=" + out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("ATE pos"));
  EXPECT_THAT(r.out, HasSubstr("over 3 runs"));
  // The output says which alignment the NEES used and which NEES test is the consistency test.
  EXPECT_THAT(r.out, HasSubstr("alignment se3 (ATE, RPE); NEES after posyaw alignment"));
  EXPECT_THAT(r.out, HasSubstr("consistency test, across the 3 runs at each of 400 stamps"));
  EXPECT_THAT(r.out, HasSubstr("which filter errors are not"));

  // The summary holds what the library computes from the same files.
  const nlohmann::json summary = nlohmann::json::parse(ReadAll(out + "/summary.json"));
  ASSERT_EQ(summary["runs"].size(), 3u);
  const EvalTrajectory gt = *ReadTrajectory(TempPath("gt.txt"), TrajectoryFormat::kAuto);
  EvaluationOptions options;
  options.rpe_lengths_m = {2.0, 5.0};
  const RunEvaluation run1 =
      *EvaluateRun(gt, *ReadTrajectory(TempPath("est_1.txt"), TrajectoryFormat::kAuto), options);
  EXPECT_EQ(summary["runs"][1]["ate"]["position_rmse_m"].get<double>(), run1.ate.position_rmse_m);
  EXPECT_EQ(summary["runs"][1]["rpe"][1]["position_rmse_m"].get<double>(),
            run1.rpe[1].position_rmse_m);
  EXPECT_EQ(summary["runs"][1]["nees"]["mean_position"].get<double>(), run1.nees.mean_position);
  // Consistent estimates: the Monte Carlo average NEES is near 3.
  EXPECT_NEAR(summary["aggregate"]["anees"]["mean_position"].get<double>(), 3.0, 0.3);

  for (const char* name : {"errors_0.csv", "errors_2.csv", "runs.csv", "anees.csv"}) {
    EXPECT_FALSE(ReadAll(out + "/" + name).empty()) << name;
  }
  // A real PNG with content (an empty figure at this size is already tens of kB).
  const std::string png = ReadAll(out + "/errors.png");
  ASSERT_GT(png.size(), 10000u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  // The top-down view's positions and the errors after the NEES alignment are in the series.
  const std::string series = ReadAll(out + "/errors_0.csv");
  EXPECT_THAT(series.substr(0, series.find('\n')),
              HasSubstr(",gt_x,gt_y,gt_z,est_x,est_y,est_z,nees_pos_err_x,"));
}

TEST_F(EvaluateToolTest, OneRunStatesWhatItsNeesBoundsAssume) {
  const std::string out = TempPath("out_one");
  const Result r = Run({"--gt=" + TempPath("gt.txt"), "--est=" + TempPath("est_0.txt"),
                        "--nees_align=se3", "--noplot", "--out=" + out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("NEES after se3 alignment"));
  EXPECT_THAT(r.out, HasSubstr("if the samples were independent"));
  EXPECT_THAT(r.out, HasSubstr("consecutive filter errors are correlated"));
  const nlohmann::json summary = nlohmann::json::parse(ReadAll(out + "/summary.json"));
  EXPECT_EQ(summary["options"]["nees_alignment"], "se3");
  EXPECT_EQ(summary["runs"][0]["nees"]["alignment"], "se3");
}

TEST_F(EvaluateToolTest, PlotCanBeSkipped) {
  const std::string out = TempPath("out_noplot");
  const Result r = Run({"--gt=" + TempPath("gt.txt"), "--est=" + TempPath("est_0.txt"),
                        "--align=posyaw", "--noplot", "--out=" + out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  struct stat info;
  EXPECT_NE(stat((out + "/errors.png").c_str(), &info), 0);
  EXPECT_FALSE(ReadAll(out + "/summary.json").empty());
}

// A binary copied without its runfiles has no plot script: that is said before any work (exit
// 2, naming the flags), and --plot_script or --noplot run it. A script that fails costs the
// results nothing: they are written, with a warning.
TEST_F(EvaluateToolTest, APlotThatCannotBeDrawnIsSaidUpFrontOrCostsOnlyThePlot) {
  const std::string copy = TempPath("copied_evaluate");
  std::filesystem::copy_file(tool_, copy, std::filesystem::copy_options::overwrite_existing);
  const std::vector<std::string> without_runfiles = {
      "/usr/bin/env",           "-u", "RUNFILES_DIR", "-u",
      "RUNFILES_MANIFEST_FILE", "-u", "TEST_SRCDIR",  copy};
  const auto run_copy = [&](const std::vector<std::string>& args) {
    std::vector<std::string> argv = without_runfiles;
    argv.push_back("--gt=" + TempPath("gt.txt"));
    argv.push_back("--est=" + TempPath("est_0.txt"));
    argv.insert(argv.end(), args.begin(), args.end());
    return RunArgv(argv);
  };
  const std::string lost = TempPath("out_copied");
  Result r = run_copy({"--out=" + lost});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("tools/plot_errors.py not found with the tool"));
  EXPECT_THAT(r.err, HasSubstr("pass --plot_script=PATH to it, or --noplot to draw no plot"));
  EXPECT_FALSE(std::filesystem::exists(lost));
  r = run_copy({"--noplot", "--out=" + lost});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(lost + "/summary.json"));

  const std::string failing = TempPath("failing_plot.py");
  std::ofstream(failing) << "import sys\nsys.exit(4)\n";
  const std::string kept = TempPath("out_failing_plot");
  r = run_copy({"--plot_script=" + failing, "--python=/usr/bin/python3", "--out=" + kept});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("warning: no errors.png: the plot script failed (exit status 4)"));
  EXPECT_TRUE(std::filesystem::exists(kept + "/summary.json"));
  EXPECT_TRUE(std::filesystem::exists(kept + "/runs.csv"));
}

TEST_F(EvaluateToolTest, BadUsageExitsWithTwo) {
  const std::string gt = "--gt=" + TempPath("gt.txt");
  const std::string est = "--est=" + TempPath("est_0.txt");
  const std::string out = "--out=" + TempPath("out_bad");
  struct Case {
    std::vector<std::string> args;
    const char* message;
  };
  const Case cases[] = {
      {{est, out}, "--gt is required"},
      {{gt, out}, "--est is required"},
      {{gt, est}, "--out is required"},
      {{gt, est, out, "--align=se2"}, "unknown alignment 'se2'"},
      {{gt, est, out, "--nees_align=yaw"}, "unknown alignment 'yaw'"},
      {{gt, est, out, "--progress=fancy"}, "--progress=fancy: expected auto, bar, lines or none"},
      {{gt, est, out, "--format=kitti"}, "unknown trajectory format"},
      {{gt, est, out, "--rpe_lengths=2,-1"}, "not a positive length"},
      {{gt, est, out, "--no_such_flag=1"}, "unknown flag --no_such_flag"},
      {{gt, est, out, "--est_std=" + TempPath("gt.txt")}, "ov_state format only"},
      {{gt, est, out, "stray"}, "unexpected argument stray"},
  };
  for (const Case& c : cases) {
    const Result r = Run(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.message << "\n" << r.err;
    EXPECT_THAT(r.err, HasSubstr(c.message));
  }
}

TEST_F(EvaluateToolTest, BadInputFilesExitWithTwoNamingTheLine) {
  const std::string bad = TempPath("bad_est.txt");
  std::ofstream(bad) << "# t x y z qx qy qz qw\n1.0 0 0 0 0 0 0 1\n2.0 0 0 0 0 0 0 1\n"
                     << "3.0 0 0 x 0 0 0 1\n";
  Result r = Run({"--gt=" + TempPath("gt.txt"), "--est=" + bad, "--format=ov_path",
                  "--out=" + TempPath("out_badfile")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("bad_est.txt:4: z 'x' is not a number"));

  r = Run({"--gt=" + TempPath("missing.txt"), "--est=" + TempPath("est_0.txt"),
           "--out=" + TempPath("out_missing")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("missing.txt"));

  // No common time base: nothing associates.
  const std::string shifted = TempPath("shifted.txt");
  std::vector<StampedPose> poses = testing::MakeHelix(50, 50'000'000, 900'000'000'000);
  testing::WriteTumFile(shifted, poses);
  r = Run({"--gt=" + TempPath("gt.txt"), "--est=" + shifted, "--out=" + TempPath("out_shift")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("share a time base"));
}

// Quaternions 1 % off unit (as VINS-Mono writes them) are refused with the flag that accepts
// them, and read with it, in every format; an estimate of two poses is refused as too short.
TEST_F(EvaluateToolTest, QuaternionNormToleranceIsAFlag) {
  std::vector<StampedPose> poses = testing::MakeHelix(400, 50'000'000);
  const std::string exact = TempPath("exact.txt"), scaled = TempPath("scaled.txt");
  testing::WriteTumFile(exact, poses);
  for (StampedPose& pose : poses) pose.q_GI.coeffs() *= 1.01;
  testing::WriteTumFile(scaled, poses);
  EvalTrajectory scaled_path;
  scaled_path.poses = poses;
  testing::WriteOpenVinsPathFile(TempPath("scaled_ov.txt"), scaled_path);
  for (const std::string& est : {scaled, TempPath("scaled_ov.txt")}) {
    const std::string format = est == scaled ? "tum" : "ov_path";
    Result r = Run({"--gt=" + TempPath("gt.txt"), "--est=" + est, "--format=" + format,
                    "--plot=false", "--out=" + TempPath("out_q_strict")});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_THAT(r.err, HasSubstr("quaternion_norm_tolerance accepts and normalises such rows"));
    r = Run({"--gt=" + TempPath("gt.txt"), "--est=" + est, "--format=" + format, "--plot=false",
             "--quaternion_norm_tolerance=0.02", "--out=" + TempPath("out_q_" + format)});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    // Accepted, and said so, as simulate says it of a scene's pose file.
    EXPECT_THAT(r.err, HasSubstr("warning: " + est + ":"));
    EXPECT_THAT(
        r.err, HasSubstr(": 400 quaternions were off unit by more than 0.001 and were normalised"));
  }
  // Normalised, the scaled quaternions are the ground truth's again: orientation error at
  // rounding level (ate_ori_deg, the sixth column), not the 0.57 degrees of a 1 % scale read raw.
  const std::vector<std::string> lines =
      absl::StrSplit(ReadAll(TempPath("out_q_tum/runs.csv")), '\n', absl::SkipEmpty());
  ASSERT_EQ(lines.size(), 2u);
  const std::vector<std::string> fields = absl::StrSplit(lines[1], ',');
  ASSERT_GT(fields.size(), 5u);
  EXPECT_LT(std::stod(fields[5]), 1e-12) << lines[1];
  Result r = Run({"--gt=" + TempPath("gt.txt"), "--est=" + exact, "--plot=false",
                  "--quaternion_norm_tolerance=0.6", "--out=" + TempPath("out_q_bad")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("--quaternion_norm_tolerance must be in (0, 0.5]"));

  const std::string two = TempPath("two.txt");
  testing::WriteTumFile(two, testing::MakeHelix(2, 50'000'000));
  r = Run({"--gt=" + TempPath("gt.txt"), "--est=" + two, "--plot=false",
           "--out=" + TempPath("out_two")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("only 2 poses, need at least 3 (for an evaluation)"));
}

// As simulate's --out: a file is not replaced, nor a folder of other files (without
// --overwrite); an earlier result is replaced as a whole, so no file of it is left over.
TEST_F(EvaluateToolTest, TheOutputFolderIsReplacedWholeAndOnlyIfItIsAnEarlierResult) {
  const std::string gt = "--gt=" + TempPath("gt.txt");
  const std::string file = TempPath("a_file");
  std::ofstream(file) << "not a folder";
  Result r = Run({gt, "--est=" + TempPath("est_0.txt"), "--noplot", "--out=" + file});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("a_file: exists and is not a folder"));
  EXPECT_EQ(ReadAll(file), "not a folder");

  const std::string data = TempPath("data");
  mkdir(data.c_str(), 0755);
  std::ofstream(data + "/notes.txt") << "precious";
  r = Run({gt, "--est=" + TempPath("est_0.txt"), "--noplot", "--out=" + data});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("is not an earlier result (no runs.csv"));
  EXPECT_EQ(ReadAll(data + "/notes.txt"), "precious");
  // A simulation's output (it holds summary.json) is not an earlier result either.
  std::ofstream(data + "/summary.json") << "{}";
  r = Run({gt, "--est=" + TempPath("est_0.txt"), "--noplot", "--out=" + data});
  EXPECT_EQ(r.exit_code, 2) << r.err;

  const std::string out = TempPath("out_twice");
  r = Run({gt, "--est=" + TempPath("est_0.txt"), "--est=" + TempPath("est_1.txt"), "--noplot",
           "--out=" + out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(ReadAll(out + "/errors_1.csv").empty());
  r = Run({gt, "--est=" + TempPath("est_0.txt"), "--noplot", "--out=" + out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  struct stat info;
  EXPECT_NE(stat((out + "/errors_1.csv").c_str(), &info), 0) << "a file of the earlier result";
  EXPECT_FALSE(ReadAll(out + "/errors_0.csv").empty());
  r = Run({gt, "--est=" + TempPath("est_0.txt"), "--noplot", "--overwrite", "--out=" + data});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(stat((data + "/notes.txt").c_str(), &info), 0);
}

}  // namespace
}  // namespace visim::eval
