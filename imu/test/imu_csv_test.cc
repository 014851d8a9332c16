#include "imu/imu_csv.h"

#include <zlib.h>

#include <cstdio>
#include <filesystem>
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

// A folder written with "compression": "gzip" holds data.csv.gz: given data.csv (missing) or the
// .gz file itself, the reader reads the text inside, and errors name the .gz file.
TEST(ImuCsvTest, ReadsGzippedFiles) {
  const std::string text = "#h\n10,0.5,0,0,0,0,9.81\n20,0.25,0,0,0,0,9.81\nbad\n";
  const std::string path = std::string(std::getenv("TEST_TMPDIR")) + "/gz/data.csv";
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  gzFile gz = gzopen((path + ".gz").c_str(), "wb");
  ASSERT_NE(gz, nullptr);
  ASSERT_EQ(gzwrite(gz, text.data(), static_cast<unsigned>(text.size())),
            static_cast<int>(text.size()));
  ASSERT_EQ(gzclose(gz), Z_OK);
  for (const std::string& given : {path, path + ".gz"}) {
    auto log = ReadEurocImuCsv(given);
    ASSERT_FALSE(log.ok()) << given;
    EXPECT_THAT(std::string(log.status().message()),
                HasSubstr(path + ".gz:4: expected 7 comma-separated values, got 1"));
  }
  const std::string good = std::string(std::getenv("TEST_TMPDIR")) + "/gz/good.csv";
  gz = gzopen((good + ".gz").c_str(), "wb");
  ASSERT_NE(gz, nullptr);
  const std::string rows = text.substr(0, text.size() - 4);
  ASSERT_EQ(gzwrite(gz, rows.data(), static_cast<unsigned>(rows.size())),
            static_cast<int>(rows.size()));
  ASSERT_EQ(gzclose(gz), Z_OK);
  auto log = ReadEurocImuCsv(good);
  ASSERT_TRUE(log.ok()) << log.status();
  ASSERT_EQ(log->t.size(), 2u);
  EXPECT_EQ(log->t[1], 20);
  EXPECT_EQ(log->w[1].x(), 0.25);
}

}  // namespace
}  // namespace visim
