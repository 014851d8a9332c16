// The `allan` command line on a simulated static IMU: it recovers the configured white-noise
// densities, writes its CSV files (with the configured values) and the plot, labels B as
// derived and prints the configured B beside it, and rejects bad input with exit code 2.

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/tool_runner.h"

namespace visim::testing {
namespace {

constexpr char kAllan[] = "tools/allan";

TEST(AllanToolTest, RecoversWhiteNoiseAndWritesCsvAndPlot) {
  const std::string dir = MakeTempDir("allan");
  // 2000 s at 100 Hz: the 1 s cluster has ~2000 independent averages per channel, so the
  // estimated white density scatters by about 1.6 % / sqrt(2) -- the 3 % bound is ~3 sigma.
  const ToolResult r = RunTool(std::string(kAllan) +
                               " --rate_hz=100 --duration_s=2000 --gyro_noise_density=1e-3"
                               " --accel_noise_density=2e-2 --out_csv=" +
                               dir + "/allan.csv --plot=" + dir + "/allan.png");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::istringstream fits(ReadTextFile(dir + "/allan_fit.csv"));
  std::string line;
  std::getline(fits, line);  // header
  int channels = 0;
  while (std::getline(fits, line)) {
    const size_t comma = line.find(',');
    ASSERT_NE(comma, std::string::npos) << line;
    const std::string name = line.substr(0, comma);
    const double white = std::stod(line.substr(comma + 1));
    const double expected = name.rfind("gyro", 0) == 0 ? 1e-3 : 2e-2;
    EXPECT_NEAR(white, expected, 0.03 * expected) << name;
    // The configured values ride along (columns 6 to 8): N as given, K the flag default, and no
    // bias instability (empty: the noise chain has no Gauss-Markov bias).
    const std::vector<std::string> fields = absl::StrSplit(line, ',');
    ASSERT_EQ(fields.size(), 8u) << line;
    EXPECT_EQ(std::stod(fields[5]), expected) << name;
    EXPECT_EQ(std::stod(fields[6]), name.rfind("gyro", 0) == 0 ? 1.9393e-5 : 3.0e-3) << name;
    EXPECT_EQ(fields[7], "") << name;
    ++channels;
  }
  EXPECT_EQ(channels, 6);
  // B is labelled as derived from the curve, not as a modelled bias instability.
  EXPECT_THAT(r.output, ::testing::HasSubstr("B derived"));
  EXPECT_THAT(r.output, ::testing::HasSubstr("N configured"));
  // Next to the derived B, the configured one: none for this IMU.
  EXPECT_THAT(r.output, ::testing::HasSubstr("B configured"));
  EXPECT_THAT(r.output, ::testing::ContainsRegex("gyro_x( +[^ ]+){5} +none "));
  EXPECT_GT(std::filesystem::file_size(dir + "/allan.csv"), 1000u);
  ASSERT_TRUE(std::filesystem::exists(dir + "/allan.png")) << r.output;
  EXPECT_EQ(ReadTextFile(dir + "/allan.png").substr(1, 3), "PNG");
  EXPECT_GT(std::filesystem::file_size(dir + "/allan.png"), 10000u);
}

TEST(AllanToolTest, PrintsTheConfiguredBiasInstabilityOfAGaussMarkovBias) {
  const std::string dir = MakeTempDir("allan_gm");
  // Gyro: white noise plus a Gauss-Markov bias given as a datasheet value (deg/h); accel: white
  // noise plus one given as sigma.
  WriteTextFile(dir + "/imu.json", R"({
    "rate_hz": 100,
    "gyro_noise": [{"type": "white", "noise_density": 1e-3},
                   {"type": "gauss_markov", "bias_instability_deg_per_h": 36, "tau": 50}],
    "accel_noise": [{"type": "white", "noise_density": 1e-2},
                    {"type": "gauss_markov", "sigma": 2e-3, "tau": 50}]
  })");
  const ToolResult r =
      RunTool(std::string(kAllan) + " --imu_config=" + dir +
              "/imu.json --duration_s=200 --plot= --out_csv=" + dir + "/allan.csv");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::istringstream fits(ReadTextFile(dir + "/allan_fit.csv"));
  std::string line;
  std::getline(fits, line);
  EXPECT_EQ(line.substr(line.rfind(',') + 1), "configured_bias_instability");
  int channels = 0;
  while (std::getline(fits, line)) {
    const double configured = std::stod(line.substr(line.rfind(',') + 1));
    // 36 deg/h = 1e-2 deg/s = 1.745e-4 rad/s.
    const double expected = line.rfind("gyro", 0) == 0 ? 36.0 / 3600.0 * M_PI / 180.0 : 2e-3;
    EXPECT_NEAR(configured, expected, 1e-12 * expected) << line;
    ++channels;
  }
  EXPECT_EQ(channels, 6);
  EXPECT_THAT(r.output, ::testing::ContainsRegex("accel_x( +[^ ]+){5} +0.002 "));
}

// What a record cannot show is said, not printed as a fitted 0: a random walk in 1 s, and any
// noise in a moving IMU's log (a sine of 1 rad/s), whose deviation rises with the averaging time.
TEST(AllanToolTest, UnresolvedTermsAndAMovingLogAreWarned) {
  const std::string dir = MakeTempDir("allan_warnings");
  const ToolResult short_record =
      RunTool(std::string(kAllan) + " --duration_s=1 --plot= --out_csv=" + dir + "/short.csv 2>&1");
  ASSERT_EQ(short_record.exit_code, 0) << short_record.output;
  EXPECT_THAT(short_record.output,
              ::testing::ContainsRegex("warning: K of [a-z_, ]*gyro_x[a-z_, ]* is not resolved"));
  EXPECT_THAT(short_record.output, ::testing::ContainsRegex("gyro_x +[0-9.e-]+ +[0-9.e-]+ +- "));
  EXPECT_THAT(short_record.output, ::testing::Not(::testing::HasSubstr("rises from")));

  std::string log = "#timestamp [ns],wx,wy,wz,ax,ay,az\n";
  for (int k = 0; k < 4000; ++k) {
    const double t = k * 0.005, s = std::sin(t);
    log += absl::StrCat(int64_t{1000000000} + int64_t{5000000} * k, ",", s, ",", s, ",", s, ",", s,
                        ",", s, ",", 9.81 + s, "\n");
  }
  WriteTextFile(dir + "/moving.csv", log);
  const ToolResult moving =
      RunTool(std::string(kAllan) + " --input_csv=" + dir + "/moving.csv --plot= --out_csv=" + dir +
              "/moving_allan.csv 2>&1");
  ASSERT_EQ(moving.exit_code, 0) << moving.output;
  EXPECT_THAT(moving.output, ::testing::HasSubstr("rises from the shortest averaging time"));
  EXPECT_THAT(moving.output, ::testing::HasSubstr("none of N, K, B is read from it"));
  EXPECT_THAT(ReadTextFile(dir + "/moving_allan_fit.csv"),
              ::testing::HasSubstr("\ngyro_x,,,,,,,\n"));  // nothing read, nothing configured
  // The log's configuration, given, fills the configured columns.
  WriteTextFile(dir + "/imu.json", R"({"rate_hz": 200,
      "gyro_noise": [{"type": "openvins", "noise_density": 2e-4, "random_walk": 3e-5}],
      "accel_noise": [{"type": "openvins", "noise_density": 2e-3, "random_walk": 4e-3}]})");
  const ToolResult configured =
      RunTool(std::string(kAllan) + " --input_csv=" + dir + "/moving.csv --imu_config=" + dir +
              "/imu.json --plot= --out_csv=" + dir + "/configured_allan.csv 2>&1");
  ASSERT_EQ(configured.exit_code, 0) << configured.output;
  EXPECT_THAT(ReadTextFile(dir + "/configured_allan_fit.csv"),
              ::testing::HasSubstr("\ngyro_x,,,,,2e-04,3e-05,\n"));
  EXPECT_THAT(configured.output, ::testing::ContainsRegex("accel_z +- +0.002 +- +0.004 "));
}

TEST(AllanToolTest, BadInputExitsTwo) {
  EXPECT_EQ(RunTool(std::string(kAllan) + " --no_such_flag").exit_code, 2);
  const ToolResult missing = RunTool(std::string(kAllan) + " --input_csv=/nonexistent/imu.csv");
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_THAT(missing.output, ::testing::HasSubstr("/nonexistent/imu.csv"));
  // A log's --imu_config is read, not ignored.
  const std::string dir = MakeTempDir("allan_bad_config");
  std::string log = "#timestamp [ns],wx,wy,wz,ax,ay,az\n";
  for (int k = 0; k < 100; ++k) log += absl::StrCat(int64_t{5000000} * k, ",0,0,0,0,0,9.81\n");
  WriteTextFile(dir + "/still.csv", log);
  const ToolResult no_config =
      RunTool(std::string(kAllan) + " --input_csv=" + dir +
              "/still.csv --imu_config=/nonexistent/imu.json --plot= --out_csv=" + dir + "/a.csv");
  EXPECT_EQ(no_config.exit_code, 2) << no_config.output;
  EXPECT_THAT(no_config.output, ::testing::HasSubstr("/nonexistent/imu.json"));
}

}  // namespace
}  // namespace visim::testing
