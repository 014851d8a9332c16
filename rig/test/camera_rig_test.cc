// The camera rig against its contract: observations reproject exactly, obey the visibility
// rule, carry noise of the configured sigma from independent streams, follow the time-offset
// and id conventions, and respect the per-frame limit.

#include "rig/camera_rig.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "features/feature_map_generator.h"
#include "features/test/test_scene.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "plugins/registry.h"

namespace visim {
namespace {

using testing::CircleTestTrajectory;
using testing::ForwardCameraRotation;

Eigen::Matrix4d Extrinsics(const Eigen::Matrix3d& R_IC, const Eigen::Vector3d& p_IC) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = R_IC;
  T.topRightCorner<3, 1>() = p_IC;
  return T;
}

nlohmann::json ToJson(const Eigen::Matrix4d& T) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({T(r, 0), T(r, 1), T(r, 2), T(r, 3)});
  return rows;
}

// Two cameras looking forward-left and forward-right, different lenses.
nlohmann::json StereoRigConfig() {
  const Eigen::Matrix3d yaw_left =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return {{"cameras",
           {{{"name", "left"},
             {"model", {{"type", "pinhole_radtan"}}},
             {"T_IC", ToJson(Extrinsics(ForwardCameraRotation() * yaw_left.transpose(),
                                        Eigen::Vector3d(0.05, 0.1, 0)))},
             {"pixel_noise_sigma", 1.5}},
            {{"name", "right"},
             {"model", {{"type", "equidistant"}}},
             {"T_IC", ToJson(Extrinsics(ForwardCameraRotation() * yaw_left,
                                        Eigen::Vector3d(0.05, -0.1, 0)))},
             {"pixel_noise_sigma", 1.5}}}}};
}

std::unique_ptr<CameraRig> MakeRig(const nlohmann::json& config, uint64_t seed = 3) {
  auto params = ReadParams<CameraRigParams>(config, "", "rig");
  VISIM_CHECK(params.ok()) << params.status().message();
  auto rig = CameraRig::Create(*params, 10.0, seed);
  VISIM_CHECK(rig.ok()) << rig.status().message();
  return std::move(rig).value();
}

FeatureMap MakeMap(const CameraRig& rig, const Trajectory& trajectory) {
  auto generator = Registry<FeatureMapGenerator>::Get().Create({{"type", "random_rays"}});
  VISIM_CHECK(generator.ok());
  MapGenerationContext context{&trajectory, rig.MapCameras(), 99};
  auto map = (*generator)->Generate(context);
  VISIM_CHECK(map.ok()) << map.status().message();
  return std::move(map).value();
}

class CameraRigTest : public ::testing::Test {
 protected:
  CameraRigTest()
      : trajectory_(30.0), rig_(MakeRig(StereoRigConfig())), map_(MakeMap(*rig_, trajectory_)) {}

  // Every frame of every camera over the trajectory.
  // An observation with the frame it belongs to.
  struct FrameObservation {
    int camera;
    TimeNs t_cam;
    CameraObservation o;
  };
  std::vector<FrameObservation> AllObservations() {
    std::vector<FrameObservation> all;
    std::vector<CameraObservation> frame;
    for (int c = 0; c < rig_->num_cameras(); ++c) {
      for (TimeNs t : rig_->FrameStamps(c, 0, trajectory_.valid_range().end)) {
        EXPECT_TRUE(rig_->Observe(c, t, trajectory_, map_, &frame));
        for (const CameraObservation& o : frame) all.push_back({c, t, o});
      }
    }
    return all;
  }

  CircleTestTrajectory trajectory_;
  std::unique_ptr<CameraRig> rig_;
  FeatureMap map_;
};

// Each observation's true pixel is the projection of its 3D point from the true pose at the
// frame's IMU time, within 1e-9 px, and the point obeys every visibility rule.
TEST_F(CameraRigTest, ObservationsReprojectAndObeyVisibility) {
  const std::vector<FrameObservation> all = AllObservations();
  ASSERT_GT(all.size(), 50000u);
  for (const auto& [camera, t_cam, o] : all) {
    const RigCamera& cam = rig_->camera(camera);
    Kinematics k;
    ASSERT_TRUE(trajectory_.Evaluate(rig_->ImuTime(camera, t_cam), Derivatives::kPose, &k));
    const int64_t index = rig_->params().PointIndex(map_, o.feature_id);
    ASSERT_GE(index, 0);
    const Eigen::Vector3d p_G = map_.position(index);
    const Eigen::Vector3d p_C =
        (k.R_GI * cam.R_IC()).transpose() * (p_G - (k.p_GI + k.R_GI * cam.p_IC()));
    ASSERT_GE(p_C.z(), 0.1);
    ASSERT_LE(p_C.z(), 7.0);
    Eigen::Vector2d uv;
    ASSERT_TRUE(cam.model().Project(p_C, &uv));
    ASSERT_TRUE(cam.model().InImage(uv));
    ASSERT_LT((uv - o.uv_true).norm(), 1e-9);
  }
}

