#include "features/random_rays.h"

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "features/feature_map_generator.h"
#include "features/test/test_scene.h"
#include "features/visibility.h"
#include "gtest/gtest.h"
#include "plugins/registry.h"

namespace visim {
namespace {

using testing::CircleTestTrajectory;
using testing::ForwardCameraRotation;

std::unique_ptr<FeatureMapGenerator> MakeGenerator(const nlohmann::json& config) {
  auto generator = Registry<FeatureMapGenerator>::Get().Create(config);
  VISIM_CHECK(generator.ok()) << generator.status().message();
  return std::move(generator).value();
}

// OpenVINS's guarantee: at every 0.25 s step of the trajectory, every camera sees at least
// num_pts map points (the generator tops the count up to exactly that where it falls short).
TEST(RandomRays, EveryStepOfEveryCameraSeesAtLeastNumPts) {
  CircleTestTrajectory trajectory(30.0);
  testing::TestPinhole forward_lens;
  testing::TestFisheye backward_lens;
  MapGenerationContext context;
  context.trajectory = &trajectory;
  const Eigen::Matrix3d R_back =
      ForwardCameraRotation() *
      Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix();
  context.cameras = {{&forward_lens, ForwardCameraRotation(), Eigen::Vector3d(0.1, 0, 0)},
                     {&backward_lens, R_back, Eigen::Vector3d(-0.1, 0, 0)}};
  context.seed = 42;
  auto map = MakeGenerator({{"type", "random_rays"}})->Generate(context);
  ASSERT_TRUE(map.ok()) << map.status();
  ASSERT_GT(map->size(), 500u);
  for (size_t i = 0; i < map->size(); ++i) ASSERT_EQ(map->id(i), i);  // ids in creation order
  for (const MapGenerationCamera& cam : context.cameras) {
    VisibilityQuery query(cam.camera, VisibilityLimits{0.1, 7.0});
    int steps = 0;
    for (TimeNs t = 0; t <= trajectory.valid_range().end; t += 250000000) {
      Kinematics k;
      ASSERT_TRUE(trajectory.Evaluate(t, Derivatives::kPose, &k));
      const size_t seen = query.Find(*map, k.R_GI * cam.R_IC, k.p_GI + k.R_GI * cam.p_IC).size();
      EXPECT_GE(seen, 250u) << "t = " << t;
      ++steps;
    }
    EXPECT_EQ(steps, 121);
  }
}

// New points lie on rays of the camera at depth Z in [min_depth, max_depth]: with a camera that
// never moves, every point is at such a depth from it.
TEST(RandomRays, PointsLieAtTheConfiguredDepths) {
  class Still : public Trajectory {
   public:
    TimeRange valid_range() const override { return {0, 2000000000}; }
    bool Evaluate(TimeNs t, Derivatives, Kinematics* k) const override {
      if (t < 0 || t > 2000000000) return false;
      *k = Kinematics();
      return true;
    }
  } still;
  testing::TestPinhole lens;
  MapGenerationContext context{
      &still, {{&lens, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()}}, 1};
  auto map =
      MakeGenerator(
          {{"type", "random_rays"}, {"num_pts", 400}, {"min_depth", 2.0}, {"max_depth", 3.0}})
          ->Generate(context);
  ASSERT_TRUE(map.ok()) << map.status();
  EXPECT_EQ(map->size(), 400u);  // the first step creates them all; later steps see them
  for (size_t i = 0; i < map->size(); ++i) {
    EXPECT_GE(map->position(i).z(), 2.0);
    EXPECT_LE(map->position(i).z(), 3.0);
  }
}

TEST(RandomRays, SameSeedSameMapOtherSeedOtherMap) {
  CircleTestTrajectory trajectory(10.0);
  testing::TestPinhole lens;
  MapGenerationContext context{
      &trajectory, {{&lens, ForwardCameraRotation(), Eigen::Vector3d::Zero()}}, 7};
  auto generator = MakeGenerator({{"type", "random_rays"}});
  auto a = generator->Generate(context);
  auto b = generator->Generate(context);
  context.seed = 8;
  auto c = generator->Generate(context);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  ASSERT_EQ(a->size(), b->size());
  for (size_t i = 0; i < a->size(); ++i) ASSERT_EQ(a->position(i), b->position(i));
  EXPECT_NE(a->position(0), c->position(0));
}

// Drives straight along x at 1.5 m/s for 200 s (300 m), facing along its path, with a small
// height and yaw wobble: a path that never comes back, so a span's map is all the span sees.
class StraightTestTrajectory : public Trajectory {
 public:
  TimeRange valid_range() const override { return {0, 200000000000}; }
  bool Evaluate(TimeNs t_ns, Derivatives order, Kinematics* out) const override {
    VISIM_CHECK(order == Derivatives::kPose);
    if (!valid_range().Contains(t_ns)) return false;
    const double t = NanosToSeconds(t_ns);
    out->p_GI = Eigen::Vector3d(1.5 * t, 0.5 * std::sin(0.3 * t), 1.0 + 0.2 * std::sin(0.7 * t));
    out->R_GI =
        Eigen::AngleAxisd(0.3 * std::sin(0.2 * t), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return true;
  }
};

// A map generated for a simulated span is the full map's first points (same ids, same positions:
// the stream is drawn in the same order and stepping only stops early), costs about the span's
// share of the steps, and every pose of the span sees exactly what it sees in the full map.
TEST(RandomRays, SpanMapIsThePrefixOfTheFullMapThatTheSpanSees) {
  StraightTestTrajectory trajectory;
  testing::TestPinhole lens;
  MapGenerationContext context{
      &trajectory, {{&lens, ForwardCameraRotation(), Eigen::Vector3d(0.1, 0, 0), 7.0}}, 3};
  auto full = MakeGenerator({{"type", "random_rays"}})->Generate(context);
  auto generator = MakeGenerator({{"type", "random_rays"}, {"extent", "simulated"}});
  context.simulated = {30000000000, 50000000000};  // 10 % of the path, not at its start
  auto span = generator->Generate(context);
  ASSERT_TRUE(full.ok() && span.ok());
  ASSERT_GT(span->size(), 250u);
  // The span ends at 75 m; the steps past it that may still add points it sees reach about
  // 2 x 9.9 m further (pinhole corner rays at 7 m depth), so about 38 % of the steps run.
  EXPECT_LT(span->size(), full->size() * 2 / 5) << full->size();
  for (size_t i = 0; i < span->size(); ++i) {
    ASSERT_EQ(span->id(i), full->id(i));
    ASSERT_EQ(span->position(i), full->position(i)) << "point " << i;
  }
  VisibilityQuery in_span(&lens, VisibilityLimits{0.1, 7.0});
  VisibilityQuery in_full(&lens, VisibilityLimits{0.1, 7.0});
  int poses = 0;
  for (TimeNs t = context.simulated.begin; t <= context.simulated.end; t += 10000000, ++poses) {
    Kinematics k;
    ASSERT_TRUE(trajectory.Evaluate(t, Derivatives::kPose, &k));
    const Eigen::Matrix3d R_GC = k.R_GI * ForwardCameraRotation();
    const Eigen::Vector3d p_GC = k.p_GI + k.R_GI * Eigen::Vector3d(0.1, 0, 0);
    const auto a = in_span.Find(*span, R_GC, p_GC);
    std::vector<VisiblePoint> b(in_full.Find(*full, R_GC, p_GC).begin(),
                                in_full.Find(*full, R_GC, p_GC).end());
    ASSERT_GE(a.size(), 250u) << "t = " << t;
    ASSERT_EQ(a.size(), b.size()) << "t = " << t;
    for (size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(span->id(a[i].index), full->id(b[i].index)) << "t = " << t;
      ASSERT_EQ(a[i].uv, b[i].uv) << "t = " << t;
    }
  }
  EXPECT_EQ(poses, 2001);
}

// A lens whose batch unprojection reports failure on some calls (every call, or every third)
// while its single unprojection is the wrapped lens's: the generator must fall back to drawing
// those steps one point at a time and give the same map.
class BatchFailsSometimes : public CameraModel {
 public:
  BatchFailsSometimes(const CameraModel& lens, int fail_every)
      : CameraModel(lens.width(), lens.height()), lens_(lens), fail_every_(fail_every) {}
  bool Project(const Eigen::Vector3d& p, Eigen::Vector2d* uv,
               Eigen::Matrix<double, 2, 3>* J_p) const override {
    return lens_.Project(p, uv, J_p);
  }
  void ProjectBatch(absl::Span<const Eigen::Vector3d> p, Eigen::Vector2d* uv,
                    uint8_t* valid) const override {
    lens_.ProjectBatch(p, uv, valid);
  }
  bool Unproject(const Eigen::Vector2d& uv, Eigen::Vector3d* b) const override {
    return lens_.Unproject(uv, b);
  }
  void UnprojectBatch(absl::Span<const Eigen::Vector2d> uv, Eigen::Vector3d* b,
                      uint8_t* valid) const override {
    lens_.UnprojectBatch(uv, b, valid);
    if (++calls_ % fail_every_ == 0 && !uv.empty()) valid[uv.size() / 2] = 0;
  }
  std::vector<double> intrinsics() const override { return lens_.intrinsics(); }
  const char* type() const override { return "batch_fails_sometimes"; }

