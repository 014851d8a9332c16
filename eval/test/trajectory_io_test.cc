#include "eval/trajectory_io.h"

#include <cstdlib>
#include <fstream>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace visim::eval {
namespace {

using ::testing::HasSubstr;

std::string TestData(const std::string& name) { return "eval/testdata/" + name; }

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = std::string(std::getenv("TEST_TMPDIR")) + "/" + name;
  std::ofstream(path) << text;
  return path;
}

constexpr TimeNs kT0 = 1413393212255760384;
constexpr TimeNs kDt = 50'000'000;

TEST(TrajectoryIoTest, ReadsAnOpenVinsPathFileWithCovariance) {
  const auto trajectory = ReadOpenVinsPathFile(TestData("ov_path_cov.txt"));
  ASSERT_TRUE(trajectory.ok()) << trajectory.status();
  ASSERT_EQ(trajectory->poses.size(), 4u);
  ASSERT_TRUE(trajectory->has_covariance());
  // Stamps exact to the nanosecond at epoch times, across a blank line.
  for (int i = 0; i < 4; ++i) EXPECT_EQ(trajectory->poses[i].t, kT0 + i * kDt);
  EXPECT_DOUBLE_EQ(trajectory->poses[1].p_GI.x(), 0.1);
  EXPECT_NEAR(trajectory->poses[1].q_GI.z(), 0.0099998333, 1e-9);
  EXPECT_NEAR(trajectory->poses[1].q_GI.norm(), 1.0, 1e-15);
  // Upper triangles: orientation first, then position; symmetric.
  const Eigen::Matrix3d& P_o = trajectory->cov_orientation[2];
  EXPECT_DOUBLE_EQ(P_o(0, 0), 1e-4);
  EXPECT_DOUBLE_EQ(P_o(0, 1), 1e-5);
  EXPECT_DOUBLE_EQ(P_o(1, 0), 1e-5);
  EXPECT_DOUBLE_EQ(P_o(1, 1), 2e-4);
  EXPECT_DOUBLE_EQ(P_o(2, 2), 3e-4);
  const Eigen::Matrix3d& P_p = trajectory->cov_position[2];
  EXPECT_DOUBLE_EQ(P_p(0, 0), 0.011);
  EXPECT_DOUBLE_EQ(P_p(1, 0), 0.001);
  EXPECT_DOUBLE_EQ(P_p(2, 2), 0.031);
}

