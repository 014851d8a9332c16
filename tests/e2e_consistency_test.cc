// Consistency of what a run writes, checked from the files alone:
// - the noise-free IMU stream (imu0/data.csv of a scene with empty noise chains), integrated
//   from the true state of the ground-truth file over 1 s windows, lands on the ground-truth
//   pose at the window's end;
// - noise-free observations (pixel_noise_sigma 0) reproject from the ground-truth pose, T_IC and
//   the written 3D point to the written pixel within 1e-9 px;
// - the time-offset convention holds in the files: camera stamps are IMU-clock time minus
//   time_offset_s, and the pixels match the pose at the IMU-clock time (not at the stamp).
//
// The integrator is written here rather than taken from sim/consistency.h: that library samples
// the trajectory's own kinematics, while this test must integrate the IMU stream as written.

#include <cmath>
#include <map>

#include "Eigen/Geometry"
#include "gtest/gtest.h"
#include "plugins/json_file.h"
#include "plugins/registry.h"
#include "sensors/camera_model.h"
#include "tests/e2e_util.h"
#include "tests/tool_runner.h"
#include "trajectory/lie.h"

namespace visim::e2e {
namespace {

using ::visim::testing::MakeTempDir;

constexpr double kGravity = 9.81;  // the scene's gravity (configs/imu_only.json)

struct State {
  Eigen::Quaterniond q_GI;
  Eigen::Vector3d p_GI;
  Eigen::Vector3d v_G;
};

State GroundTruthState(const CsvTable& gt, size_t row) {
  const std::vector<double>& g = gt.values[row];
  return {Eigen::Quaterniond(g[3], g[4], g[5], g[6]).normalized(), {g[0], g[1], g[2]},
          {g[7], g[8], g[9]}};
}

struct Derivative {
  Eigen::Vector4d dq;  // coefficients (x y z w)
  Eigen::Vector3d dv, dp;
};

// q' = 1/2 q (x) [w, 0], v' = R_GI f - g e_z, p' = v.
Derivative Rates(const Eigen::Vector4d& q_coeffs, const Eigen::Vector3d& v,
                 const Eigen::Vector3d& w, const Eigen::Vector3d& f) {
  const Eigen::Quaterniond q(q_coeffs);  // Eigen stores x y z w
  const Eigen::Quaterniond qw = q * Eigen::Quaterniond(0.0, w.x(), w.y(), w.z());
  Derivative d;
  d.dq = 0.5 * qw.coeffs();
  d.dv = q.normalized() * f - Eigen::Vector3d(0, 0, kGravity);
  d.dp = v;
  return d;
}

// Classical RK4 from sample k to k+1 with the half-step inputs from 4-point Lagrange
// interpolation of the samples k-1..k+2 (fourth order, like the stepping).
State Rk4Step(const State& s, const std::vector<double>& prev, const std::vector<double>& a,
              const std::vector<double>& b, const std::vector<double>& next, double dt) {
  auto w_of = [](const std::vector<double>& r) { return Eigen::Vector3d(r[0], r[1], r[2]); };
  auto f_of = [](const std::vector<double>& r) { return Eigen::Vector3d(r[3], r[4], r[5]); };
  const Eigen::Vector3d w0 = w_of(a), w1 = w_of(b);
  const Eigen::Vector3d f0 = f_of(a), f1 = f_of(b);
  const Eigen::Vector3d wh = (-w_of(prev) + 9 * w0 + 9 * w1 - w_of(next)) / 16;
  const Eigen::Vector3d fh = (-f_of(prev) + 9 * f0 + 9 * f1 - f_of(next)) / 16;
  const Eigen::Vector4d q = s.q_GI.coeffs();
  const Derivative k1 = Rates(q, s.v_G, w0, f0);
  const Derivative k2 = Rates(q + 0.5 * dt * k1.dq, s.v_G + 0.5 * dt * k1.dv, wh, fh);
  const Derivative k3 = Rates(q + 0.5 * dt * k2.dq, s.v_G + 0.5 * dt * k2.dv, wh, fh);
  const Derivative k4 = Rates(q + dt * k3.dq, s.v_G + dt * k3.dv, w1, f1);
  State out;
  out.q_GI = Eigen::Quaterniond(Eigen::Vector4d(
                 q + dt / 6 * (k1.dq + 2 * k2.dq + 2 * k3.dq + k4.dq)))
                 .normalized();
  out.v_G = s.v_G + dt / 6 * (k1.dv + 2 * k2.dv + 2 * k3.dv + k4.dv);
  out.p_GI = s.p_GI + dt / 6 * (k1.dp + 2 * k2.dp + 2 * k3.dp + k4.dp);
  return out;
}

TEST(ConsistencyTest, NoiseFreeImuIntegratesBackToTheGroundTruth) {
  const nlohmann::json patch = {
      {"duration_s", 40.0}, {"imu", {{"gyro_noise", nlohmann::json::array()},
                                     {"accel_noise", nlohmann::json::array()}}}};
  absl::StatusOr<SceneParams> scene = ExampleScene("imu_only", patch);
  ASSERT_TRUE(scene.ok()) << scene.status();
  ASSERT_EQ(scene->imu->gravity, kGravity);
  const std::string dir = MakeTempDir("integrate") + "/out";
  ASSERT_TRUE(RunInto(*scene, dir).ok());
  absl::StatusOr<CsvTable> imu = ReadCsv(dir + "/mav0/imu0/data.csv");
  absl::StatusOr<CsvTable> gt = ReadCsv(dir + "/mav0/state_groundtruth_estimate0/data.csv");
  ASSERT_TRUE(imu.ok()) << imu.status();
  ASSERT_TRUE(gt.ok()) << gt.status();
  ASSERT_EQ(imu->first, gt->first);
  // Without noise processes the true biases stay exactly zero.
  for (size_t i = 0; i < gt->rows(); ++i) {
    for (int c = 10; c < 16; ++c) ASSERT_EQ(gt->values[i][c], 0.0) << "row " << i;
  }

  const double dt = 1.0 / scene->imu->rate_hz;
  constexpr size_t kWindow = 400;  // 1 s at 400 Hz
  double max_position = 0, max_rotation = 0, max_velocity = 0;
  int windows = 0;
  for (size_t begin = 1; begin + kWindow + 2 < imu->rows(); begin += kWindow) {
    State s = GroundTruthState(*gt, begin);
    for (size_t k = begin; k < begin + kWindow; ++k) {
      ASSERT_EQ(imu->first[k + 1] - imu->first[k], 2500000);
      s = Rk4Step(s, imu->values[k - 1], imu->values[k], imu->values[k + 1], imu->values[k + 2], dt);
    }
    const State truth = GroundTruthState(*gt, begin + kWindow);
    max_position = std::max(max_position, (s.p_GI - truth.p_GI).norm());
    max_velocity = std::max(max_velocity, (s.v_G - truth.v_G).norm());
    max_rotation = std::max(max_rotation, s.q_GI.angularDistance(truth.q_GI));
    ++windows;
  }
  std::printf("RK4 + 4-point Lagrange midpoints, 400 Hz, %d windows of 1 s: max %.3g m, %.3g rad, "
              "%.3g m/s\n",
              windows, max_position, max_rotation, max_velocity);
  EXPECT_GE(windows, 35);
  // Observed on tum_corridor (spline knots 0.05 s apart, so the acceleration has kinks that
  // the interpolation does not see): a few 1e-7 m. A one-sample shift of the stream, a gravity or
  // frame slip gives 1e-3 m and more.
  EXPECT_LT(max_position, 1e-6);
  EXPECT_LT(max_velocity, 2e-6);
  EXPECT_LT(max_rotation, 1e-8);
}

// ---- reprojection and time offsets ----

struct ReprojectionStats {
  int64_t rows = 0;
  double max_error_px = 0.0;        // with the pose at the IMU-clock time t_cam + offset
  double max_error_at_stamp_px = 0;  // with the pose at the stamp t_cam itself
  double max_error_reversed_px = 0;  // with the pose at t_cam - offset (the opposite convention)
  bool noisy_equals_true = true;
};

// Runs the mono scene with noise-free pixels and a time offset on cam0, and reprojects every
// written observation from the written ground truth.
void Reproject(double time_offset_s, ReprojectionStats* stats) {
  nlohmann::json cameras = ExampleSceneJson("tum_corridor_mono")->at("cameras")["cameras"];
  cameras[0]["pixel_noise_sigma"] = 0.0;
  cameras[0]["time_offset_s"] = time_offset_s;
  const nlohmann::json patch = {{"duration_s", 5.0}, {"cameras", {{"cameras", cameras}}}};
  absl::StatusOr<SceneParams> scene = ExampleScene("tum_corridor_mono", patch);
  ASSERT_TRUE(scene.ok()) << scene.status();
  const std::string dir = MakeTempDir("reproject") + "/out";
  absl::StatusOr<RunSummary> run = RunInto(*scene, dir);
  ASSERT_TRUE(run.ok()) << run.status();
  const int64_t start = run->json["start_ns"].get<int64_t>();
  absl::StatusOr<CsvTable> gt = ReadCsv(dir + "/mav0/state_groundtruth_estimate0/data.csv");
  absl::StatusOr<CsvTable> features = ReadCsv(dir + "/mav0/cam0/features.csv");
  ASSERT_TRUE(gt.ok()) << gt.status();
  ASSERT_TRUE(features.ok()) << features.status();
  std::map<int64_t, size_t> gt_row;
  for (size_t i = 0; i < gt->rows(); ++i) gt_row[gt->first[i]] = i;

  // The lens and the extrinsics from the written calibration.
  absl::StatusOr<nlohmann::json> calibration =
      ReadJsonFile(dir + "/calibration/true.json");
  ASSERT_TRUE(calibration.ok()) << calibration.status();
  const nlohmann::json& camera = (*calibration)["cameras"][0];
  ASSERT_EQ(camera["time_offset_s"].get<double>(), time_offset_s);
  absl::StatusOr<std::unique_ptr<CameraModel>> model =
      Registry<CameraModel>::Get().Create(camera["model"]);
  ASSERT_TRUE(model.ok()) << model.status();
  Eigen::Matrix4d T_IC;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) T_IC(r, c) = camera["T_IC"][r][c].get<double>();
  }
  const Eigen::Matrix3d R_IC = T_IC.topLeftCorner<3, 3>();
  const Eigen::Vector3d p_IC = T_IC.topRightCorner<3, 1>();
  const int64_t offset = std::llround(time_offset_s * 1e9);

