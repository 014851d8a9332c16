#include "features/feature_map.h"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <vector>

#include "features/test/test_scene.h"
#include "features/visibility.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "noise/random_stream.h"

namespace visim {
namespace {

using testing::CircleTestTrajectory;
using testing::ForwardCameraRotation;
using ::testing::HasSubstr;

TEST(FeatureMap, StoresPointsWithIdsAndFindsThemByCell) {
  FeatureMap map(1.0);
  ASSERT_TRUE(map.Add(7, Eigen::Vector3d(0.5, 0.5, 0.5)).ok());
  ASSERT_TRUE(map.Add(3, Eigen::Vector3d(-0.5, 2.5, 0.1)).ok());
  ASSERT_TRUE(map.Add(9, Eigen::Vector3d(0.9, 0.1, 0.2)).ok());
  EXPECT_EQ(map.size(), 3u);
  EXPECT_EQ(map.max_id(), 9u);
  EXPECT_EQ(map.IndexOf(3), 1);
  EXPECT_EQ(map.IndexOf(4), -1);
  EXPECT_EQ(map.id(2), 9u);
  EXPECT_EQ(map.num_cells(), 2u);
  EXPECT_EQ(map.CellOf(Eigen::Vector3d(-0.5, 2.5, 0.1)), Eigen::Vector3i(-1, 2, 0));
  EXPECT_EQ(map.PointsInCell(Eigen::Vector3i(0, 0, 0)), (std::vector<uint32_t>{0, 2}));
  EXPECT_TRUE(map.PointsInCell(Eigen::Vector3i(5, 5, 5)).empty());
  EXPECT_EQ(map.FindCell(Eigen::Vector3i(5, 5, 5)), nullptr);
}

TEST(FeatureMap, RejectsDuplicateIdsAndNonFinitePoints) {
  FeatureMap map;
  ASSERT_TRUE(map.Add(1, Eigen::Vector3d::Zero()).ok());
  EXPECT_EQ(map.Add(1, Eigen::Vector3d::Ones()).code(), absl::StatusCode::kAlreadyExists);
  EXPECT_EQ(map.Add(2, Eigen::Vector3d(NAN, 0, 0)).code(), absl::StatusCode::kOutOfRange);
  EXPECT_EQ(map.Add(3, Eigen::Vector3d(1e9, 0, 0)).code(), absl::StatusCode::kOutOfRange);
  EXPECT_EQ(map.size(), 1u);
}

// The grid reaches 2^20 cells around the first point's cell, wherever that lies: a map at a UTM
// northing of 6.7e6 m holds points to 5.24e6 m on either side of it, and its cells' centres and
// lookups are the world's.
// The files write ids as int64: a larger id would come out negative.
TEST(FeatureMap, RejectsIdsAboveInt64) {
  FeatureMap map;
  ASSERT_TRUE(map.Add(kMaxFeatureId, Eigen::Vector3d::Zero()).ok());
  EXPECT_EQ(map.max_id(), uint64_t{9223372036854775807u});
  const absl::Status above = map.Add(kMaxFeatureId + 1, Eigen::Vector3d::Ones());
  EXPECT_EQ(above.code(), absl::StatusCode::kOutOfRange);
  EXPECT_EQ(above.message(),
            "map point id 9223372036854775808 is above 9223372036854775807 (2^63 - 1), the "
            "largest id the outputs hold");
}

TEST(FeatureMap, ReachIsCountedFromTheFirstPoint) {
  FeatureMap map(5.0);
  const Eigen::Vector3d first(3.9e5, 6.7e6, 12.0);
  ASSERT_TRUE(map.Add(0, first).ok());
  EXPECT_EQ(map.origin_cell(), Eigen::Vector3d(78000, 1340000, 2));
  EXPECT_EQ(map.CellOf(first), Eigen::Vector3i::Zero());
  const Eigen::Vector3d near(3.9e5 + 7.5, 6.7e6 - 2.5, 12.0);
  ASSERT_TRUE(map.Add(1, near).ok());
  EXPECT_EQ(map.CellOf(near), Eigen::Vector3i(1, -1, 0));
  EXPECT_EQ(map.CellCenter(map.CellOf(near)), Eigen::Vector3d(3.9e5 + 7.5, 6.7e6 - 2.5, 12.5));
  EXPECT_EQ(map.PointsInCell(Eigen::Vector3i(1, -1, 0)), (std::vector<uint32_t>{1}));
  // The last cell in reach on each side, and the first beyond.
  const double reach_m = FeatureMap::kCellReach * 5.0;
  EXPECT_TRUE(map.Add(2, Eigen::Vector3d(3.9e5, 6.7e6 + reach_m - 1.0, 12.0)).ok());
  EXPECT_TRUE(map.Add(3, Eigen::Vector3d(3.9e5, 6.7e6 - reach_m, 12.0)).ok());
  const absl::Status beyond = map.Add(4, Eigen::Vector3d(3.9e5, 6.7e6 + reach_m, 12.0));
  EXPECT_EQ(beyond.code(), absl::StatusCode::kOutOfRange);
  EXPECT_THAT(std::string(beyond.message()), HasSubstr("from the map's first point"));
  EXPECT_THAT(std::string(beyond.message()), HasSubstr("feature_map.cell_size"));
  EXPECT_EQ(map.size(), 4u);
}

// Ids are found and duplicates rejected both while ids arrive in increasing order (no hash map is
// kept then) and after the first one out of order.
TEST(FeatureMap, IdsWorkInAndOutOfOrder) {
  FeatureMap map;
  for (uint64_t id : {2, 5, 9, 40}) ASSERT_TRUE(map.Add(id, Eigen::Vector3d(id, 0, 0)).ok());
  EXPECT_EQ(map.IndexOf(9), 2);
  EXPECT_EQ(map.IndexOf(6), -1);
  EXPECT_EQ(map.IndexOf(41), -1);
  EXPECT_EQ(map.Add(5, Eigen::Vector3d::Zero()).code(), absl::StatusCode::kAlreadyExists);
  EXPECT_EQ(map.Add(40, Eigen::Vector3d::Zero()).code(), absl::StatusCode::kAlreadyExists);
  EXPECT_EQ(map.size(), 4u);
  ASSERT_TRUE(map.Add(3, Eigen::Vector3d(3, 0, 0)).ok());  // out of order from here
  ASSERT_TRUE(map.Add(100, Eigen::Vector3d(100, 0, 0)).ok());
  EXPECT_EQ(map.Add(2, Eigen::Vector3d::Zero()).code(), absl::StatusCode::kAlreadyExists);
  EXPECT_EQ(map.Add(100, Eigen::Vector3d::Zero()).code(), absl::StatusCode::kAlreadyExists);
  for (uint64_t id : {2, 5, 9, 40, 3, 100}) {
    ASSERT_GE(map.IndexOf(id), 0) << id;
    EXPECT_EQ(map.id(map.IndexOf(id)), id);
    EXPECT_EQ(map.position(map.IndexOf(id)).x(), static_cast<double>(id));
  }
  EXPECT_EQ(map.IndexOf(4), -1);
  EXPECT_EQ(map.max_id(), 100u);
}

// Points scattered around the test circle (radius 10 m) and beyond.
FeatureMap ScatteredMap(int n, double cell_size, uint64_t seed) {
  FeatureMap map(cell_size);
  RandomStream random(seed, "test_map");
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p(random.Uniform(-18, 18), random.Uniform(-18, 18),
                            random.Uniform(-2, 4));
    VISIM_CHECK(map.Add(i, p).ok());
  }
  return map;
}

std::vector<uint32_t> SortedIndices(absl::Span<const VisiblePoint> points) {
  std::vector<uint32_t> out;
  for (const VisiblePoint& p : points) out.push_back(p.index);
  std::sort(out.begin(), out.end());
  return out;
}

// (index, u, v) sorted by index: compared with ==, so pixels must agree bit for bit.
std::vector<std::tuple<uint32_t, double, double>> SortedPixels(
    absl::Span<const VisiblePoint> points) {
  std::vector<std::tuple<uint32_t, double, double>> out;
  for (const VisiblePoint& p : points) out.emplace_back(p.index, p.uv.x(), p.uv.y());
  std::sort(out.begin(), out.end());
  return out;
}

// The indexed query finds exactly the points the brute-force scan finds, with bit-identical
// pixels, for a narrow lens (pyramid culling) and a 230-degree fisheye (slab-only fallback), over
// many poses and cell sizes; a count up to n agrees with it.
template <typename Camera>
void ExpectIndexedQueryEqualsBruteForce(bool expect_bounded) {
  Camera camera;
  CircleTestTrajectory trajectory;
  for (double cell_size : {0.5, 2.0, 5.0}) {
    const FeatureMap map = ScatteredMap(20000, cell_size, 11);
    VisibilityQuery query(&camera, VisibilityLimits{0.1, 7.0});
    EXPECT_EQ(query.bounded(), expect_bounded);
    size_t total = 0;
    for (int k = 0; k < 120; ++k) {
      Kinematics pose;
      ASSERT_TRUE(trajectory.Evaluate(k * 500000000LL, Derivatives::kPose, &pose));
      const Eigen::Matrix3d R_GC = pose.R_GI * ForwardCameraRotation();
      const Eigen::Vector3d p_GC = pose.p_GI;
      const auto found = SortedPixels(query.Find(map, R_GC, p_GC));
      const auto expected = SortedPixels(query.FindBruteForce(map, R_GC, p_GC));
      ASSERT_EQ(found, expected) << "cell " << cell_size << " pose " << k;
      total += found.size();
      for (size_t enough : {size_t{1}, found.size() / 2, found.size(), found.size() + 1}) {
        EXPECT_EQ(query.CountVisibleUpTo(map, R_GC, p_GC, enough), std::min(enough, found.size()));
      }
    }
    EXPECT_GT(total, 120u * 50u);  // the scene is not trivially empty
  }
}

// A cell's points live in blocks of 32: a cell filled past a block, then again after 70000
// points elsewhere, keeps every point, in order, and a query sees them all exactly as the
// brute-force scan does.
TEST(FeatureMap, CellsSpanBlocks) {
  FeatureMap map(2.0);
  RandomStream random(3, "blocks");
  const auto in_cell = [&](double x0) {
    return Eigen::Vector3d(x0 + random.Uniform(0.01, 1.99), random.Uniform(0.01, 1.99),
                           random.Uniform(0.01, 1.99));
  };
  std::vector<uint32_t> expected;
  uint64_t id = 0;
  for (int i = 0; i < 40; ++i, ++id) {
    ASSERT_TRUE(map.Add(id, in_cell(0.0)).ok());
    expected.push_back(static_cast<uint32_t>(id));
  }
  for (int i = 0; i < 70000; ++i, ++id) ASSERT_TRUE(map.Add(id, in_cell(2.0)).ok());
  for (int i = 0; i < 3; ++i, ++id) {
    ASSERT_TRUE(map.Add(id, in_cell(0.0)).ok());
    expected.push_back(static_cast<uint32_t>(id));
  }
  EXPECT_EQ(map.PointsInCell(Eigen::Vector3i(0, 0, 0)), expected);
  const FeatureMap::Cell* cell = map.FindCell(Eigen::Vector3i(0, 0, 0));
  ASSERT_NE(cell, nullptr);
  EXPECT_EQ(cell->size, 43u);
  EXPECT_EQ(cell->blocks.size(), 2u);  // 32, then 11
  EXPECT_EQ(map.PointsInCell(Eigen::Vector3i(1, 0, 0)).size(), 70000u);

  testing::TestPinhole camera;
  VisibilityQuery query(&camera, VisibilityLimits{0.1, 7.0});
  // From beside the cells, looking along +x across both.
  const Eigen::Matrix3d R_GC =
      (Eigen::Matrix3d() << 0, 0, 1, -1, 0, 0, 0, -1, 0).finished();  // camera z along world x
  const Eigen::Vector3d p_GC(-1.5, 1.0, 1.0);
  const auto found = SortedPixels(query.Find(map, R_GC, p_GC));
  EXPECT_EQ(found, SortedPixels(query.FindBruteForce(map, R_GC, p_GC)));
  size_t from_first_cell = 0;
  for (const auto& [index, u, v] : found) from_first_cell += index < 40 || index >= 70040;
  EXPECT_GT(from_first_cell, 20u);
}

TEST(VisibilityQuery, PinholeMatchesBruteForce) {
  ExpectIndexedQueryEqualsBruteForce<testing::TestPinhole>(true);
}

TEST(VisibilityQuery, WideFisheyeMatchesBruteForce) {
  ExpectIndexedQueryEqualsBruteForce<testing::TestFisheye>(false);
}

// A far depth limit makes a world box whose corners lie past the int range of cell
// coordinates: the query walks the map's cells instead, finds what brute force finds, and ends
// (5e9 m made it loop over wrapped coordinates for hours, 1e12 m made it find nothing).
TEST(VisibilityQuery, AFarDepthLimitFindsWhatBruteForceFinds) {
  testing::TestPinhole camera;
  CircleTestTrajectory trajectory;
  const FeatureMap map = ScatteredMap(20000, 5.0, 11);
  for (double far : {7.0, 1e4, 5e9, 1e12, 1e300}) {
    VisibilityQuery query(&camera, VisibilityLimits{0.1, far});
    size_t total = 0;
    for (int k = 0; k < 20; ++k) {
      Kinematics pose;
      ASSERT_TRUE(trajectory.Evaluate(k * 500000000LL, Derivatives::kPose, &pose));
      const Eigen::Matrix3d R_GC = pose.R_GI * ForwardCameraRotation();
      const auto found = SortedPixels(query.Find(map, R_GC, pose.p_GI));
      EXPECT_EQ(found, SortedPixels(query.FindBruteForce(map, R_GC, pose.p_GI))) << far;
      total += found.size();
    }
    EXPECT_GT(total, 0u) << far;
  }
}

// A query keeps the non-empty cells of its last world box between queries (consecutive frames
// mostly share it). What it returns must still be the map as it is now: after points are added,
// after another map is moved into the same object (same address, new contents), and when it
// alternates between two maps.
TEST(VisibilityQuery, SeesTheMapAsItIsNow) {
  testing::TestPinhole camera;
  CircleTestTrajectory trajectory;
  Kinematics pose;
  ASSERT_TRUE(trajectory.Evaluate(2000000000LL, Derivatives::kPose, &pose));
  const Eigen::Matrix3d R_GC = pose.R_GI * ForwardCameraRotation();
  const Eigen::Vector3d p_GC = pose.p_GI;
  VisibilityQuery query(&camera, VisibilityLimits{0.1, 7.0});
  auto expect_exact = [&](const FeatureMap& map, const char* when) -> size_t {
    const auto found = SortedPixels(query.Find(map, R_GC, p_GC));
    EXPECT_EQ(found, SortedPixels(query.FindBruteForce(map, R_GC, p_GC))) << when;
    return found.size();
  };
  // Points everywhere but near the camera (so the map has more cells than the query's box, and
  // the box is walked), a few in one cell ahead; then points in cells that were empty at the
  // first query.
  FeatureMap map(2.0);
  RandomStream random(3, "test_map");
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector3d p(random.Uniform(-18, 18), random.Uniform(-18, 18),
                            random.Uniform(-2, 4));
    if ((p - p_GC).norm() > 9.0) {
      ASSERT_TRUE(map.Add(i, p).ok());
    }
  }
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(map.Add(10000 + i, p_GC + R_GC * Eigen::Vector3d(0.005 * i, 0.0, 3.0)).ok());
  }
  EXPECT_EQ(expect_exact(map, "first query"), 20u);
  for (int i = 0; i < 100; ++i) {
    ASSERT_TRUE(map.Add(20000 + i, p_GC + R_GC * Eigen::Vector3d(0.04 * i - 2.0, 0.3, 5.5)).ok());
  }
  EXPECT_EQ(expect_exact(map, "after adding points"), 120u);
  map = ScatteredMap(5000, 5.0, 4);
  const size_t moved_in = expect_exact(map, "after moving another map in");
  FeatureMap moved_out = std::move(map);
  EXPECT_EQ(expect_exact(moved_out, "the moved map"), moved_in);
  EXPECT_EQ(expect_exact(map, "the emptied source"), 0u);
  map = ScatteredMap(5000, 5.0, 4);
  const FeatureMap other = ScatteredMap(3000, 5.0, 5);
  for (int k = 0; k < 3; ++k) {
    expect_exact(other, "other map");
    expect_exact(map, "first map again");
  }
}