TEST(TrajectoryIoTest, DetectsEveryFormat) {
  EXPECT_EQ(*DetectTrajectoryFormat(TestData("ov_path_cov.txt")), TrajectoryFormat::kOpenVinsPath);
  EXPECT_EQ(*DetectTrajectoryFormat(TestData("ov_path.txt")), TrajectoryFormat::kTum);
  EXPECT_EQ(*DetectTrajectoryFormat(TestData("euroc_gt.csv")), TrajectoryFormat::kEuroc);
  EXPECT_EQ(*DetectTrajectoryFormat(TestData("ov_state_est.txt")),
            TrajectoryFormat::kOpenVinsState);
  const auto unknown = DetectTrajectoryFormat(WriteTemp("five.txt", "# c\n1 2 3 4 5\n"));
  EXPECT_EQ(unknown.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(unknown.status().message(), HasSubstr("five.txt:2"));
  // A byte order mark before a TUM header, as simulate reads it.
  EXPECT_EQ(*DetectTrajectoryFormat(
                WriteTemp("bom.txt", "\xEF\xBB\xBF# t x y z qx qy qz qw\n0.5 0 0 0 0 0 0 1\n")),
            TrajectoryFormat::kTum);
  // Commas with a time in seconds: neither format, and the message says so.
  const auto commas = DetectTrajectoryFormat(WriteTemp("commas.txt", "0.5,0,0,0,0,0,0,1\n"));
  EXPECT_EQ(commas.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(commas.status().message(), HasSubstr("commas.txt:1: cannot tell the format"));
  EXPECT_THAT(commas.status().message(), HasSubstr("replace the commas with spaces"));
  // A negative stamp is whole nanoseconds too: visim writes them for times before 0.
  const std::string negative = WriteTemp(
      "negative.csv", "#timestamp\n-13097496907,1,2,3,1,0,0,0,0,0,0\n-13095000000,1,2,3,1,0,0,0\n");
  ASSERT_TRUE(DetectTrajectoryFormat(negative).ok());
  EXPECT_EQ(*DetectTrajectoryFormat(negative), TrajectoryFormat::kEuroc);
  const auto read = ReadTrajectory(negative, TrajectoryFormat::kAuto);
  ASSERT_TRUE(read.ok()) << read.status();
  EXPECT_EQ(read->poses.front().t, -13097496907);
}

TEST(TrajectoryIoTest, AllFormatsReadTheSamePoses) {
  const auto tum = ReadTrajectory(TestData("ov_path.txt"), TrajectoryFormat::kAuto);
  const auto euroc = ReadTrajectory(TestData("euroc_gt.csv"), TrajectoryFormat::kAuto);
  const auto state = ReadTrajectory(TestData("ov_state_est.txt"), TrajectoryFormat::kAuto);
  const auto path = ReadTrajectory(TestData("ov_path_cov.txt"), TrajectoryFormat::kAuto);
  ASSERT_TRUE(tum.ok()) << tum.status();
  ASSERT_TRUE(euroc.ok()) << euroc.status();
  ASSERT_TRUE(state.ok()) << state.status();
  ASSERT_TRUE(path.ok()) << path.status();
  EXPECT_FALSE(tum->has_covariance());
  EXPECT_FALSE(state->has_covariance());
  for (const EvalTrajectory* other : {&*euroc, &*state, &*path}) {
    ASSERT_GE(other->poses.size(), 3u);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(other->poses[i].t, tum->poses[i].t);
      EXPECT_LT((other->poses[i].p_GI - tum->poses[i].p_GI).norm(), 1e-15);
      EXPECT_LT(other->poses[i].q_GI.angularDistance(tum->poses[i].q_GI), 1e-12);
    }
  }
}

TEST(TrajectoryIoTest, ReadsAStateFileWithItsStandardDeviations) {
  const auto state = ReadTrajectory(TestData("ov_state_est.txt"), TrajectoryFormat::kOpenVinsState,
                                    TestData("ov_state_std.txt"));
  ASSERT_TRUE(state.ok()) << state.status();
  ASSERT_TRUE(state->has_covariance());
  EXPECT_EQ(state->cov_orientation[1],
            Eigen::Vector3d(1e-4, 4e-4, 9e-4).asDiagonal().toDenseMatrix());
  EXPECT_NEAR(state->cov_position[1](2, 2), 0.09, 1e-17);
  EXPECT_EQ(state->cov_position[1](0, 1), 0.0);
}

struct MalformedCase {
  const char* name;
  const char* text;
  const char* message;  // must appear in the error, with the file:line
};

TEST(TrajectoryIoTest, MalformedPathFilesNameTheFileAndLine) {
  const char* good = "1.0 0 0 0 0 0 0 1\n";
  const MalformedCase cases[] = {
      {"columns.txt", "1.0 0 0 0 0 0 0 1\n2.0 0 0 0 0 0 1\n", "columns.txt:2: 7 columns"},
      {"number.txt", "1.0 0 0 0 0 0 0 1\n2.0 0 zero 0 0 0 0 1\n", "number.txt:2: y 'zero'"},
      {"time.txt", "1.0 0 0 0 0 0 0 1\n1.O 0 0 0 0 0 0 1\n", "time.txt:2: time '1.O'"},
      {"nan.txt", "1.0 0 0 0 0 0 0 1\n2.0 nan 0 0 0 0 0 1\n", "nan.txt:2: x is not finite"},
      {"order.txt", "# c\n2.0 0 0 0 0 0 0 1\n1.5 0 0 0 0 0 0 1\n", "order.txt:3: time 1.5"},
      {"quat.txt", "1.0 0 0 0 0 0 0 1\n2.0 0 0 0 0 0 0 1.1\n", "quat.txt:2: quaternion norm"},
      {"pd.txt",
       "1 0 0 0 0 0 0 1 1 0 0 1 0 1 1 0 0 1 0 1\n2 0 0 0 0 0 0 1 1 0 0 1 0 1 1 2 0 1 0 1\n",
       "pd.txt:2: position covariance is not positive definite"},
      {"mixed.txt", "1 0 0 0 0 0 0 1 1 0 0 1 0 1 1 0 0 1 0 1\n2 0 0 0 0 0 0 1\n",
       "mixed.txt:2: 8 columns, the first line has 20"},
      {"few.txt", good, "few.txt: 1 pose, at least 2"},
      {"wide.txt", "1 0 0 0 0 0 0 1 0\n", "wide.txt:1: 9 columns, expected 8 or 20"},
  };
  for (const MalformedCase& c : cases) {
    const auto result = ReadOpenVinsPathFile(WriteTemp(c.name, c.text));
    EXPECT_EQ(result.status().code(), absl::StatusCode::kInvalidArgument) << c.name;
    EXPECT_THAT(result.status().message(), HasSubstr(c.message)) << c.name;
  }
  EXPECT_EQ(ReadOpenVinsPathFile("no/such/file.txt").status().code(), absl::StatusCode::kNotFound);
}

TEST(TrajectoryIoTest, MalformedStateFilesNameTheFileAndLine) {
  const std::string est = TestData("ov_state_est.txt");
  const auto bad_time = ReadOpenVinsStateFile(est, WriteTemp("std_time.txt",
                                                             "1413393212.255760384 1 1 1 1 1 1\n"
                                                             "1413393212.305760385 1 1 1 1 1 1\n"
                                                             "1413393212.355760384 1 1 1 1 1 1\n"));
  EXPECT_THAT(bad_time.status().message(), HasSubstr("std_time.txt:2: time"));
  const auto bad_sigma =
      ReadOpenVinsStateFile(est, WriteTemp("std_sigma.txt",
                                           "1413393212.255760384 1 1 1 1 1 1\n"
                                           "1413393212.305760384 1 1 1 0 1 1\n"
                                           "1413393212.355760384 1 1 1 1 1 1\n"));
  EXPECT_THAT(bad_sigma.status().message(), HasSubstr("std_sigma.txt:2: standard deviation 0"));
  const auto short_std =
      ReadOpenVinsStateFile(est, WriteTemp("std_short.txt", "1413393212.255760384 1 1 1 1 1 1\n"));
  EXPECT_THAT(short_std.status().message(), HasSubstr("1 lines"));
  const auto short_state = ReadOpenVinsStateFile(WriteTemp("state.txt", "1 0 0 0 1 0 0\n"), "");
  EXPECT_THAT(short_state.status().message(), HasSubstr("state.txt:1: 7 columns"));
  // A std file only goes with the state format.
  EXPECT_EQ(
      ReadTrajectory(TestData("ov_path.txt"), TrajectoryFormat::kTum, TestData("ov_state_std.txt"))
          .status()
          .code(),
      absl::StatusCode::kInvalidArgument);
}

TEST(TrajectoryIoTest, FormatNames) {
  for (TrajectoryFormat f :
       {TrajectoryFormat::kAuto, TrajectoryFormat::kTum, TrajectoryFormat::kEuroc,
        TrajectoryFormat::kOpenVinsPath, TrajectoryFormat::kOpenVinsState}) {
    EXPECT_EQ(*ParseTrajectoryFormat(TrajectoryFormatName(f)), f);
  }
  EXPECT_FALSE(ParseTrajectoryFormat("kitti").ok());
}

TEST(ParseSecondsExactlyTest, ExactNanoseconds) {
  TimeNs t = 0;
  ASSERT_TRUE(ParseSecondsExactly("1403636579.763555584", &t));
  EXPECT_EQ(t, 1403636579763555584);
  ASSERT_TRUE(ParseSecondsExactly("12", &t));
  EXPECT_EQ(t, 12'000'000'000);
  ASSERT_TRUE(ParseSecondsExactly("-0.5", &t));
  EXPECT_EQ(t, -500'000'000);
  ASSERT_TRUE(ParseSecondsExactly(".25", &t));
  EXPECT_EQ(t, 250'000'000);
  // The tenth decimal rounds.
  ASSERT_TRUE(ParseSecondsExactly("1.0000000015", &t));
  EXPECT_EQ(t, 1'000'000'002);
  ASSERT_TRUE(ParseSecondsExactly("1.0000000014999", &t));
  EXPECT_EQ(t, 1'000'000'001);
  ASSERT_TRUE(ParseSecondsExactly("1.5e3", &t));
  EXPECT_EQ(t, 1'500'000'000'000);
  for (const char* bad :
       {"", "-", ".", "1.2.3", "abc", "1,5", "12345678901.0", "9999999999.5", "1e400"}) {
    EXPECT_FALSE(ParseSecondsExactly(bad, &t)) << bad;
  }
}

}  // namespace
}  // namespace visim::eval
