// The least-squares construction of BsplineSe3Trajectory: control points chosen so the spline
// passes as close as possible to the recorded poses.
//
// Levenberg-Marquardt on the control points T_j <- T_j exp(d_j). Each pose residual
// [(p(t) - p_meas) / sigma_p; log(R_meas^T R(t)) / sigma_r] depends on the 4 control points of its
// segment, so the normal equations are block-banded (bandwidth 4 blocks of 6) and a sparse
// Cholesky solves them in O(M). The 6x24 Jacobian of a residual is taken by forward differences
// of the exact spline formula: construction time only, and the fixed point of the iteration does
// not depend on the Jacobian's accuracy.

#include <cmath>
#include <vector>

#include "Eigen/Sparse"
#include "Eigen/SparseCholesky"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "trajectory/bspline_se3.h"

namespace visim {
namespace {

struct PoseResidualBlock {
  int64_t first_control;  // i - 1
  double u;
  Eigen::Matrix3d R_meas;
  Eigen::Vector3d p_meas;
};

// The spline pose from its four control points (the same formula as the fast path, written from
// scratch because the control points change under the perturbations).
SE3d SegmentPose(const SE3d* c, double u) {
  const double u2 = u * u, u3 = u2 * u;
  const double b0 = (5.0 + 3.0 * u - 3.0 * u2 + u3) / 6.0;
  const double b1 = (1.0 + 3.0 * u + 3.0 * u2 - 2.0 * u3) / 6.0;
  const double b2 = u3 / 6.0;
  return c[0] * ExpSE3(b0 * LogSE3(c[0].inverse() * c[1])) *
         ExpSE3(b1 * LogSE3(c[1].inverse() * c[2])) * ExpSE3(b2 * LogSE3(c[2].inverse() * c[3]));
}

Vector6d Residual(const SE3d& T, const PoseResidualBlock& block, double wp, double wr) {
  Vector6d r;
  r.head<3>() = wp * (T.p - block.p_meas);
  r.tail<3>() = wr * LogSO3(block.R_meas.transpose() * T.R);
  return r;
}

double TotalCost(const std::vector<SE3d>& control, const std::vector<PoseResidualBlock>& blocks,
                 double wp, double wr) {
  double cost = 0.0;
  for (const PoseResidualBlock& b : blocks) {
    cost += Residual(SegmentPose(&control[b.first_control], b.u), b, wp, wr).squaredNorm();
  }
  return cost;
}

}  // namespace

absl::Status FitSplineLeastSquares(const SplineFitOptions& options, BsplineSe3Trajectory* spline) {
  const double wp = 1.0 / options.position_sigma_m;
  const double wr = 1.0 / options.rotation_sigma_rad;
  std::vector<SE3d> control = spline->control_;
  const int64_t m = static_cast<int64_t>(control.size());
  const int n = static_cast<int>(6 * m);

  std::vector<PoseResidualBlock> blocks;
  for (const StampedPose& pose : spline->source_poses_) {
    if (!spline->range_.Contains(pose.t)) continue;
    int64_t i;
    double u;
    spline->knots_.Locate(pose.t, 0.0, 0, &i, &u);
    if (i > m - 3) {
      i = m - 3;
      u = 1.0;
    }
    blocks.push_back({i - 1, u, pose.q_GI.toRotationMatrix(), pose.p_GI});
  }
  if (blocks.empty()) return absl::InvalidArgumentError("least-squares fit: no pose in range");

  double cost = TotalCost(control, blocks, wp, wr);
  // Damping relative to the data weights; it also holds control points that no residual sees
  // (the first one, before the valid range) where they are.
  double lambda = 1e-6 * std::min(wp * wp, wr * wr);
  constexpr double kStep = 1e-7;
  int iterations = 0;
  std::vector<Eigen::Triplet<double>> triplets;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    ++iterations;
    // Accumulate J^T J (per 24x24 block) and J^T r.
    Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
    std::vector<Eigen::Matrix<double, 24, 24>> hessian_blocks(blocks.size());
    for (size_t b = 0; b < blocks.size(); ++b) {
      const PoseResidualBlock& block = blocks[b];
      SE3d c[4] = {control[block.first_control], control[block.first_control + 1],
                   control[block.first_control + 2], control[block.first_control + 3]};
      const Vector6d r0 = Residual(SegmentPose(c, block.u), block, wp, wr);
      Eigen::Matrix<double, 6, 24> J;
      for (int k = 0; k < 24; ++k) {
        const SE3d saved = c[k / 6];
        c[k / 6] = saved * ExpSE3(kStep * Vector6d::Unit(k % 6));
        J.col(k) = (Residual(SegmentPose(c, block.u), block, wp, wr) - r0) / kStep;
        c[k / 6] = saved;
      }
      hessian_blocks[b] = J.transpose() * J;
      g.segment<24>(6 * block.first_control) += J.transpose() * r0;
    }
    // Try steps with increasing damping until the cost goes down.
    bool improved = false;
    for (int attempt = 0; attempt < 10 && !improved; ++attempt) {
      triplets.clear();
      for (size_t b = 0; b < blocks.size(); ++b) {
        const int base = static_cast<int>(6 * blocks[b].first_control);
        for (int r = 0; r < 24; ++r) {
          for (int c = 0; c <= r; ++c) {  // lower triangle is all SimplicialLDLT reads
            triplets.emplace_back(base + r, base + c, hessian_blocks[b](r, c));
          }
        }
      }
      for (int k = 0; k < n; ++k) triplets.emplace_back(k, k, lambda);
      Eigen::SparseMatrix<double> H(n, n);
      H.setFromTriplets(triplets.begin(), triplets.end());
      Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> solver(H);
      if (solver.info() != Eigen::Success) {
        return absl::InternalError("least-squares fit: normal equations could not be factored");
      }
      const Eigen::VectorXd delta = solver.solve(-g);
      std::vector<SE3d> candidate = control;
      for (int64_t j = 0; j < m; ++j) {
        candidate[j] = candidate[j] * ExpSE3(delta.segment<6>(6 * j));
      }
      const double new_cost = TotalCost(candidate, blocks, wp, wr);
      if (new_cost < cost) {
        const double relative_decrease = (cost - new_cost) / std::max(cost, 1e-300);
        control = std::move(candidate);
        cost = new_cost;
        lambda = std::max(lambda * 0.3, 1e-12);
        improved = true;
        if (relative_decrease < 1e-10) iteration = options.max_iterations;  // converged
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved) break;  // at the minimum to rounding
  }

  auto refit = BsplineSe3Trajectory::FromControlPoints(spline->knots_, std::move(control));
  if (!refit.ok()) {
    return absl::Status(refit.status().code(),
                        absl::StrCat("least-squares fit: ", refit.status().message()));
  }
  spline->control_ = (*refit)->control_;
  spline->Precompute();
  SplineFitReport report = ComputeFitResidual(*spline, spline->source_poses_);
  report.iterations = iterations;
  spline->fit_report_ = report;
  return absl::OkStatus();
}

}  // namespace visim
