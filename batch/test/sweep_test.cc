#include "batch/sweep.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace visim::batch {
namespace {

using ::testing::HasSubstr;

TEST(SweepTest, BareAndNamedPatchesExpandInOrder) {
  const nlohmann::json sweep = nlohmann::json::parse(R"([
    {"seeds": {"perturb": 1}},
    {"name": "fast", "patch": {"trajectory": {"period_s": 5}}}
  ])");
  auto settings = ParseSweep(sweep, "sweep.json");
  ASSERT_TRUE(settings.ok()) << settings.status();
  ASSERT_EQ(settings->size(), 2u);
  EXPECT_EQ((*settings)[0].name, "setting_000");
  EXPECT_EQ((*settings)[0].patch, sweep[0]);
  EXPECT_EQ((*settings)[1].name, "fast");
  EXPECT_EQ((*settings)[1].patch, sweep[1]["patch"]);
}

TEST(SweepTest, MergePatchFollowsRfc7386) {
  const nlohmann::json scene = nlohmann::json::parse(
      R"({"name": "a", "trajectory": {"type": "t", "x": 1, "y": 2}, "list": [1, 2]})");
  const nlohmann::json patch =
      nlohmann::json::parse(R"({"trajectory": {"x": 5, "y": null}, "list": [3]})");
  EXPECT_EQ(
      ApplyMergePatch(scene, patch),
      nlohmann::json::parse(R"({"name": "a", "trajectory": {"type": "t", "x": 5}, "list": [3]})"));
}

TEST(SweepTest, PatchSetsTheValuesItGivesAndAllUnderThem) {
  const nlohmann::json patch = nlohmann::json::parse(
      R"({"imu": {"rate_hz": 100, "gyro_noise": [{"type": "white"}]}, "name": null,
          "cameras": 3})");
  EXPECT_TRUE(PatchSets(patch, "imu.rate_hz"));
  EXPECT_TRUE(PatchSets(patch, "imu.gyro_noise"));
  EXPECT_TRUE(PatchSets(patch, "imu.gyro_noise[0].sigma"));  // the array is replaced whole
  EXPECT_TRUE(PatchSets(patch, "name"));                     // deleted
  EXPECT_TRUE(PatchSets(patch, "cameras.cameras[0].fx"));    // under a value it replaces
  EXPECT_FALSE(PatchSets(patch, "imu"));                     // merged, not replaced
  EXPECT_FALSE(PatchSets(patch, "imu.gravity"));
  EXPECT_FALSE(PatchSets(patch, "trajectory.file"));
  EXPECT_FALSE(PatchSets(nlohmann::json::object(), "imu.rate_hz"));
}

TEST(SweepTest, EveryProblemIsReportedWithItsPath) {
  const nlohmann::json sweep = nlohmann::json::parse(R"([
    3,
    {"name": "a b", "patch": {}},
    {"name": "x", "patch": []},
    {"name": "dup", "patch": {}},
    {"name": "dup", "patch": {}, "extra": 1}
  ])");
  auto settings = ParseSweep(sweep, "sweep.json");
  ASSERT_FALSE(settings.ok());
  const std::string message(settings.status().message());
  EXPECT_THAT(message, HasSubstr("sweep.json"));
  EXPECT_THAT(message, HasSubstr("[0]"));
  EXPECT_THAT(message, HasSubstr("[1].name"));
  EXPECT_THAT(message, HasSubstr("[2].patch"));
  EXPECT_THAT(message, HasSubstr("duplicate setting name \"dup\""));
  EXPECT_THAT(message, HasSubstr("[4].extra"));
}

// A setting named like one of the tools' own files ran all its runs and then failed, on every
// resume, to write that file over its folder.
TEST(SweepTest, NamesOfTheToolsOwnFilesAreRefused) {
  for (const char* name :
       {"sweep_summary.json", "batch_plan.json", ".monte_carlo.lock", "report.md", "report.csv",
        "error_vs_runtime.png", ".hidden", "slurm", "shared"}) {
    const nlohmann::json sweep = {{{"name", name}, {"patch", nlohmann::json::object()}}};
    auto settings = ParseSweep(sweep, "sweep.json");
    ASSERT_FALSE(settings.ok()) << name;
    EXPECT_THAT(std::string(settings.status().message()),
                HasSubstr("could collide with the tools' own files"))
        << name;
  }
  for (const char* name : {"knots_0.05", "imu.400", "json", "a.jsonl"}) {
    const nlohmann::json sweep = {{{"name", name}, {"patch", nlohmann::json::object()}}};
    EXPECT_TRUE(ParseSweep(sweep, "sweep.json").ok()) << name;
  }
}

TEST(SweepTest, NotAListIsAnError) {
  EXPECT_FALSE(ParseSweep(nlohmann::json::object(), "s").ok());
  EXPECT_FALSE(ParseSweep(nlohmann::json::array(), "s").ok());
}

}  // namespace
}  // namespace visim::batch
