// Consistency of what a run writes, checked from the files alone:
// - the noise-free IMU stream (imu0/data.csv of a scene with empty noise chains), integrated
//   from the true state of the ground-truth file over 1 s windows, lands on the ground-truth
//   pose at the window's end;
// - noise-free observations (pixel_noise_sigma 0) reproject from the ground-truth pose, T_IC and
//   the written 3D point to the written pixel within 1e-9 px;
// - the time-offset convention holds in the files: camera stamps are IMU-clock time minus
//   time_offset_s, and the pixels match the pose at the IMU-clock time (not at the stamp).
//
// The integrator is written here: sim/consistency.h integrates the trajectory's own kinematics
// (it serves as the reference of what the integrator reaches on a path), while this test must
// integrate the IMU stream as written. Integrator: classical RK4 on (q_GI, v_G, p_GI) from sample
// to sample, half-step inputs by 4-point Lagrange interpolation of the samples. At 400 Hz over
// 1 s windows it reaches ~2e-12 m on a smooth analytic path and ~2e-5 m on the tum_corridor
// spline (whose jerk jumps at the knots); a one-sample timing slip gives 3e-3 m and 4e-2 m.

#include <cmath>
#include <map>
#include <memory>
#include <vector>

#include "Eigen/Geometry"
#include "base/json_file.h"
#include "camera/camera_model.h"
#include "gtest/gtest.h"
#include "plugins/registry.h"
#include "sim/consistency.h"
#include "tests/e2e_util.h"
#include "tests/tool_runner.h"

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
  return {Eigen::Quaterniond(g[3], g[4], g[5], g[6]).normalized(),
          {g[0], g[1], g[2]},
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
  out.q_GI =
      Eigen::Quaterniond(Eigen::Vector4d(q + dt / 6 * (k1.dq + 2 * k2.dq + 2 * k3.dq + k4.dq)))
          .normalized();
  out.v_G = s.v_G + dt / 6 * (k1.dv + 2 * k2.dv + 2 * k3.dv + k4.dv);
  out.p_GI = s.p_GI + dt / 6 * (k1.dp + 2 * k2.dp + 2 * k3.dp + k4.dp);
  return out;
}

struct IntegrationErrors {
  int windows = 0;
  double position_m = 0, rotation_rad = 0, velocity_m_s = 0;   // maxima over the windows
  std::vector<int64_t> begin;                                  // per window
  std::vector<double> window_position_m, window_rotation_rad;  // per window
};

// Integrates the written IMU stream over windows of `window` samples, each from the ground-truth
// state at its first sample, using sample k + shift as sample k (shift 0: the stream as written;
// shift 1: a one-sample timing slip, to show what a real bug looks like).
IntegrationErrors Integrate(const CsvTable& imu, const CsvTable& gt, double dt, size_t window,
                            size_t shift) {
  IntegrationErrors e;
  for (size_t begin = 1; begin + window + 2 + shift < imu.rows(); begin += window) {
    State s = GroundTruthState(gt, begin);
    for (size_t k = begin + shift; k < begin + shift + window; ++k) {
      s = Rk4Step(s, imu.values[k - 1], imu.values[k], imu.values[k + 1], imu.values[k + 2], dt);
    }
    const State truth = GroundTruthState(gt, begin + window);
    e.begin.push_back(imu.first[begin]);
    e.window_position_m.push_back((s.p_GI - truth.p_GI).norm());
    e.window_rotation_rad.push_back(s.q_GI.angularDistance(truth.q_GI));
    e.position_m = std::max(e.position_m, e.window_position_m.back());
    e.rotation_rad = std::max(e.rotation_rad, e.window_rotation_rad.back());
    e.velocity_m_s = std::max(e.velocity_m_s, (s.v_G - truth.v_G).norm());
    ++e.windows;
  }
  return e;
}

