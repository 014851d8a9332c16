// A trajectory far from the origin (UTM eastings and northings, or Earth-centred coordinates of a
// few 1e6 m) simulates the same measurements as the same motion near the origin: every step works
// in doubles on differences of nearby poses, so the offset costs only its rounding, about
// |p| * 2^-52 = 1.5e-9 m here. This test holds that to bounds far below the sensor noise, so a
// change that puts a large coordinate through a float (the map's float visibility pass, say) or a
// cancellation-prone formula fails here instead of shifting pixels silently.

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/e2e_util.h"

namespace visim::e2e {
namespace {

using Offset = std::array<double, 3>;

// The corridor poses with `offset` added to every position, written with nine decimals as the
// original is.
std::string ShiftedCorridor(const Offset& offset, const std::string& name) {
  std::ifstream in("trajectory/testdata/tum_corridor1_t0ns_qnorm.txt");
  const std::string path = ::testing::TempDir() + "/" + name + ".txt";
  std::ofstream out(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    double v[8];
    char t[64];
    if (std::sscanf(line.c_str(), "%63s %lf %lf %lf %lf %lf %lf %lf", t, &v[1], &v[2], &v[3], &v[4],
                    &v[5], &v[6], &v[7]) != 8) {
      ADD_FAILURE() << line;
      continue;
    }
    char shifted[256];
    std::snprintf(shifted, sizeof(shifted), "%s %.9f %.9f %.9f %.17g %.17g %.17g %.17g\n", t,
                  v[1] + offset[0], v[2] + offset[1], v[3] + offset[2], v[4], v[5], v[6], v[7]);
    out << shifted;
  }
  return path;
}

double MaxAbsDifference(const CsvTable& a, const CsvTable& b, size_t first_column, size_t count) {
  double worst = 0;
  for (size_t r = 0; r < a.rows(); ++r) {
    for (size_t c = first_column; c < first_column + count; ++c) {
      worst = std::max(worst, std::abs(a.values[r][c] - b.values[r][c]));
    }
  }
  return worst;
}

// The corridor at `offset` gives the measurements of the corridor at the origin.
void ExpectSameMeasurementsAt(const Offset& offset, const std::string& name) {
  const nlohmann::json patch = {{"duration_s", 30}, {"outputs", {"euroc"}}};
  nlohmann::json far_patch = patch;
  far_patch["trajectory"]["file"] = ShiftedCorridor(offset, name);
  auto near = ExampleScene("tum_corridor_mono", patch);
  auto far = ExampleScene("tum_corridor_mono", far_patch);
  ASSERT_TRUE(near.ok()) << near.status();
  ASSERT_TRUE(far.ok()) << far.status();
  const std::string near_dir = ::testing::TempDir() + "/near_" + name;
  const std::string far_dir = ::testing::TempDir() + "/" + name;
  ASSERT_TRUE(RunInto(*near, near_dir).ok());
  const absl::StatusOr<RunSummary> far_run = RunInto(*far, far_dir);
  ASSERT_TRUE(far_run.ok()) << far_run.status();

  auto imu_near = ReadCsv(near_dir + "/mav0/imu0/data.csv");
  auto imu_far = ReadCsv(far_dir + "/mav0/imu0/data.csv");
  ASSERT_TRUE(imu_near.ok() && imu_far.ok());
  ASSERT_EQ(imu_near->first, imu_far->first);
  // Measured: gyro identical, accelerometer within 4e-6 m/s^2 (the offset's rounding through the
  // second derivative of the spline), against a per-sample noise sigma of 0.04 m/s^2 at 400 Hz.
  EXPECT_LT(MaxAbsDifference(*imu_near, *imu_far, 0, 3), 1e-9);
  EXPECT_LT(MaxAbsDifference(*imu_near, *imu_far, 3, 3), 2e-5);

  auto cam_near = ReadCsv(near_dir + "/mav0/cam0/features.csv");
  auto cam_far = ReadCsv(far_dir + "/mav0/cam0/features.csv");
  ASSERT_TRUE(cam_near.ok() && cam_far.ok());
  ASSERT_EQ(cam_near->first, cam_far->first);  // the same frames ...
  ASSERT_EQ(cam_near->rows(), cam_far->rows());
  for (size_t r = 0; r < cam_near->rows(); ++r) {
    ASSERT_EQ(cam_near->values[r][0], cam_far->values[r][0]) << "row " << r;  // ... and points
  }
  // Measured: within 4e-6 px, against a pixel noise of 1 px.
  EXPECT_LT(MaxAbsDifference(*cam_near, *cam_far, 1, 4), 2e-5);

  auto gt_near = ReadCsv(near_dir + "/mav0/state_groundtruth_estimate0/data.csv");
  auto gt_far = ReadCsv(far_dir + "/mav0/state_groundtruth_estimate0/data.csv");
  ASSERT_TRUE(gt_near.ok() && gt_far.ok());
  ASSERT_EQ(gt_near->first, gt_far->first);
  double position = 0;
  for (size_t r = 0; r < gt_near->rows(); ++r) {
    for (int k = 0; k < 3; ++k) {
      position =
          std::max(position, std::abs(gt_far->values[r][k] - offset[k] - gt_near->values[r][k]));
    }
  }
  EXPECT_LT(position, 1e-8);  // the ground truth is the shifted motion, to the offset's rounding
}

TEST(LargeCoordinatesTest, EarthCentredCoordinatesGiveTheSameMeasurements) {
  ExpectSameMeasurementsAt({4.0e6, 3.0e6, 4.5e6}, "earth_centred");  // |offset| = 6.7e6 m
}

// A UTM northing of 6.7e6 m (Helsinki, Oslo) on one axis: the map's grid reached only 2^20 cells
// (5.24e6 m) from the world's origin, and refused these maps; it now reaches that far from the
// map's first point.
TEST(LargeCoordinatesTest, UtmNorthingsGiveTheSameMeasurements) {
  ExpectSameMeasurementsAt({3.9e5, 6.7e6, 50.0}, "utm_northing");
}

}  // namespace
}  // namespace visim::e2e