// At most num_pts per frame; and every visible point is reported when there are fewer.
TEST_F(CameraRigTest, AtMostNumPtsPerFrameAndAllWhenFewer) {
  std::vector<CameraObservation> frame;
  int full = 0;
  for (int c = 0; c < 2; ++c) {
    VisibilityQuery reference(&rig_->camera(c).model(), VisibilityLimits{0.1, 7.0});
    for (TimeNs t : rig_->FrameStamps(c, 0, trajectory_.valid_range().end)) {
      Kinematics k;
      ASSERT_TRUE(trajectory_.Evaluate(t, Derivatives::kPose, &k));
      const size_t visible = reference
                                 .FindBruteForce(map_, k.R_GI * rig_->camera(c).R_IC(),
                                                 k.p_GI + k.R_GI * rig_->camera(c).p_IC())
                                 .size();
      rig_->Observe(c, t, trajectory_, map_, &frame);
      EXPECT_EQ(frame.size(), std::min<size_t>(visible, 250));
      std::set<uint64_t> ids;
      for (const auto& o : frame) ids.insert(o.feature_id);
      EXPECT_EQ(ids.size(), frame.size());  // no point twice
      full += visible > 250;
    }
  }
  EXPECT_GT(full, 100);  // the limit was exercised
}

// Residuals uv_noisy - uv_true have the configured sigma (1.5 px) within 2 %, zero mean, and the
// two cameras' noise is uncorrelated (|rho| < 0.01).
TEST_F(CameraRigTest, PixelNoiseHasConfiguredSigmaAndIndependentStreams) {
  // Same lens, same extrinsics, so both cameras observe the same points in the same order and
  // their noise sequences can be paired one to one.
  nlohmann::json config = StereoRigConfig();
  config["cameras"][1]["model"] = config["cameras"][0]["model"];
  config["cameras"][1]["T_IC"] = config["cameras"][0]["T_IC"];
  auto rig = MakeRig(config);
  std::vector<double> a, b;
  std::vector<CameraObservation> f0, f1;
  for (TimeNs t : rig->FrameStamps(0, 0, trajectory_.valid_range().end)) {
    rig->Observe(0, t, trajectory_, map_, &f0);
    rig->Observe(1, t, trajectory_, map_, &f1);
    ASSERT_EQ(f0.size(), f1.size());
    for (size_t i = 0; i < f0.size(); ++i) {
      ASSERT_EQ(f0[i].feature_id, f1[i].feature_id);
      ASSERT_EQ(f0[i].uv_true, f1[i].uv_true);
      for (int d = 0; d < 2; ++d) {
        a.push_back(f0[i].uv_noisy[d] - f0[i].uv_true[d]);
        b.push_back(f1[i].uv_noisy[d] - f1[i].uv_true[d]);
      }
    }
  }
  ASSERT_GT(a.size(), 100000u);
  auto mean = [](const std::vector<double>& x) {
    double s = 0;
    for (double v : x) s += v;
    return s / x.size();
  };
  const double ma = mean(a), mb = mean(b);
  double saa = 0, sbb = 0, sab = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
    sab += (a[i] - ma) * (b[i] - mb);
  }
  const double sigma_a = std::sqrt(saa / (a.size() - 1)), sigma_b = std::sqrt(sbb / (b.size() - 1));
  EXPECT_NEAR(sigma_a, 1.5, 0.02 * 1.5);
  EXPECT_NEAR(sigma_b, 1.5, 0.02 * 1.5);
  EXPECT_NEAR(ma, 0.0, 5 * 1.5 / std::sqrt(a.size()));
  EXPECT_LT(std::abs(sab / std::sqrt(saa * sbb)), 0.01);
}

