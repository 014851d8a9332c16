#include "noise/seed_set.h"

#include "gtest/gtest.h"
#include "plugins/params.h"

namespace visim {
namespace {

TEST(SeedSetTest, DefaultsAreOpenVinsSeeds) {
  const SeedSet seeds;
  EXPECT_EQ(seeds.state_init, 10u);
  EXPECT_EQ(seeds.perturb, 0u);
  EXPECT_EQ(seeds.measurements, 0u);
  EXPECT_EQ(seeds.run_index, 0u);
}

TEST(SeedSetTest, RunZeroIsTheBaseSeed) {
  SeedSet seeds;
  seeds.measurements = 1234;
  EXPECT_EQ(seeds.Seed(SeedKind::kMeasurements), 1234u);
  EXPECT_EQ(seeds.Seed(SeedKind::kStateInit), 10u);
}

TEST(SeedSetTest, RunSeedFollowsTheDocumentedFormula) {
  SeedSet seeds;
  seeds.perturb = 5;
  seeds.run_index = 3;
  EXPECT_EQ(seeds.Seed(SeedKind::kPerturb), 5u + 3u * 0x9e3779b97f4a7c15ULL);
  EXPECT_EQ(RunSeed(5, 3), seeds.Seed(SeedKind::kPerturb));
}

TEST(SeedSetTest, StreamIsTheStreamOfTheRunSeed) {
  SeedSet seeds;
  seeds.measurements = 77;
  seeds.run_index = 2;
  RandomStream made = MakeStream(seeds, SeedKind::kMeasurements, "imu0");
  RandomStream direct(RunSeed(77, 2), "imu0");
  for (int i = 0; i < 100; ++i) ASSERT_EQ(made.NextU64(), direct.NextU64());
}

TEST(SeedSetTest, RunsKindsAndNamesGiveDistinctStreams) {
  SeedSet seeds;
  const uint64_t base = MakeStream(seeds, SeedKind::kMeasurements, "imu0").NextU64();
  SeedSet run1 = seeds;
  run1.run_index = 1;
  EXPECT_NE(base, MakeStream(run1, SeedKind::kMeasurements, "imu0").NextU64());
  // perturb and measurements share the default base 0 in OpenVINS; with the same name they
  // intentionally coincide (same seed), so only the name separates them.
  EXPECT_NE(base, MakeStream(seeds, SeedKind::kStateInit, "imu0").NextU64());
  EXPECT_NE(base, MakeStream(seeds, SeedKind::kMeasurements, "cam0").NextU64());
}

TEST(SeedSetTest, ReadsFromJson) {
  auto seeds = ReadParams<SeedSet>({{"measurements", 3}, {"run_index", 12}});
  ASSERT_TRUE(seeds.ok()) << seeds.status();
  EXPECT_EQ(seeds->measurements, 3u);
  EXPECT_EQ(seeds->run_index, 12u);
  EXPECT_FALSE(ReadParams<SeedSet>({{"measurment", 3}}).ok());
  EXPECT_FALSE(ReadParams<SeedSet>({{"run_index", -1}}).ok());
}

}  // namespace
}  // namespace visim