struct IntegrationCase {
  std::string scene;
  nlohmann::json patch;
  double max_position_m, max_velocity_m_s, max_rotation_rad;
};

void CheckIntegration(const IntegrationCase& c) {
  nlohmann::json patch = c.patch;
  patch["imu"]["gyro_noise"] = nlohmann::json::array();
  patch["imu"]["accel_noise"] = nlohmann::json::array();
  absl::StatusOr<SceneParams> scene = ExampleScene(c.scene, patch);
  ASSERT_TRUE(scene.ok()) << scene.status();
  ASSERT_EQ(scene->imu->gravity, kGravity);
  ASSERT_EQ(scene->imu->rate_hz, 400.0);
  const std::string dir = MakeTempDir("integrate_" + c.scene) + "/out";
  ASSERT_TRUE(RunInto(*scene, dir).ok());
  absl::StatusOr<CsvTable> imu = ReadCsv(dir + "/mav0/imu0/data.csv");
  absl::StatusOr<CsvTable> gt = ReadCsv(dir + "/mav0/state_groundtruth_estimate0/data.csv");
  ASSERT_TRUE(imu.ok()) << imu.status();
  ASSERT_TRUE(gt.ok()) << gt.status();
  ASSERT_EQ(imu->first, gt->first);
  for (size_t i = 0; i + 1 < imu->rows(); ++i) {
    ASSERT_EQ(imu->first[i + 1] - imu->first[i], 2500000) << "row " << i;
  }
  // Without noise processes the true biases stay exactly zero.
  for (size_t i = 0; i < gt->rows(); ++i) {
    for (int c = 10; c < 16; ++c) ASSERT_EQ(gt->values[i][c], 0.0) << "row " << i;
  }
  const double dt = 1.0 / scene->imu->rate_hz;
  const IntegrationErrors e = Integrate(*imu, *gt, dt, 400, 0);
  // The same windows integrated by sim/consistency.h from the trajectory's own kinematics: what
  // the integrator reaches on this path when its input is exact. The written stream must do as
  // well, window by window (to rounding): so the residual is the integrator's, not the stream's.
  absl::StatusOr<std::unique_ptr<Trajectory>> trajectory = scene->trajectory.Create();
  ASSERT_TRUE(trajectory.ok()) << trajectory.status();
  absl::StatusOr<ConsistencyReport> exact = CheckImuConsistency(
      **trajectory, {imu->first[1], imu->first.back()}, scene->imu->rate_hz, 1.0, kGravity);
  ASSERT_TRUE(exact.ok()) << exact.status();
  ASSERT_GE(exact->windows.size(), static_cast<size_t>(e.windows) - 1);
  // (Window 0 is left out: the library's first half step uses a one-sided stencil, the stream
  // has the sample before it.)
  for (size_t w = 0; w + 1 < static_cast<size_t>(e.windows); ++w) {
    ASSERT_EQ(exact->windows[w].begin, e.begin[w]) << "window " << w;
    if (w == 0) continue;
    EXPECT_NEAR(e.window_position_m[w], exact->windows[w].position_error_m, 1e-10)
        << "window " << w;
    EXPECT_NEAR(e.window_rotation_rad[w], exact->windows[w].rotation_error_rad, 1e-11)
        << "window " << w;
  }
  const IntegrationErrors slip = Integrate(*imu, *gt, dt, 400, 1);
  std::printf(
      "%s: RK4 + 4-point Lagrange midpoints at 400 Hz, %d windows of 1 s: max %.3g m, "
      "%.3g rad, %.3g m/s (stream one sample late: %.3g m, %.3g rad, %.3g m/s)\n",
      c.scene.c_str(), e.windows, e.position_m, e.rotation_rad, e.velocity_m_s, slip.position_m,
      slip.rotation_rad, slip.velocity_m_s);
  EXPECT_GE(e.windows, 19);
  EXPECT_LT(e.position_m, c.max_position_m);
  EXPECT_LT(e.velocity_m_s, c.max_velocity_m_s);
  EXPECT_LT(e.rotation_rad, c.max_rotation_rad);
  // The bounds are far below what a timing slip of one sample does.
  EXPECT_GT(slip.position_m, 100 * c.max_position_m);
}

