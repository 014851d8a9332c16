#include "trajectory/lie.h"

#include <cmath>
#include <random>

#include "gtest/gtest.h"

namespace visim {
namespace {

Eigen::Vector3d RandomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector3d v(n(rng), n(rng), n(rng));
  return v.normalized();
}

// The same rotation vector up to the pi ambiguity (w and -w at exactly pi).
double RotationVectorDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::min((a - b).norm(), (a + b).norm() + (std::abs(a.norm() - M_PI) < 1e-15 ? 0 : 1e9));
}

// Round trip Log(Exp(w)) = w to 1e-12 relative, for tiny angles where the series branches apply.
TEST(LieTest, ExpLogRoundTripSmallAngles) {
  std::mt19937_64 rng(1);
  for (double angle = 1e-12; angle <= 1e-3; angle *= 1.7) {
    const Eigen::Vector3d w = angle * RandomUnit(rng);
    const Eigen::Vector3d back = LogSO3(ExpSO3(w));
    EXPECT_LE((back - w).norm(), 1e-12 * angle) << "angle " << angle;
    const Eigen::Vector3d back_q = LogQuaternion(ExpQuaternion(w));
    EXPECT_LE((back_q - w).norm(), 1e-12 * angle) << "angle " << angle;
  }
}

// Round trip near pi (angle pi - [0, 1e-2]); atan2-based log keeps it exact.
TEST(LieTest, ExpLogRoundTripNearPi) {
  std::mt19937_64 rng(2);
  for (double delta : {0.0, 1e-15, 1e-12, 1e-9, 1e-7, 1e-5, 1e-3, 3e-3, 1e-2}) {
    for (int k = 0; k < 20; ++k) {
      const Eigen::Vector3d w = (M_PI - delta) * RandomUnit(rng);
      const Eigen::Vector3d back = LogSO3(ExpSO3(w));
      ASSERT_TRUE(back.allFinite());
      EXPECT_LE(RotationVectorDistance(back, w), 1e-12 * M_PI) << "delta " << delta;
      const Eigen::Vector3d back_q = LogQuaternion(ExpQuaternion(w));
      EXPECT_LE(RotationVectorDistance(back_q, w), 1e-12 * M_PI) << "delta " << delta;
    }
  }
}

TEST(LieTest, ExactZeroAndPiGiveNoNaN) {
  EXPECT_TRUE(ExpSO3(Eigen::Vector3d::Zero()).isIdentity(0.0));
  EXPECT_EQ(LogSO3(Eigen::Matrix3d::Identity()), Eigen::Vector3d::Zero());
  EXPECT_EQ(LogQuaternion(Eigen::Quaterniond::Identity()), Eigen::Vector3d::Zero());
  EXPECT_TRUE(LeftJacobianSO3(Eigen::Vector3d::Zero()).isIdentity(0.0));
  EXPECT_TRUE(LeftJacobianInverseSO3(Eigen::Vector3d::Zero()).isIdentity(0.0));
  EXPECT_TRUE(LeftJacobianSE3(Vector6d::Zero()).isIdentity(0.0));
  EXPECT_TRUE(LogSE3(SE3d()).isZero(0.0));
  // A rotation of exactly pi about z, as a matrix and as a quaternion.
  Eigen::Matrix3d Rpi = Eigen::Vector3d(-1, -1, 1).asDiagonal();
  const Eigen::Vector3d w = LogSO3(Rpi);
  ASSERT_TRUE(w.allFinite());
  EXPECT_NEAR(std::abs(w.z()), M_PI, 1e-15);
  const Eigen::Quaterniond qpi(0.0, 0.0, 0.0, 1.0);
  EXPECT_NEAR(LogQuaternion(qpi).norm(), M_PI, 1e-15);
  const Eigen::Vector3d wpi(0, 0, M_PI);
  EXPECT_TRUE(LeftJacobianInverseSO3(wpi).allFinite());
  EXPECT_TRUE(LogSE3(SE3d(Rpi, Eigen::Vector3d(1, 2, 3))).allFinite());
}

