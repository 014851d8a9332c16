#ifndef VISIM_TRAJECTORY_SE3_SEGMENT_JACOBIAN_H_
#define VISIM_TRAJECTORY_SE3_SEGMENT_JACOBIAN_H_

// The pose of one segment of the cumulative cubic SE(3) B-spline (bspline_se3.h) from its four
// control points, and its analytic Jacobian, for the least-squares fit:
//   T(u) = C0 A1 A2 A3,  A_k = Exp(b_k W_k),  W_k = Log(C_{k-1}^-1 C_k).
// With right perturbations C_k <- C_k Exp(d_k) and T <- T Exp(e), e = sum_k E_k d_k where, with
// P_k = A_k ... A_3 (P_4 = I) and G_k = Ad(P_{k+1}^-1) Jr(b_k W_k) b_k,
//   E_0 = Ad(P_1^-1) - G_1 Jl^-1(W_1),  E_k = G_k Jr^-1(W_k) - G_{k+1} Jl^-1(W_{k+1}),
//   E_3 = G_3 Jr^-1(W_3)
// (Log(X Exp(d)) = Log X + Jr^-1 d, Log(Exp(-d) X) = Log X - Jl^-1 d, and
// Exp(b (W + dW)) = Exp(b W) Exp(Jr(b W) b dW), all to first order). Every Jacobian goes
// through lie.h's closed forms, which have their small-angle series.

#include "Eigen/Core"
#include "trajectory/lie.h"

namespace visim {

using SegmentJacobian = Eigen::Matrix<double, 6, 24>;

// The cumulative basis weights b_1..b_3 of the segment at u in [0, 1].
Eigen::Vector3d CumulativeCubicWeights(double u);

// T(u) of the segment with control points c[0..3]; `E` (optional) receives [E_0 E_1 E_2 E_3].
SE3d SegmentPoseWithJacobian(const SE3d* c, double u, SegmentJacobian* E);

}  // namespace visim

#endif  // VISIM_TRAJECTORY_SE3_SEGMENT_JACOBIAN_H_