TEST(ConsistencyTest, NoiseFreeImuIntegratesBackToTheGroundTruthOnASmoothPath) {
  // The default scene's analytic Lissajous path (infinitely smooth), IMU only.
  CheckIntegration({"default",
                    {{"duration_s", 20.0}, {"cameras", nullptr}, {"feature_map", nullptr}},
                    2e-11,
                    4e-11,
                    1e-12});
}

TEST(ConsistencyTest, NoiseFreeImuIntegratesBackToTheGroundTruthOnTheTumSpline) {
  // tum_corridor: the cubic spline's jerk jumps at every knot (0.05 s apart), which the
  // interpolated half-step inputs cannot follow, so the integrator reaches less here (observed
  // 1.8e-5 m, 3.7e-8 rad, 2.5e-5 m/s; the same with the exact kinematics, see above).
  CheckIntegration({"imu_only", {{"duration_s", 40.0}}, 5e-5, 8e-5, 1.5e-7});
}

// ---- reprojection and time offsets ----

struct ReprojectionStats {
  int64_t rows = 0;
  double max_error_px = 0.0;         // with the pose at the IMU-clock time t_cam + offset
  double max_error_at_stamp_px = 0;  // with the pose at the stamp t_cam itself
  double max_error_reversed_px = 0;  // with the pose at t_cam - offset (the opposite convention)
  bool noisy_equals_true = true;
};

// Runs the mono scene with noise-free pixels and a time offset on cam0, and reprojects every
// written observation from the written ground truth.
void Reproject(double time_offset_s, ReprojectionStats* stats) {
  nlohmann::json cameras = ExampleSceneJson("tum_corridor_mono").value().at("cameras")["cameras"];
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
  // The 3D points, by id, from the written map (one camera, so feature id = map id).
  absl::StatusOr<CsvTable> cloud = ReadCsv(dir + "/mav0/pointcloud0/data.csv");
  ASSERT_TRUE(cloud.ok()) << cloud.status();
  std::map<int64_t, Eigen::Vector3d> points;
  for (size_t i = 0; i < cloud->rows(); ++i) {
    const std::vector<double>& c = cloud->values[i];
    points[cloud->first[i]] = Eigen::Vector3d(c[0], c[1], c[2]);
  }

  // The lens and the extrinsics from the written calibration.
  absl::StatusOr<nlohmann::json> calibration = ReadJsonFile(dir + "/calibration/true.json");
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
    const auto point = points.find(static_cast<int64_t>(r[0]));
    ASSERT_NE(point, points.end()) << "row " << i << ": id not in the map";
    const Eigen::Vector3d& p_G = point->second;
    // Stamps: IMU-clock frame times (start + k * 0.1 s) minus the offset.
    const int64_t t_imu = t_cam + offset;
    ASSERT_EQ((t_imu - start) % 100000000, 0) << "row " << i << ": t_imu " << t_imu;
    if (uv.x() != r[3] || uv.y() != r[4]) stats->noisy_equals_true = false;
    Eigen::Vector2d projected;
    ASSERT_TRUE(project_at(t_imu, p_G, &projected)) << "no ground truth at " << t_imu;
    stats->max_error_px = std::max(stats->max_error_px, (projected - uv).norm());
    if (project_at(t_cam, p_G, &projected)) {
      stats->max_error_at_stamp_px =
          std::max(stats->max_error_at_stamp_px, (projected - uv).norm());
    }
    if (project_at(t_cam - offset, p_G, &projected)) {
      stats->max_error_reversed_px =
          std::max(stats->max_error_reversed_px, (projected - uv).norm());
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