// The depth limits are exact, whatever the float first pass rounds: points at exactly the nearest
// and farthest depth are seen, points one ulp beyond are not, for cells of every size and far from
// the origin (where a float coordinate alone would be off by millimetres).
TEST(VisibilityQuery, DepthLimitsAreExact) {
  testing::TestPinhole camera;
  const Eigen::Vector3d p_GC(4096.0, -2048.0, 0.0);  // so that p_G - p_GC is exact
  for (double cell_size : {0.5, 3.0, 10.0}) {
    FeatureMap map(cell_size);
    uint64_t id = 0;
    for (double z : {0.1, 7.0}) {
      for (double dz : {0.0, -1.0, 1.0}) {  // 0: on the limit; -1 / 1: one ulp nearer / farther
        const double depth = dz == 0.0 ? z : std::nextafter(z, z + dz);
        ASSERT_TRUE(map.Add(id++, p_GC + Eigen::Vector3d(0.0, 0.0, depth)).ok());
      }
    }
    VisibilityQuery query(&camera, VisibilityLimits{0.1, 7.0});
    // Camera axes aligned with G, so p_C = p_G - p_GC with no rounding at all.
    const std::vector<uint32_t> found =
        SortedIndices(query.Find(map, Eigen::Matrix3d::Identity(), p_GC));
    // Ids 0, 1, 2: z = 0.1, just nearer, just farther; 3, 4, 5: z = 7, just nearer, just farther.
    EXPECT_EQ(found, (std::vector<uint32_t>{0, 2, 3, 4})) << "cell " << cell_size;
  }
}