// OpenVINS's calib_camimu_dt: t_imu = t_cam + dt. A frame stamped t_cam with dt = 0.05 s shows
// the world from the pose at t_cam + 0.05 s: identical to a dt = 0 camera stamped 0.05 s later.
TEST_F(CameraRigTest, TimeOffsetFollowsOpenVinsConvention) {
  nlohmann::json config = StereoRigConfig();
  config["cameras"].erase(1);
  config["cameras"][0]["pixel_noise_sigma"] = 0.0;
  config["num_pts"] = 100000;  // report every visible point, so frame history cannot matter
  auto no_offset = MakeRig(config);
  config["cameras"][0]["time_offset_s"] = 0.05;
  auto with_offset = MakeRig(config);
  EXPECT_EQ(with_offset->ImuTime(0, 1000000000), 1050000000);
  const std::vector<TimeNs> stamps = with_offset->FrameStamps(0, 0, 3000000000);
  ASSERT_EQ(stamps.size(), 31u);
  EXPECT_EQ(stamps[0], -50000000);  // IMU-clock grid 0, 0.1 s, ...; stamps dt earlier
  EXPECT_EQ(stamps[30], 2950000000);
  std::vector<CameraObservation> a, b;
  for (TimeNs t_cam : {1000000000LL, 2000000000LL}) {
    ASSERT_TRUE(with_offset->Observe(0, t_cam, trajectory_, map_, &a));
    ASSERT_TRUE(no_offset->Observe(0, t_cam + 50000000, trajectory_, map_, &b));
    ASSERT_EQ(a.size(), b.size());
    ASSERT_FALSE(a.empty());
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].feature_id, b[i].feature_id);
      EXPECT_EQ(a[i].uv_true, b[i].uv_true);
    }
    // And it is not the pose at t_cam itself (the convention is not a no-op).
    ASSERT_TRUE(no_offset->Observe(0, t_cam, trajectory_, map_, &b));
    EXPECT_NE(a[0].uv_true, b[0].uv_true);
  }
}

// use_stereo: one id per point in both cameras; without, camera i adds i * (max_id + 1); and
// id_offset is added to every id. PointIndex undoes both: the same point from either camera.
TEST_F(CameraRigTest, StereoSwitchControlsIds) {
  nlohmann::json config = StereoRigConfig();
  config["cameras"][1]["T_IC"] = config["cameras"][0]["T_IC"];
  config["cameras"][1]["model"] = config["cameras"][0]["model"];
  for (bool stereo : {true, false}) {
    for (uint64_t id_offset : {0, 4000}) {
      config["use_stereo"] = stereo;
      config["id_offset"] = id_offset;
      auto rig = MakeRig(config);
      std::vector<CameraObservation> f0, f1;
      rig->Observe(0, 5000000000, trajectory_, map_, &f0);
      rig->Observe(1, 5000000000, trajectory_, map_, &f1);
      ASSERT_FALSE(f0.empty());
      ASSERT_EQ(f0.size(), f1.size());
      for (size_t i = 0; i < f0.size(); ++i) {
        EXPECT_EQ(f1[i].feature_id, f0[i].feature_id + (stereo ? 0 : map_.max_id() + 1));
        const int64_t index = rig->params().PointIndex(map_, f0[i].feature_id);
        ASSERT_GE(index, 0);
        EXPECT_EQ(map_.id(index) + id_offset, f0[i].feature_id);
        EXPECT_EQ(rig->params().PointIndex(map_, f1[i].feature_id), index);
      }
      EXPECT_EQ(rig->params().PointIndex(map_, map_.max_id() + 1 + id_offset),
                stereo ? -1 : rig->params().PointIndex(map_, id_offset));
    }
  }
  CameraRigParams offset;
  offset.id_offset = 10;
  EXPECT_EQ(offset.PointIndex(map_, 9), -1);  // below the offset: no point
}

// id_offset moves every reported id (OpenVINS keeps low ids for ArUco tags); nothing else changes.
TEST_F(CameraRigTest, IdOffsetIsAddedToEveryId) {
  nlohmann::json config = StereoRigConfig();
  config["use_stereo"] = false;
  auto plain = MakeRig(config);
  config["id_offset"] = 4000;
  auto offset = MakeRig(config);
  for (int cam = 0; cam < 2; ++cam) {
    std::vector<CameraObservation> a, b;
    plain->Observe(cam, 5000000000, trajectory_, map_, &a);
    offset->Observe(cam, 5000000000, trajectory_, map_, &b);
    ASSERT_FALSE(a.empty());
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(b[i].feature_id, a[i].feature_id + 4000);
      EXPECT_EQ(b[i].uv_noisy, a[i].uv_noisy);
    }
  }
}