 private:
  const CameraModel& lens_;
  int fail_every_;
  mutable int calls_ = 0;  // single-threaded test
};

// The batched draws give the map of one draw at a time: for a pinhole (every batch usable), a
// fisheye whose corners beyond 84 degrees are unusable (batches fall back on their own, and give
// up batching where fallbacks are common), and both with batches that fail every call or every
// third.
TEST(RandomRays, BatchedDrawsGiveTheMapOfDrawsOneAtATime) {
  CircleTestTrajectory trajectory(20.0);
  testing::TestPinhole pinhole;
  testing::TestFisheye fisheye;
  for (const CameraModel* lens : std::vector<const CameraModel*>{&pinhole, &fisheye}) {
    SCOPED_TRACE(lens->type() + std::string(" lens"));
    const auto generate = [&](const CameraModel& camera) {
      MapGenerationContext context{
          &trajectory, {{&camera, ForwardCameraRotation(), Eigen::Vector3d(0.1, 0, 0)}}, 11};
      auto map = MakeGenerator({{"type", "random_rays"}})->Generate(context);
      VISIM_CHECK(map.ok()) << map.status().message();
      return std::move(map).value();
    };
    const FeatureMap reference = generate(*lens);
    ASSERT_GT(reference.size(), 1000u);
    for (const int fail_every : {1, 3}) {
      SCOPED_TRACE(fail_every);
      const BatchFailsSometimes failing(*lens, fail_every);
      const FeatureMap map = generate(failing);
      ASSERT_EQ(map.size(), reference.size());
      for (size_t i = 0; i < map.size(); ++i) {
        ASSERT_EQ(map.id(i), reference.id(i));
        ASSERT_EQ(map.position(i), reference.position(i)) << "point " << i;
      }
    }
  }
}

TEST(RandomRays, RejectsInvertedDepthRange) {
  auto generator = Registry<FeatureMapGenerator>::Get().Create(
      {{"type", "random_rays"}, {"min_depth", 6.0}, {"max_depth", 5.0}}, "feature_map");
  ASSERT_FALSE(generator.ok());
  EXPECT_NE(generator.status().message().find("feature_map.max_depth"), std::string::npos)
      << generator.status();
}

}  // namespace
}  // namespace visim
