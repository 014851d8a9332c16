#include "features/random_rays.h"

#include <memory>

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

TEST(RandomRays, RejectsInvertedDepthRange) {
  auto generator = Registry<FeatureMapGenerator>::Get().Create(
      {{"type", "random_rays"}, {"min_depth", 6.0}, {"max_depth", 5.0}}, "feature_map");
  ASSERT_FALSE(generator.ok());
  EXPECT_NE(generator.status().message().find("feature_map.max_depth"), std::string::npos)
      << generator.status();
}

}  // namespace
}  // namespace visim