TEST(LieTest, QuaternionSignDoesNotMatter) {
  std::mt19937_64 rng(3);
  for (double angle : {0.0, 1e-9, 0.3, 2.0, M_PI - 1e-6}) {
    const Eigen::Quaterniond q = ExpQuaternion(angle * RandomUnit(rng));
    const Eigen::Quaterniond minus_q(-q.w(), -q.x(), -q.y(), -q.z());
    EXPECT_LE((LogQuaternion(q) - LogQuaternion(minus_q)).norm(), 1e-15);
  }
}

TEST(LieTest, QuaternionAndMatrixExpAgree) {
  std::mt19937_64 rng(4);
  for (double angle : {1e-10, 1e-4, 0.05, 1.0, 3.0}) {
    const Eigen::Vector3d w = angle * RandomUnit(rng);
    EXPECT_LE((ExpQuaternion(w).toRotationMatrix() - ExpSO3(w)).norm(), 1e-15);
  }
}

// Exp(w + d) = Exp(Jl d) Exp(w) = Exp(w) Exp(Jr d) to first order: central differences.
TEST(LieTest, SO3JacobiansMatchFiniteDifferences) {
  std::mt19937_64 rng(5);
  const double eps = 1e-6;
  // Angles straddle every series threshold of the coefficients (1e-4, 0.05, 0.2).
  for (double angle : {0.0, 1e-7, 1e-4 * (1 - 1e-9), 1e-4 * (1 + 1e-9), 0.05 * (1 - 1e-9),
                       0.05 * (1 + 1e-9), 0.2, 1.0, 2.5, M_PI - 1e-3}) {
    const Eigen::Vector3d w = angle * RandomUnit(rng);
    Eigen::Matrix3d Jl_fd, Jr_fd;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d d = eps * Eigen::Vector3d::Unit(k);
      const Eigen::Matrix3d Rp = ExpSO3(w + d), Rm = ExpSO3(w - d), R = ExpSO3(w);
      Jl_fd.col(k) = (LogSO3(Rp * R.transpose()) - LogSO3(Rm * R.transpose())) / (2 * eps);
      Jr_fd.col(k) = (LogSO3(R.transpose() * Rp) - LogSO3(R.transpose() * Rm)) / (2 * eps);
    }
    EXPECT_LE((LeftJacobianSO3(w) - Jl_fd).norm(), 1e-8) << "angle " << angle;
    EXPECT_LE((RightJacobianSO3(w) - Jr_fd).norm(), 1e-8) << "angle " << angle;
    EXPECT_LE((LeftJacobianSO3(w) * LeftJacobianInverseSO3(w) - Eigen::Matrix3d::Identity()).norm(),
              1e-13)
        << "angle " << angle;
    EXPECT_LE(
        (RightJacobianSO3(w) * RightJacobianInverseSO3(w) - Eigen::Matrix3d::Identity()).norm(),
        1e-13)
        << "angle " << angle;
  }
}

// The closed forms and their series agree at each branch edge: points 1e-15 apart on either side
// differ by no more than rounding (a jump from a wrong series would be far larger).
TEST(LieTest, SeriesBranchesAreContinuous) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1, -2, 0.5).normalized();
  for (double edge : {1e-8, 1e-4, 0.05, 0.2}) {
    const Eigen::Vector3d lo = edge * (1 - 1e-15) * axis, hi = edge * (1 + 1e-15) * axis;
    EXPECT_LE((ExpSO3(lo) - ExpSO3(hi)).norm(), 1e-14) << edge;
    EXPECT_LE((LeftJacobianSO3(lo) - LeftJacobianSO3(hi)).norm(), 1e-14) << edge;
    EXPECT_LE((LeftJacobianInverseSO3(lo) - LeftJacobianInverseSO3(hi)).norm(), 1e-14) << edge;
    Vector6d xlo, xhi;
    xlo << lo, 1.0, -2.0, 3.0;
    xhi << hi, 1.0, -2.0, 3.0;
    EXPECT_LE((LeftJacobianSE3(xlo) - LeftJacobianSE3(xhi)).norm(), 1e-13) << edge;
  }
}