  auto project_at = [&](int64_t t, const Eigen::Vector3d& p_G, Eigen::Vector2d* uv) {
    auto it = gt_row.find(t);
    if (it == gt_row.end()) return false;
    const State s = GroundTruthState(*gt, it->second);
    const Eigen::Vector3d p_I = s.q_GI.conjugate() * (p_G - s.p_GI);
    const Eigen::Vector3d p_C = R_IC.transpose() * (p_I - p_IC);
    return (*model)->Project(p_C, uv);
  };

  for (size_t i = 0; i < features->rows(); ++i) {
    const int64_t t_cam = features->first[i];
    const std::vector<double>& r = features->values[i];
    const Eigen::Vector2d uv(r[1], r[2]);
    const Eigen::Vector3d p_G(r[5], r[6], r[7]);
    // Stamps: IMU-clock frame times (start + k * 0.1 s) minus the offset.
    const int64_t t_imu = t_cam + offset;
    ASSERT_EQ((t_imu - start) % 100000000, 0) << "row " << i << ": t_imu " << t_imu;
    if (uv.x() != r[3] || uv.y() != r[4]) stats->noisy_equals_true = false;
    Eigen::Vector2d projected;
    ASSERT_TRUE(project_at(t_imu, p_G, &projected)) << "no ground truth at " << t_imu;
    stats->max_error_px = std::max(stats->max_error_px, (projected - uv).norm());
    if (project_at(t_cam, p_G, &projected)) {
      stats->max_error_at_stamp_px = std::max(stats->max_error_at_stamp_px, (projected - uv).norm());
    }
    if (project_at(t_cam - offset, p_G, &projected)) {
      stats->max_error_reversed_px = std::max(stats->max_error_reversed_px, (projected - uv).norm());
    }
    ++stats->rows;
  }
}