// The default selection spreads points over the image: every bucket that has visible points
// gets some, and the same run twice gives the same choice.
TEST_F(CameraRigTest, SpreadSelectionCoversTheImageAndIsDeterministic) {
  nlohmann::json config = StereoRigConfig();
  config["num_pts"] = 48;  // one per bucket of the 8 x 6 grid
  auto first = MakeRig(config);
  auto second = MakeRig(config);
  std::vector<CameraObservation> a, b;
  for (TimeNs t : first->FrameStamps(0, 0, 10000000000)) {
    first->Observe(0, t, trajectory_, map_, &a);
    second->Observe(0, t, trajectory_, map_, &b);
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i].feature_id, b[i].feature_id);
    std::set<int> buckets;
    for (const auto& o : a) {
      buckets.insert(static_cast<int>(o.uv_true.y() * 6 / 480) * 8 +
                     static_cast<int>(o.uv_true.x() * 8 / 752));
    }
    if (a.size() == 48u) {
      EXPECT_GE(buckets.size(), 20u);
    }
  }
}

// Tracks continue: a point observed in one frame and still visible in the next is kept.
TEST_F(CameraRigTest, SpreadSelectionKeepsTrackedPoints) {
  std::vector<CameraObservation> prev, cur;
  int kept = 0, dropped = 0;
  const auto stamps = rig_->FrameStamps(0, 0, trajectory_.valid_range().end);
  VisibilityQuery reference(&rig_->camera(0).model(), VisibilityLimits{0.1, 7.0});
  for (size_t f = 0; f < stamps.size(); ++f) {
    rig_->Observe(0, stamps[f], trajectory_, map_, &cur);
    if (f > 0) {
      Kinematics k;
      trajectory_.Evaluate(stamps[f], Derivatives::kPose, &k);
      std::set<uint64_t> visible_ids, now;
      for (const auto& v : reference.FindBruteForce(map_, k.R_GI * rig_->camera(0).R_IC(),
                                                    k.p_GI + k.R_GI * rig_->camera(0).p_IC())) {
        visible_ids.insert(map_.id(v.index));
      }
      for (const auto& o : cur) now.insert(o.feature_id);
      for (const auto& o : prev) {
        if (!visible_ids.count(o.feature_id)) continue;
        (now.count(o.feature_id) ? kept : dropped)++;
      }
    }
    std::swap(prev, cur);
  }
  EXPECT_GT(kept, 10000);
  EXPECT_LT(dropped, kept / 20);  // tracks survive while their point stays visible
}

// The spread selection is exactly its documented rule, written here the plain way: buckets of the
// 8 x 6 grid, in each the points observed in the previous frame first, then the rest, both in the
// query's order; then rounds over the buckets in order, one point from each that has one left.
// (With no more than num_pts visible, all are reported in the query's order.)
TEST_F(CameraRigTest, SpreadSelectionFollowsTheRoundRobinRule) {
  const RigCamera& camera = rig_->camera(0);
  VisibilityQuery query(&camera.model(), VisibilityLimits{0.1, 7.0});
  std::set<uint64_t> previous;
  std::vector<CameraObservation> frame;
  int frames_with_selection = 0;
  for (TimeNs t : rig_->FrameStamps(0, 0, trajectory_.valid_range().end)) {
    ASSERT_TRUE(rig_->Observe(0, t, trajectory_, map_, &frame));
    Kinematics k;
    trajectory_.Evaluate(t, Derivatives::kPose, &k);
    const auto visible = query.Find(map_, k.R_GI * camera.R_IC(), k.p_GI + k.R_GI * camera.p_IC());
    std::vector<std::vector<uint64_t>> queue(48);
    for (int tier = 0; tier < 2; ++tier) {
      for (const VisiblePoint& v : visible) {
        const uint64_t id = map_.id(v.index);
        if ((previous.count(id) ? 0 : 1) != tier) continue;
        const int bx = std::min(7, static_cast<int>(v.uv.x() * 8 / camera.model().width()));
        const int by = std::min(5, static_cast<int>(v.uv.y() * 6 / camera.model().height()));
        queue[by * 8 + bx].push_back(id);
      }
    }
    std::vector<uint64_t> expected;
    if (visible.size() <= 250) {
      for (const VisiblePoint& v : visible) expected.push_back(map_.id(v.index));
    }
    for (size_t round = 0; expected.size() < std::min<size_t>(250, visible.size()); ++round) {
      for (const auto& q : queue) {
        if (round < q.size() && expected.size() < 250) expected.push_back(q[round]);
      }
    }
    std::vector<uint64_t> got;
    for (const auto& o : frame) got.push_back(o.feature_id);
    ASSERT_EQ(got, expected) << "frame at " << t << " ns";
    frames_with_selection += visible.size() > 250;
    previous = std::set<uint64_t>(got.begin(), got.end());
  }
  EXPECT_GT(frames_with_selection, 100);
}

