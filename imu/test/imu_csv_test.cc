#include "imu/imu_csv.h"

#include <cstdio>
#include <fstream>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace visim {
namespace {

using ::testing::HasSubstr;

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = std::string(std::getenv("TEST_TMPDIR")) + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(ImuCsvTest, ReadsEurocLayout) {
  const std::string path = WriteTemp(
      "ok.csv",
      "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
      "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n"
      "1403636579758555392,-0.099134701513277898,0.14032447186034408,0.02023470781780044,"
      "8.1476917083333333,-0.37592158333333331,-2.4026292499999999\n"
      "1403636579763555584,-0.099134701513277898,0.14660765060111039,0.014650441064311474,"
      "8.033280791666666,-0.40861041666666664,-2.4026292499999999\n");
  auto log = ReadEurocImuCsv(path);
  ASSERT_TRUE(log.ok()) << log.status();
  ASSERT_EQ(log->t.size(), 2u);
  EXPECT_EQ(log->t[1], 1403636579763555584);
  EXPECT_EQ(log->w[0].y(), 0.14032447186034408);
  EXPECT_EQ(log->a[1].x(), 8.033280791666666);
}

TEST(ImuCsvTest, ErrorsNameFileAndLine) {
  struct Case {
    std::string text, expected;
  } cases[] = {
      {"#h\n1,2,3\n", ":2: expected 7 comma-separated values, got 3"},
      {"1.5,0,0,0,0,0,0\n", ":1: timestamp \"1.5\" is not an integer"},
      {"1,0,0,x,0,0,0\n", ":1: value 4 \"x\" is not a finite number"},
      {"2,0,0,0,0,0,0\n2,0,0,0,0,0,0\n", ":2: timestamp 2 does not increase"},
      {"# only a header\n", "no IMU samples"},
  };
  int i = 0;
  for (const Case& c : cases) {
    const std::string path = WriteTemp("bad" + std::to_string(i++) + ".csv", c.text);
    auto log = ReadEurocImuCsv(path);
    ASSERT_FALSE(log.ok()) << c.text;
    EXPECT_THAT(std::string(log.status().message()), HasSubstr(path)) << c.text;
    EXPECT_THAT(std::string(log.status().message()), HasSubstr(c.expected)) << c.text;
  }
  EXPECT_EQ(ReadEurocImuCsv("/nonexistent/imu.csv").status().code(), absl::StatusCode::kNotFound);
}

}  // namespace
}  // namespace visim
