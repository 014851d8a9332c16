#include "eval/association.h"

#include <vector>

#include "gtest/gtest.h"

namespace visim::eval {
namespace {

constexpr TimeNs kMs = 1000 * 1000;

std::vector<std::pair<size_t, size_t>> AsPairs(const std::vector<StampPair>& pairs) {
  std::vector<std::pair<size_t, size_t>> out;
  for (const StampPair& p : pairs) out.emplace_back(p.est_index, p.gt_index);
  return out;
}

TEST(AssociationTest, TakesTheNearestStampWithinTheWindow) {
  const std::vector<TimeNs> gt = {0, 10 * kMs, 20 * kMs, 30 * kMs, 40 * kMs};
  // 4 ms after gt[0]; 6 ms after gt[1] (nearer gt[2], 4 ms); exactly on gt[3]; 25 ms after the
  // last ground truth (outside a 5 ms window).
  const std::vector<TimeNs> est = {4 * kMs, 16 * kMs, 30 * kMs, 65 * kMs};
  const auto pairs = AsPairs(AssociateByTime(est, gt, 5 * kMs));
  const std::vector<std::pair<size_t, size_t>> expected = {{0, 0}, {1, 2}, {2, 3}};
  EXPECT_EQ(pairs, expected);
}

TEST(AssociationTest, WindowIsInclusive) {
  const std::vector<TimeNs> gt = {0, 100 * kMs};
  const std::vector<TimeNs> est = {20 * kMs, 79 * kMs};
  // 20 ms from gt[0] is inside a 20 ms window; 21 ms from gt[1] is outside.
  const auto pairs = AsPairs(AssociateByTime(est, gt, 20 * kMs));
  const std::vector<std::pair<size_t, size_t>> expected = {{0, 0}};
  EXPECT_EQ(pairs, expected);
}

TEST(AssociationTest, AGroundTruthStampServesOnlyTheClosestEstimate) {
  const std::vector<TimeNs> gt = {0, 100 * kMs};
  // Three estimates all nearest gt[0]; the one 1 ms away wins.
  const std::vector<TimeNs> est = {-3 * kMs, 1 * kMs, 4 * kMs, 99 * kMs};
  const auto pairs = AsPairs(AssociateByTime(est, gt, 10 * kMs));
  const std::vector<std::pair<size_t, size_t>> expected = {{1, 0}, {3, 1}};
  EXPECT_EQ(pairs, expected);
}

TEST(AssociationTest, ExactStampsAtEpochTimesMatchOneToOne) {
  // 1.4e9 s epoch stamps at 200 Hz: integer nanoseconds keep them exact.
  std::vector<TimeNs> gt, est;
  for (int i = 0; i < 1000; ++i) gt.push_back(1'400'000'000'000'000'000 + i * 5 * kMs);
  for (int i = 0; i < 1000; i += 10) est.push_back(gt[i]);
  const std::vector<StampPair> pairs = AssociateByTime(est, gt, 0);
  ASSERT_EQ(pairs.size(), est.size());
  for (size_t k = 0; k < pairs.size(); ++k) {
    EXPECT_EQ(pairs[k].est_index, k);
    EXPECT_EQ(pairs[k].gt_index, 10 * k);
  }
}

TEST(AssociationTest, EmptyInputsGiveNoPairs) {
  EXPECT_TRUE(AssociateByTime({}, std::vector<TimeNs>{1, 2}, kMs).empty());
  EXPECT_TRUE(AssociateByTime(std::vector<TimeNs>{1, 2}, {}, kMs).empty());
}

}  // namespace
}  // namespace visim::eval
