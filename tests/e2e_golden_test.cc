// Golden: the OpenVINS-equivalent scene reproduces OpenVINS's noise-free IMU stream.
//
// Scene: configs/tum_corridor_mono.json (tum_corridor, one camera at 10 Hz, IMU at 400 Hz, start
// distance 1.1 m summed at the camera period, seeds 0, identity IMU intrinsics) with every IMU
// noise process removed. Reference: rows of OpenVINS's imu_noisefree_tum_corridor_t0ns_qnorm.csv
// (tests/testdata/e2e_README.md), compared row k against sample k with the golden README's
// tolerances: t 2e-9 s, wm 1e-7 rad/s, am 1e-6 m/s^2. visim's IMU times are whole ns on the
// exact grid, OpenVINS's an accumulated t += 1/400 (within 2.4e-10 s of the grid).

#include <cmath>
#include <vector>

#include "gtest/gtest.h"
#include "sim/simulator.h"
#include "tests/e2e_util.h"

namespace visim::e2e {
namespace {

constexpr char kGolden[] = "tests/testdata/e2e_imu_noisefree_tum_corridor_golden_trimmed.csv";
constexpr int64_t kGoldenSamples = 116903;
constexpr double kTimeTolerance = 2e-9;   // s
constexpr double kGyroTolerance = 1e-7;   // rad/s
constexpr double kAccelTolerance = 1e-6;  // m/s^2

TEST(GoldenTest, NoiseFreeImuMatchesOpenVins) {
  absl::StatusOr<CsvTable> golden = ReadCsv(kGolden);
  ASSERT_TRUE(golden.ok()) << golden.status();
  ASSERT_GT(golden->rows(), 2000u);
  ASSERT_EQ(golden->first.back(), kGoldenSamples - 1);  // the trimmed file keeps the last row

  const nlohmann::json patch = {
      {"imu", {{"gyro_noise", nlohmann::json::array()}, {"accel_noise", nlohmann::json::array()}}},
      {"perturbation", {{"enabled", false}}},
      {"outputs", nlohmann::json::array()}};
  absl::StatusOr<SceneParams> scene = ExampleScene("tum_corridor_mono", patch);
  ASSERT_TRUE(scene.ok()) << scene.status();
  ASSERT_EQ(scene->imu->rate_hz, 400.0);
  ASSERT_EQ(scene->cameras->cameras.size(), 1u);
  ASSERT_EQ(scene->camera_rate_hz, 10.0);
  ASSERT_EQ(scene->start_distance_m, 1.1);
  ASSERT_TRUE(scene->imu->intrinsics.IsIdentity());
  absl::StatusOr<std::unique_ptr<Simulator>> sim = Simulator::Create(*scene);
  ASSERT_TRUE(sim.ok()) << sim.status();

  // The whole run (about 117k samples); keep the samples at the golden's rows.
  std::vector<ImuSample> samples;
  samples.reserve(golden->rows());
  size_t next_row = 0;
  int64_t k = 0;
  Simulator::Event event;
  while ((*sim)->Next(&event)) {
    if (event.imu == nullptr) continue;
    if (next_row < golden->rows() && golden->first[next_row] == k) {
      samples.push_back(*event.imu);
      ++next_row;
    }
    ++k;
  }
  EXPECT_EQ(k, kGoldenSamples);
  ASSERT_EQ(samples.size(), golden->rows());

  double max_dt = 0, max_dw = 0, max_da = 0;
  for (size_t i = 0; i < samples.size(); ++i) {
    const std::vector<double>& g = golden->values[i];  // t, wm xyz, am xyz
    const ImuSample& s = samples[i];
    const double dt = std::abs(NanosToSeconds(s.t) - g[0]);
    const double dw = (s.wm - Eigen::Vector3d(g[1], g[2], g[3])).cwiseAbs().maxCoeff();
    const double da = (s.am - Eigen::Vector3d(g[4], g[5], g[6])).cwiseAbs().maxCoeff();
    EXPECT_LE(dt, kTimeTolerance) << "row " << golden->first[i];
    EXPECT_LE(dw, kGyroTolerance) << "row " << golden->first[i];
    EXPECT_LE(da, kAccelTolerance) << "row " << golden->first[i];
    if (dt > kTimeTolerance || dw > kGyroTolerance || da > kAccelTolerance) break;
    max_dt = std::max(max_dt, dt);
    max_dw = std::max(max_dw, dw);
    max_da = std::max(max_da, da);
    // Noise-free: the readings are the true values and the biases stay zero.
    ASSERT_EQ(s.wm, s.w_true);
    ASSERT_EQ(s.am, s.f_true);
    ASSERT_EQ(s.bias_gyro, Eigen::Vector3d::Zero());
  }
  // First and last sample times (whole ns vs OpenVINS's accumulated doubles).
  EXPECT_EQ(samples.front().t, 6902503093);
  EXPECT_NEAR(NanosToSeconds(samples.front().t), 6.9025030922312371, kTimeTolerance);
  EXPECT_NEAR(NanosToSeconds(samples.back().t), 299.15750309199507, kTimeTolerance);
  std::printf("%zu golden rows: max |dt| %.3g s, |dwm| %.3g rad/s, |dam| %.3g m/s^2\n",
              samples.size(), max_dt, max_dw, max_da);
}

}  // namespace
}  // namespace visim::e2e
