// The analytic Jacobian of a cumulative SE(3) spline segment against central differences, in the
// small-angle series branch (increments of 1e-9 rad), at ordinary angles, and near pi.

#include "trajectory/se3_segment_jacobian.h"

#include <random>

#include "gtest/gtest.h"

namespace visim {
namespace {

// Control points whose neighbours differ by a rotation of `angle` about a random axis and a
// random translation of 0.5 m.
void MakeControl(double angle, std::mt19937_64& rng, SE3d c[4]) {
  std::normal_distribution<double> n(0.0, 1.0);
  c[0] = ExpSE3((Vector6d() << n(rng), n(rng), n(rng), n(rng), n(rng), n(rng)).finished());
  for (int k = 1; k < 4; ++k) {
    const Eigen::Vector3d axis = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    Vector6d xi;
    xi << angle * axis, 0.5 * Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    c[k] = c[k - 1] * ExpSE3(xi);
  }
}

SegmentJacobian NumericJacobian(const SE3d c_in[4], double u, double h) {
  SegmentJacobian E;
  const SE3d T = SegmentPoseWithJacobian(c_in, u, nullptr);
  for (int col = 0; col < 24; ++col) {
    SE3d plus[4] = {c_in[0], c_in[1], c_in[2], c_in[3]};
    SE3d minus[4] = {c_in[0], c_in[1], c_in[2], c_in[3]};
    plus[col / 6] = plus[col / 6] * ExpSE3(h * Vector6d::Unit(col % 6));
    minus[col / 6] = minus[col / 6] * ExpSE3(-h * Vector6d::Unit(col % 6));
    E.col(col) = (LogSE3(T.inverse() * SegmentPoseWithJacobian(plus, u, nullptr)) -
                  LogSE3(T.inverse() * SegmentPoseWithJacobian(minus, u, nullptr))) /
                 (2.0 * h);
  }
  return E;
}

void ExpectJacobianMatches(double angle, double tolerance) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    SE3d c[4];
    MakeControl(angle, rng, c);
    for (double u : {0.0, 0.3, 0.5, 1.0}) {
      SegmentJacobian E;
      const SE3d T = SegmentPoseWithJacobian(c, u, &E);
      const SE3d T_plain = SegmentPoseWithJacobian(c, u, nullptr);
      EXPECT_LT((T.matrix() - T_plain.matrix()).norm(), 1e-15);
      const SegmentJacobian numeric = NumericJacobian(c, u, 1e-6);
      EXPECT_LT((E - numeric).cwiseAbs().maxCoeff(), tolerance)
          << "angle " << angle << " u " << u << "\nanalytic\n"
          << E << "\nnumeric\n"
          << numeric;
    }
  }
}

TEST(Se3SegmentJacobianTest, MatchesCentralDifferencesInTheSmallAngleBranch) {
  ExpectJacobianMatches(1e-9, 1e-7);
}

TEST(Se3SegmentJacobianTest, MatchesCentralDifferencesAtOrdinaryAngles) {
  ExpectJacobianMatches(0.3, 1e-7);
}

TEST(Se3SegmentJacobianTest, MatchesCentralDifferencesNearPi) {
  ExpectJacobianMatches(0.97 * M_PI, 1e-6);
}

// The weights are the cumulative cubic basis: 1, 1/6 ... at u = 0 is (5/6, 1/6, 0); at u = 1,
// (1, 5/6, 1/6).
TEST(Se3SegmentJacobianTest, CumulativeWeightsAtTheSegmentEnds) {
  EXPECT_TRUE(CumulativeCubicWeights(0.0).isApprox(Eigen::Vector3d(5.0 / 6, 1.0 / 6, 0.0)));
  EXPECT_TRUE(CumulativeCubicWeights(1.0).isApprox(Eigen::Vector3d(1.0, 5.0 / 6, 1.0 / 6)));
}

}  // namespace
}  // namespace visim