// Every result obeys the visibility rule, and carries its pixel.
TEST(VisibilityQuery, ResultsObeyTheVisibilityRule) {
  testing::TestPinhole camera;
  const FeatureMap map = ScatteredMap(20000, 2.0, 5);
  VisibilityQuery query(&camera, VisibilityLimits{0.1, 7.0});
  const Eigen::Matrix3d R_GC = ForwardCameraRotation();
  const Eigen::Vector3d p_GC(10, 0, 1);
  const auto visible = query.Find(map, R_GC, p_GC);
  ASSERT_FALSE(visible.empty());
  for (const VisiblePoint& v : visible) {
    const Eigen::Vector3d p_C = R_GC.transpose() * (map.position(v.index) - p_GC);
    EXPECT_GE(p_C.z(), 0.1);
    EXPECT_LE(p_C.z(), 7.0);
    EXPECT_NEAR(v.uv.x(), 400 * p_C.x() / p_C.z() + 320, 1e-9);
    EXPECT_GE(v.uv.x(), 0);
    EXPECT_LE(v.uv.x(), 640);
    EXPECT_GE(v.uv.y(), 0);
    EXPECT_LE(v.uv.y(), 480);
  }
}

// FindInto gives Find's points in the front of a buffer that keeps its size as a capacity: a
// query with fewer points into a buffer that held more returns its own count, not the buffer's.
TEST(VisibilityQuery, FindIntoReturnsFindsPointsInFrontOfAReusedBuffer) {
  testing::TestPinhole camera;
  const FeatureMap map = ScatteredMap(20000, 2.0, 5);
  VisibilityQuery query(&camera, VisibilityLimits{0.1, 7.0});
  VisibilityQuery reference(&camera, VisibilityLimits{0.1, 7.0});
  const Eigen::Matrix3d R_GC = ForwardCameraRotation();
  std::vector<VisiblePoint> buffer;
  size_t largest = 0;
  for (const double x : {10.0, 1000.0, 10.0, 30.0}) {  // many points, none, many, some
    const Eigen::Vector3d p_GC(x, 0, 1);
    const size_t n = query.FindInto(map, R_GC, p_GC, &buffer);
    const auto expected = reference.Find(map, R_GC, p_GC);
    ASSERT_EQ(n, expected.size()) << x;
    ASSERT_GE(buffer.size(), std::max(n, largest)) << x;  // never shrunk
    largest = std::max(largest, buffer.size());
    for (size_t i = 0; i < n; ++i) {
      ASSERT_EQ(buffer[i].index, expected[i].index) << x << " " << i;
      ASSERT_EQ(buffer[i].uv, expected[i].uv) << x << " " << i;
    }
  }
  EXPECT_GT(largest, 0u);
}

