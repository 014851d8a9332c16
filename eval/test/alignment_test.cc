#include "eval/alignment.h"

#include <cmath>
#include <vector>

#include "eval/test/synthetic.h"
#include "gtest/gtest.h"

namespace visim::eval {
namespace {

using testing::Gaussian;
using testing::MakeHelix;
using testing::RotationFromVector;

std::vector<Eigen::Vector3d> Positions(const std::vector<StampedPose>& poses) {
  std::vector<Eigen::Vector3d> out;
  for (const StampedPose& p : poses) out.push_back(p.p_GI);
  return out;
}

// est = T^-1(gt) for a known T, so aligning est to gt must return T.
std::vector<Eigen::Vector3d> InverseTransform(const std::vector<Eigen::Vector3d>& gt,
                                              const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                                              double s) {
  std::vector<Eigen::Vector3d> est;
  for (const Eigen::Vector3d& p : gt) est.push_back(R.transpose() * (p - t) / s);
  return est;
}

double Cost(const std::vector<Eigen::Vector3d>& est, const std::vector<Eigen::Vector3d>& gt,
            const SimilarityTransform& T) {
  double cost = 0.0;
  for (size_t i = 0; i < est.size(); ++i) cost += (gt[i] - T * est[i]).squaredNorm();
  return cost;
}

struct Case {
  AlignmentMethod method;
  Eigen::Vector3d rotation_vector;
  double scale;
};

TEST(AlignmentTest, RecoversAKnownTransformExactly) {
  const std::vector<Eigen::Vector3d> gt = Positions(MakeHelix(300, 50'000'000));
  const Eigen::Vector3d t(12.0, -7.5, 3.25);
  const Case cases[] = {
      {AlignmentMethod::kSE3, Eigen::Vector3d(0.4, -1.1, 2.0), 1.0},
      // Near pi: the SVD path has no small-angle or near-pi branch to get wrong.
      {AlignmentMethod::kSE3, Eigen::Vector3d(0.0, 3.14159, 0.0), 1.0},
      {AlignmentMethod::kPositionYaw, Eigen::Vector3d(0.0, 0.0, -2.7), 1.0},
      {AlignmentMethod::kSim3, Eigen::Vector3d(-0.3, 0.2, 1.3), 2.75},
      {AlignmentMethod::kSim3, Eigen::Vector3d(1.0, 1.0, 1.0), 0.125},
  };
  for (const Case& c : cases) {
    const Eigen::Matrix3d R = RotationFromVector(c.rotation_vector);
    const auto est = InverseTransform(gt, R, t, c.scale);
    const auto T = AlignPositions(est, gt, c.method);
    ASSERT_TRUE(T.ok()) << T.status();
    EXPECT_LT((T->R - R).norm(), 1e-9) << AlignmentMethodName(c.method);
    EXPECT_LT((T->t - t).norm(), 1e-9) << AlignmentMethodName(c.method);
    EXPECT_NEAR(T->s, c.scale, 1e-9) << AlignmentMethodName(c.method);
    EXPECT_NEAR(T->R.determinant(), 1.0, 1e-12);
  }
}

TEST(AlignmentTest, PlanarPointsStillGiveAProperRotation) {
  // All points in a plane: the cross-covariance has rank 2 and U V^T may be a reflection; the
  // determinant correction must still return the true rotation.
  std::vector<Eigen::Vector3d> gt;
  for (int i = 0; i < 50; ++i) {
    gt.emplace_back(3.0 * std::cos(0.2 * i), 2.0 * std::sin(0.2 * i) + 0.1 * i, 0.0);
  }
  const Eigen::Matrix3d R = RotationFromVector(Eigen::Vector3d(0.7, -0.4, 1.9));
  const Eigen::Vector3d t(1.0, 2.0, 3.0);
  const auto T = AlignPositions(InverseTransform(gt, R, t, 1.0), gt, AlignmentMethod::kSE3);
  ASSERT_TRUE(T.ok()) << T.status();
  EXPECT_LT((T->R - R).norm(), 1e-9);
  EXPECT_LT((T->t - t).norm(), 1e-9);
}

TEST(AlignmentTest, NoisyAlignmentIsALeastSquaresMinimum) {
  // With noise there is no exact answer; the result must beat every small perturbation of it
  // in each degree of freedom the method allows.
  const std::vector<Eigen::Vector3d> gt = Positions(MakeHelix(200, 50'000'000));
  Gaussian noise(7);
  for (AlignmentMethod method :
       {AlignmentMethod::kSE3, AlignmentMethod::kPositionYaw, AlignmentMethod::kSim3}) {
    const Eigen::Matrix3d R = method == AlignmentMethod::kPositionYaw
                                  ? RotationFromVector(Eigen::Vector3d(0, 0, 1.2))
                                  : RotationFromVector(Eigen::Vector3d(0.3, 0.5, -0.8));
    std::vector<Eigen::Vector3d> est = InverseTransform(
        gt, R, Eigen::Vector3d(1, 2, 3), method == AlignmentMethod::kSim3 ? 1.7 : 1.0);
    for (Eigen::Vector3d& p : est) p += 0.05 * noise.Next3();
    const auto T = AlignPositions(est, gt, method);
    ASSERT_TRUE(T.ok()) << T.status();
    const double best = Cost(est, gt, *T);
    const double h = 1e-4;
    for (int k = 0; k < 3; ++k) {
      for (double sign : {-1.0, 1.0}) {
        SimilarityTransform moved = *T;
        moved.t(k) += sign * h;
        EXPECT_GT(Cost(est, gt, moved), best);
        if (method == AlignmentMethod::kPositionYaw && k != 2) continue;
        moved = *T;
        moved.R = RotationFromVector(sign * h * Eigen::Vector3d::Unit(k)) * T->R;
        // Rotating about the centroid would keep t optimal; a plain rotation moves it, so
        // re-centre the translation to test the rotation alone.
        SimilarityTransform recentred = moved;
        Eigen::Vector3d mean_est = Eigen::Vector3d::Zero(), mean_gt = Eigen::Vector3d::Zero();
        for (size_t i = 0; i < est.size(); ++i) {
          mean_est += est[i] / est.size();
          mean_gt += gt[i] / gt.size();
        }
        recentred.t = mean_gt - recentred.s * (recentred.R * mean_est);
        EXPECT_GT(Cost(est, gt, recentred), best) << AlignmentMethodName(method) << " axis " << k;
      }
    }
    if (method == AlignmentMethod::kSim3) {
      for (double factor : {1.0 - 1e-5, 1.0 + 1e-5}) {
        SimilarityTransform moved = *T;
        moved.s *= factor;
        Eigen::Vector3d mean_est = Eigen::Vector3d::Zero(), mean_gt = Eigen::Vector3d::Zero();
        for (size_t i = 0; i < est.size(); ++i) {
          mean_est += est[i] / est.size();
          mean_gt += gt[i] / gt.size();
        }
        moved.t = mean_gt - moved.s * (moved.R * mean_est);
        EXPECT_GT(Cost(est, gt, moved), best);
      }
    }
  }
}

TEST(AlignmentTest, NoneIsTheIdentity) {
  const std::vector<Eigen::Vector3d> gt = Positions(MakeHelix(10, 50'000'000));
  const auto T = AlignPositions(
      InverseTransform(gt, RotationFromVector({0, 0, 1}), Eigen::Vector3d(1, 0, 0), 1.0), gt,
      AlignmentMethod::kNone);
  ASSERT_TRUE(T.ok());
  EXPECT_EQ(T->R, Eigen::Matrix3d::Identity());
  EXPECT_EQ(T->t, Eigen::Vector3d::Zero());
  EXPECT_EQ(T->s, 1.0);
}

TEST(AlignmentTest, DegenerateInputsAreErrors) {
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i < 20; ++i) line.emplace_back(i, 2.0 * i, -i);
  EXPECT_EQ(AlignPositions(line, line, AlignmentMethod::kSE3).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(AlignPositions(line, line, AlignmentMethod::kSim3).status().code(),
            absl::StatusCode::kInvalidArgument);
  std::vector<Eigen::Vector3d> vertical;
  for (int i = 0; i < 20; ++i) vertical.emplace_back(1.0, 2.0, i);
  EXPECT_EQ(AlignPositions(vertical, vertical, AlignmentMethod::kPositionYaw).status().code(),
            absl::StatusCode::kInvalidArgument);
  const std::vector<Eigen::Vector3d> two = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0)};
  EXPECT_EQ(AlignPositions(two, two, AlignmentMethod::kSE3).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(AlignPositions(two, line, AlignmentMethod::kSE3).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_FALSE(ParseAlignmentMethod("se2").ok());
  EXPECT_EQ(*ParseAlignmentMethod("posyaw"), AlignmentMethod::kPositionYaw);
}

// The RMS spreads along and across the main direction: 0 across a line, the axes' extents for a
// box of points, equal for a ring.
TEST(AlignmentTest, SpreadOfIsTheRmsExtentAlongAndAcross) {
  std::vector<Eigen::Vector3d> line, box, ring;
  for (int i = 0; i < 20; ++i) line.emplace_back(i, 2.0 * i, -i);
  EXPECT_NEAR(SpreadOf(line).across_m, 0.0, 1e-7);
  // +-10 along x, +-0.1 along y.
  for (int i = 0; i < 400; ++i) box.emplace_back(i % 2 ? 10.0 : -10.0, (i / 2) % 2 ? 0.1 : -0.1, 0);
  EXPECT_NEAR(SpreadOf(box).along_m, 10.0, 1e-12);
  EXPECT_NEAR(SpreadOf(box).across_m, 0.1, 1e-12);
  for (int i = 0; i < 360; ++i) {
    ring.emplace_back(std::cos(i * M_PI / 180), std::sin(i * M_PI / 180), 0.0);
  }
  EXPECT_NEAR(SpreadOf(ring).along_m, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(SpreadOf(ring).across_m, std::sqrt(0.5), 1e-12);
  EXPECT_EQ(SpreadOf({}).along_m, 0.0);
}

}  // namespace
}  // namespace visim::eval