TEST(ConsistencyTest, NoiseFreeObservationsReprojectFromTheGroundTruth) {
  ReprojectionStats stats;
  Reproject(0.0, &stats);
  ASSERT_GT(stats.rows, 1000);
  EXPECT_TRUE(stats.noisy_equals_true);
  EXPECT_LE(stats.max_error_px, 1e-9);
  std::printf("offset 0: %lld observations, max reprojection error %.3g px\n",
              static_cast<long long>(stats.rows), stats.max_error_px);
}

TEST(ConsistencyTest, TimeOffsetConventionHoldsInTheFiles) {
  // Offsets on the 2.5 ms IMU grid, so the ground truth has a row at every time looked up.
  for (double offset : {0.0125, -0.03}) {
    SCOPED_TRACE(offset);
    ReprojectionStats stats;
    Reproject(offset, &stats);
    ASSERT_GT(stats.rows, 1000);
    EXPECT_TRUE(stats.noisy_equals_true);
    EXPECT_LE(stats.max_error_px, 1e-9);
    // The pose at the stamp, or at stamp - offset, is visibly wrong: the offset is applied, and
    // in the documented direction (t_imu = t_cam + time_offset_s).
    EXPECT_GT(stats.max_error_at_stamp_px, 0.05);
    EXPECT_GT(stats.max_error_reversed_px, 0.05);
    std::printf("offset %g s: max error %.3g px; pose at the stamp %.3g px, reversed %.3g px\n",
                offset, stats.max_error_px, stats.max_error_at_stamp_px,
                stats.max_error_reversed_px);
  }
}

}  // namespace
}  // namespace visim::e2e
