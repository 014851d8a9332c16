#include "trajectory/se3_segment_jacobian.h"

namespace visim {

Eigen::Vector3d CumulativeCubicWeights(double u) {
  const double u2 = u * u, u3 = u2 * u;
  return Eigen::Vector3d((5.0 + 3.0 * u - 3.0 * u2 + u3) / 6.0,
                         (1.0 + 3.0 * u + 3.0 * u2 - 2.0 * u3) / 6.0, u3 / 6.0);
}

SE3d SegmentPoseWithJacobian(const SE3d* c, double u, SegmentJacobian* E) {
  const Eigen::Vector3d b = CumulativeCubicWeights(u);
  Vector6d W[3];
  SE3d A[3];
  for (int k = 0; k < 3; ++k) {
    W[k] = LogSE3(c[k].inverse() * c[k + 1]);
    A[k] = ExpSE3(b[k] * W[k]);
  }
  const SE3d T = c[0] * A[0] * A[1] * A[2];
  if (E == nullptr) return T;
  // P[k] = A_k ... A_3 in the header's 1-based names: P[0] = A1 A2 A3, P[3] = I.
  SE3d P[4];
  P[3] = SE3d();
  for (int k = 2; k >= 0; --k) P[k] = A[k] * P[k + 1];
  Matrix6d G[3];
  for (int k = 0; k < 3; ++k) {
    G[k] = AdjointSE3(P[k + 1].inverse()) * RightJacobianSE3(b[k] * W[k]) * b[k];
  }
  E->setZero();
  E->block<6, 6>(0, 0) = AdjointSE3(P[0].inverse());
  for (int k = 0; k < 3; ++k) {
    E->block<6, 6>(0, 6 * k) -= G[k] * LeftJacobianInverseSE3(W[k]);
    E->block<6, 6>(0, 6 * (k + 1)) += G[k] * RightJacobianInverseSE3(W[k]);
  }
  return T;
}

}  // namespace visim