// The lookahead (visibility on a second thread) changes nothing: the same observations, bit for
// bit, for both cameras of a stereo rig observed in turn, also when the caller skips frames,
// asks for a frame not in the list, asks past the trajectory's end, and stops half way.
TEST_F(CameraRigTest, LookaheadGivesIdenticalObservations) {
  auto inline_rig = MakeRig(StereoRigConfig());
  auto ahead_rig = MakeRig(StereoRigConfig());
  const TimeNs end = trajectory_.valid_range().end;
  std::vector<std::vector<TimeNs>> stamps(2);
  for (int c = 0; c < 2; ++c) {
    stamps[c] = inline_rig->FrameStamps(c, 0, end + 2000000000);  // past the end, too
    ahead_rig->StartLookahead(c, stamps[c], trajectory_, map_);
  }
  std::vector<CameraObservation> a, b;
  size_t compared = 0;
  for (size_t k = 0; k < stamps[0].size(); ++k) {
    for (int c = 0; c < 2; ++c) {
      if (k % 17 == 5) continue;  // skipped frames
      TimeNs t = stamps[c][k];
      if (k % 23 == 7) t += 1234;  // a stamp the lookahead does not have
      const bool ok_a = inline_rig->Observe(c, t, trajectory_, map_, &a);
      const bool ok_b = ahead_rig->Observe(c, t, trajectory_, map_, &b);
      ASSERT_EQ(ok_a, ok_b) << "camera " << c << " frame " << k;
      ASSERT_EQ(a.size(), b.size()) << "camera " << c << " frame " << k;
      for (size_t i = 0; i < a.size(); ++i) {
        ASSERT_EQ(a[i].feature_id, b[i].feature_id);
        ASSERT_EQ(a[i].uv_noisy, b[i].uv_noisy);
        ASSERT_EQ(a[i].uv_true, b[i].uv_true);
      }
      compared += a.size();
    }
    if (k == stamps[0].size() / 2) {
      const double cpu_before_stop_s = ahead_rig->LookaheadCpuSeconds();
      ahead_rig->StopLookahead(1);  // the rest inline
      // A stopped worker's CPU stays counted.
      EXPECT_GE(ahead_rig->LookaheadCpuSeconds(), cpu_before_stop_s);
    }
  }
  EXPECT_GT(compared, 50000u);
  // The workers ran the queries of every frame: their CPU time shows (camera 0's worker has
  // finished its list by now, camera 1's was stopped).
  EXPECT_GT(ahead_rig->LookaheadCpuSeconds(), 0.0);
  EXPECT_EQ(inline_rig->LookaheadCpuSeconds(), 0.0);
  // Destroying a rig whose lookahead is still ahead stops it.
  auto abandoned = MakeRig(StereoRigConfig());
  abandoned->StartLookahead(0, stamps[0], trajectory_, map_);
  ASSERT_TRUE(abandoned->Observe(0, stamps[0][0], trajectory_, map_, &a));
}