// The point of the index: on a long map, a query looks at the points near the camera only.
TEST(VisibilityQuery, TouchesOnlyPointsNearTheFrustum) {
  testing::TestPinhole camera;
  FeatureMap map(2.0);
  RandomStream random(3, "corridor");
  for (int i = 0; i < 200000; ++i) {  // a 2 km corridor along x
    ASSERT_TRUE(map.Add(i, Eigen::Vector3d(random.Uniform(0, 2000), random.Uniform(-5, 5),
                                           random.Uniform(-3, 3)))
                    .ok());
  }
  VisibilityQuery query(&camera, VisibilityLimits{0.1, 7.0});
  Eigen::Matrix3d R_GC;  // looking along +x
  R_GC.col(0) = -Eigen::Vector3d::UnitY();
  R_GC.col(1) = -Eigen::Vector3d::UnitZ();
  R_GC.col(2) = Eigen::Vector3d::UnitX();
  const auto visible = query.Find(map, R_GC, Eigen::Vector3d(1000, 0, 0));
  EXPECT_GT(visible.size(), 100u);
  // Candidates tested are within a small factor of the visible points, and far below the map.
  EXPECT_LT(query.last_candidates(), 3 * visible.size());
  EXPECT_LT(query.last_candidates(), map.size() / 100);
}

TEST(VisibilityQuery, EmptyMapGivesNothing) {
  testing::TestPinhole camera;
  FeatureMap map;
  VisibilityQuery query(&camera, VisibilityLimits{});
  EXPECT_TRUE(query.Find(map, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()).empty());
}

}  // namespace
}  // namespace visim