Vector6d RandomTwist(std::mt19937_64& rng, double angle, double translation) {
  Vector6d xi;
  xi << angle * RandomUnit(rng), translation * RandomUnit(rng);
  return xi;
}

TEST(LieTest, SE3ExpLogRoundTrip) {
  std::mt19937_64 rng(6);
  for (double angle : {0.0, 1e-12, 1e-6, 0.01, 0.5, 2.0, M_PI - 1e-4}) {
    const Vector6d xi = RandomTwist(rng, angle, 2.0);
    EXPECT_LE((LogSE3(ExpSE3(xi)) - xi).norm(), 1e-12 * xi.norm()) << angle;
  }
}

TEST(LieTest, SE3JacobiansMatchFiniteDifferences) {
  std::mt19937_64 rng(7);
  const double eps = 1e-6;
  for (double angle :
       {0.0, 1e-5, 0.05 * (1 + 1e-9), 0.2 * (1 - 1e-9), 0.2 * (1 + 1e-9), 1.0, 2.8}) {
    const Vector6d xi = RandomTwist(rng, angle, 1.5);
    const SE3d T = ExpSE3(xi);
    Matrix6d Jl_fd, Jr_fd;
    for (int k = 0; k < 6; ++k) {
      const Vector6d d = eps * Vector6d::Unit(k);
      const SE3d Tp = ExpSE3(xi + d), Tm = ExpSE3(xi - d);
      Jl_fd.col(k) = (LogSE3(Tp * T.inverse()) - LogSE3(Tm * T.inverse())) / (2 * eps);
      Jr_fd.col(k) = (LogSE3(T.inverse() * Tp) - LogSE3(T.inverse() * Tm)) / (2 * eps);
    }
    EXPECT_LE((LeftJacobianSE3(xi) - Jl_fd).norm(), 1e-8) << "angle " << angle;
    EXPECT_LE((RightJacobianSE3(xi) - Jr_fd).norm(), 1e-8) << "angle " << angle;
    EXPECT_LE((LeftJacobianSE3(xi) * LeftJacobianInverseSE3(xi) - Matrix6d::Identity()).norm(),
              1e-12);
    EXPECT_LE((RightJacobianSE3(xi) * RightJacobianInverseSE3(xi) - Matrix6d::Identity()).norm(),
              1e-12);
  }
}

TEST(LieTest, AdjointConjugatesTwists) {
  std::mt19937_64 rng(8);
  const SE3d T = ExpSE3(RandomTwist(rng, 1.2, 3.0));
  const Vector6d xi = RandomTwist(rng, 0.7, 0.4);
  const SE3d lhs = T * ExpSE3(xi) * T.inverse();
  const SE3d rhs = ExpSE3(AdjointSE3(T) * xi);
  EXPECT_LE((lhs.matrix() - rhs.matrix()).norm(), 1e-14 * 10);
  EXPECT_LE((AdjointTimes(T, xi) - AdjointSE3(T) * xi).norm(), 1e-14 * 10);
  EXPECT_LE((AdjointInverseTimes(T, xi) - AdjointSE3(T.inverse()) * xi).norm(), 1e-14 * 10);
  // ad_a b is the matrix commutator.
  const Vector6d eta = RandomTwist(rng, 0.3, 0.9);
  const Eigen::Matrix4d commutator = HatSE3(xi) * HatSE3(eta) - HatSE3(eta) * HatSE3(xi);
  EXPECT_LE((LieBracket(xi, eta) - VeeSE3(commutator)).norm(), 1e-15 * 10);
  EXPECT_LE((SmallAdjointSE3(xi) * eta - LieBracket(xi, eta)).norm(), 1e-15 * 10);
  EXPECT_EQ(VeeSE3(HatSE3(xi)), xi);
  EXPECT_EQ(Vee(Hat(xi.head<3>())), Eigen::Vector3d(xi.head<3>()));
}

}  // namespace
}  // namespace visim