// Turning on the spot about z at 2 rad/s, 1 m up.
class SpinInPlace : public Trajectory {
 public:
  static constexpr double kRate = 2.0;
  TimeRange valid_range() const override { return {0, 3000000000}; }
  bool Evaluate(TimeNs t, Derivatives, Kinematics* k) const override {
    if (!valid_range().Contains(t)) return false;
    k->p_GI = Eigen::Vector3d(0, 0, 1);
    k->R_GI =
        Eigen::AngleAxisd(kRate * NanosToSeconds(t), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return true;
  }
};

// With a rolling shutter of 48 ms (480 rows at 1e-4 s) on a 2 rad/s turn, the late rows see a
// band about 44 px wide that the stamp's pose (row 0's) does not. With every point selected, the
// frame holds exactly the points some row sees at its own time, each at the pixel of that row, as a
// brute-force search over the rows finds them, with and without the lookahead.
TEST(CameraRigRollingShutterTest, EveryPointARowSeesIsACandidateAtItsRowsPixel) {
  const SpinInPlace trajectory;
  FeatureMap map;
  RandomStream draw(5, "cylinder");
  for (uint64_t id = 0; id < 4000; ++id) {
    const double angle = 2 * M_PI * draw.Uniform();
    const Eigen::Vector3d p(4 * std::cos(angle), 4 * std::sin(angle), 4 * draw.Uniform() - 1);
    ASSERT_TRUE(map.Add(id, p).ok());
  }
  const nlohmann::json config = {
      {"cameras",
       {{{"model", {{"type", "pinhole"}}},  // 752 x 480, fx 458.654
         {"T_IC", ToJson(Extrinsics(ForwardCameraRotation(), Eigen::Vector3d::Zero()))},
         {"pixel_noise_sigma", 0.0}}}},
      {"num_pts", 100000},
      {"max_depth", 10.0}};
  constexpr double kLineDelay = 1e-4;
  for (bool lookahead : {false, true}) {
    SCOPED_TRACE(lookahead ? "lookahead" : "inline");
    auto rig = MakeRig(config);
    rig->SetRowTiming(0, kLineDelay, 0.0);
    const std::vector<TimeNs> stamps = rig->FrameStamps(0, 0, 2000000000);
    if (lookahead) rig->StartLookahead(0, stamps, trajectory, map);
    const RigCamera& cam = rig->camera(0);
    const CameraModel& lens = cam.model();
    int only_later_rows_see = 0, compared = 0;
    std::vector<CameraObservation> frame;
    for (const TimeNs t_cam : stamps) {
      ASSERT_TRUE(rig->Observe(0, t_cam, trajectory, map, &frame));
      std::map<uint64_t, Eigen::Vector2d> observed;
      for (const CameraObservation& o : frame) observed[o.feature_id] = o.uv_true;
      const TimeNs t_imu = rig->ImuTime(0, t_cam);
      // Row v's view of p: its pixel from the pose of v's time.
      const auto at_row = [&](const Eigen::Vector3d& p, double v, Eigen::Vector2d* uv) {
        Kinematics k;
        const TimeNs t = t_imu + static_cast<TimeNs>(std::llround(v * kLineDelay * 1e9));
        if (!trajectory.Evaluate(t, Derivatives::kPose, &k)) return false;
        const Eigen::Vector3d p_C = (k.R_GI * cam.R_IC()).transpose() * (p - k.p_GI);
        return p_C.z() >= 0.1 && p_C.z() <= 10.0 && lens.Project(p_C, uv);
      };
      for (size_t i = 0; i < map.size(); ++i) {
        const Eigen::Vector3d& p = map.position(i);
        // The row v where g(v) = v(row v's pixel) - v changes sign, by bisection.
        std::optional<Eigen::Vector2d> found;
        Eigen::Vector2d uv;
        double v0 = 0, g0 = at_row(p, 0, &uv) ? uv.y() : NAN;
        for (double v1 = 4; v1 <= lens.height() && !found; v1 += 4) {
          const double g1 = at_row(p, v1, &uv) ? uv.y() - v1 : NAN;
          if (std::isfinite(g0) && std::isfinite(g1) && (g0 <= 0) != (g1 <= 0)) {
            double a = v0, b = v1, ga = g0;
            for (int it = 0; it < 60; ++it) {
              const double m = 0.5 * (a + b);
              const double gm = at_row(p, m, &uv) ? uv.y() - m : NAN;
              if ((gm <= 0) == (ga <= 0)) {
                a = m;
                ga = gm;
              } else {
                b = m;
              }
            }
            if (at_row(p, 0.5 * (a + b), &uv) && lens.InImage(uv)) found = uv;
          }
          v0 = v1;
          g0 = g1;
        }
        const auto it = observed.find(map.id(i));
        // Within half a pixel of the image's edge either answer is right: the rig's fixed
        // point gives up on a point whose iterates cross the edge on their way.
        const bool at_edge = found.has_value() &&
                             (found->x() < 0.5 || found->y() < 0.5 ||
                              found->x() > lens.width() - 0.5 || found->y() > lens.height() - 0.5);
        if (at_edge) continue;
        ASSERT_EQ(found.has_value(), it != observed.end())
            << "point " << i << " frame " << t_cam << (found ? " seen by a row" : " seen by none");
        if (!found.has_value()) continue;
        ++compared;
        // Row times are whole nanoseconds, and the image moves about 920 px/s (9.2e-7 px a ns):
        // the rig's rounding and the search's may differ by a few ns.
        EXPECT_LT((it->second - *found).norm(), 4e-6) << "point " << i;
        // The stamp's pose (row 0's) does not see it: selection at the stamp missed it.
        if (!at_row(p, 0, &uv) || !lens.InImage(uv)) ++only_later_rows_see;
      }
    }
    EXPECT_GT(compared, 5000);
    EXPECT_GT(only_later_rows_see, 100);
    std::printf("%d observations compared, %d that the stamp's pose does not see\n", compared,
                only_later_rows_see);
  }
}

// A trajectory (or lens: a user's plugin) that throws on the lookahead's worker: the exception
// reaches the caller, at the frame it was thrown for, instead of ending the process.
TEST_F(CameraRigTest, LookaheadRethrowsTheWorkersExceptionToTheCaller) {
  class ThrowingTrajectory : public CircleTestTrajectory {
   public:
    using CircleTestTrajectory::CircleTestTrajectory;
    bool Evaluate(TimeNs t, Derivatives order, Kinematics* out) const override {
      if (t >= 10000000000) throw std::domain_error("spline knot out of range");
      return CircleTestTrajectory::Evaluate(t, order, out);
    }
  };
  const ThrowingTrajectory trajectory(30.0);
  auto rig = MakeRig(StereoRigConfig());
  const std::vector<TimeNs> stamps = rig->FrameStamps(0, 0, trajectory.valid_range().end);
  rig->StartLookahead(0, stamps, trajectory, map_);
  std::vector<CameraObservation> frame;
  TimeNs reached = -1;
  std::string caught;
  try {
    for (const TimeNs t : stamps) {
      rig->Observe(0, t, trajectory, map_, &frame);
      reached = t;
    }
  } catch (const std::domain_error& e) {
    caught = e.what();
  }
  EXPECT_EQ(caught, "spline knot out of range");
  EXPECT_EQ(reached, 9900000000);  // every frame before 10 s
}

TEST_F(CameraRigTest, OpenVinsSelectionKeepsLowestIds) {
  nlohmann::json config = StereoRigConfig();
  config["selection"] = "openvins";
  auto rig = MakeRig(config);
  std::vector<CameraObservation> frame;
  VisibilityQuery reference(&rig->camera(0).model(), VisibilityLimits{0.1, 7.0});
  rig->Observe(0, 5000000000, trajectory_, map_, &frame);
  Kinematics k;
  trajectory_.Evaluate(5000000000, Derivatives::kPose, &k);
  std::vector<uint64_t> ids;
  for (const auto& v : reference.FindBruteForce(map_, k.R_GI * rig->camera(0).R_IC(),
                                                k.p_GI + k.R_GI * rig->camera(0).p_IC())) {
    ids.push_back(map_.id(v.index));
  }
  ASSERT_GT(ids.size(), 250u);
  std::sort(ids.begin(), ids.end());
  std::vector<uint64_t> got;
  for (const auto& o : frame) got.push_back(o.feature_id);
  EXPECT_EQ(got, std::vector<uint64_t>(ids.begin(), ids.begin() + 250));
}

TEST(CameraRigConfig, ErrorsNameTheirPaths) {
  nlohmann::json config = StereoRigConfig();
  config["cameras"][0]["T_IC"][0][0] = 2.0;  // not a rotation
  config["cameras"][1]["name"] = "left";     // duplicate
  config["cameras"][1]["model"]["distortion"] = {0.1};
  auto params = ReadParams<CameraRigParams>(config, "", "rig");
  ASSERT_FALSE(params.ok());
  const std::string message(params.status().message());
  EXPECT_THAT(message, ::testing::HasSubstr("cameras[1].model.distortion"));
  config["cameras"][1]["model"]["distortion"] = {0.1, 0, 0, 0};
  params = ReadParams<CameraRigParams>(config, "", "rig");
  ASSERT_FALSE(params.ok());
  EXPECT_THAT(std::string(params.status().message()), ::testing::HasSubstr("cameras[0].T_IC"));
  // Cross-camera checks run once every camera reads cleanly.
  config["cameras"][0]["T_IC"][0][0] = StereoRigConfig()["cameras"][0]["T_IC"][0][0];
  params = ReadParams<CameraRigParams>(config, "", "rig");
  ASSERT_FALSE(params.ok());
  EXPECT_THAT(std::string(params.status().message()),
              ::testing::HasSubstr("cameras[1].name: camera name \"left\" is used twice"));
}

// The ids must fit the int64 the files hold (kMaxFeatureId): an id_offset above it is a config
// error; one that the map's ids and the camera count push past it is refused with the largest
// that fits, once the map is built.
TEST(CameraRigConfig, FeatureIdsAboveInt64AreRefused) {
  nlohmann::json config = StereoRigConfig();
  config["id_offset"] = 18446744073709551000u;
  auto refused = ReadParams<CameraRigParams>(config, "cameras", "scene");
  ASSERT_FALSE(refused.ok());
  EXPECT_THAT(std::string(refused.status().message()),
              ::testing::HasSubstr("cameras.id_offset: 18446744073709551000 is above "
                                   "9223372036854775807 (2^63 - 1)"));

  FeatureMap map;
  ASSERT_TRUE(map.Add(0, Eigen::Vector3d::Zero()).ok());
  ASSERT_TRUE(map.Add(999, Eigen::Vector3d::Ones()).ok());
  config["id_offset"] = kMaxFeatureId - 999;
  auto params = ReadParams<CameraRigParams>(config, "cameras", "scene");
  ASSERT_TRUE(params.ok()) << params.status();
  EXPECT_TRUE(params->CheckFeatureIds(map, "cameras").ok());  // one id for both (use_stereo)
  params->id_offset = kMaxFeatureId - 998;
  absl::Status status = params->CheckFeatureIds(map, "cameras");
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(status.message(),
            "cameras.id_offset: 9223372036854774809 added to the map's ids, up to 999, makes ids "
            "up to 9223372036854775808, above 9223372036854775807 (2^63 - 1), the largest feature "
            "id the outputs hold (they write int64): at most 9223372036854774808 with this map");
  // Without use_stereo the second camera's ids go up to 2 * 1000 - 1.
  params->use_stereo = false;
  params->id_offset = kMaxFeatureId - 1999;
  EXPECT_TRUE(params->CheckFeatureIds(map, "cameras").ok());
  params->id_offset = kMaxFeatureId - 1998;
  status = params->CheckFeatureIds(map, "cameras");
  EXPECT_THAT(std::string(status.message()),
              ::testing::HasSubstr("cameras.id_offset: 9223372036854773809 added to the 2 "
                                   "cameras' ids without use_stereo"));
  EXPECT_THAT(std::string(status.message()), ::testing::HasSubstr("at most 9223372036854773808"));
  // Map ids alone past it: no id_offset helps.
  FeatureMap huge;
  ASSERT_TRUE(huge.Add(kMaxFeatureId / 2 + 1, Eigen::Vector3d::Zero()).ok());
  params->id_offset = 0;
  status = params->CheckFeatureIds(huge, "cameras");
  EXPECT_THAT(std::string(status.message()),
              ::testing::HasSubstr("cameras.use_stereo: the 2 cameras' ids without use_stereo "
                                   "(map id + camera index * (largest map id 4611686018427387904 "
                                   "+ 1)), up to 9223372036854775809, are above"));
  params->use_stereo = true;
  EXPECT_TRUE(params->CheckFeatureIds(huge, "cameras").ok());
}

TEST(CameraRigConfig, DefaultsAreOpenVinsRpngSimCam0) {
  auto params = ReadParams<CameraRigParams>(nlohmann::json::object(), "", "rig");
  ASSERT_TRUE(params.ok()) << params.status();
  auto rig = CameraRig::Create(*params, 10.0, 0);
  ASSERT_TRUE(rig.ok()) << rig.status();
  EXPECT_STREQ((*rig)->camera(0).model().type(), "pinhole_radtan");
  EXPECT_EQ((*rig)->camera(0).name(), "cam0");
  EXPECT_EQ((*rig)->camera(0).rate_hz(), 10.0);
  EXPECT_NEAR((*rig)->camera(0).p_IC().x(), -0.0216401454975, 1e-15);
}

}  // namespace
}  // namespace visim
