// The least-squares construction of BsplineSe3Trajectory: control points chosen so the spline
// passes close to the recorded poses while staying smooth.
//
// Levenberg-Marquardt on the control points T_j <- T_j exp(d_j), minimising
//   sum over poses   |[(p(t) - p_meas) / sigma_p; log(R_meas^T R(t)) / sigma_r]|^2
// + sum over knots   w^2 |[third difference of rotation / sigma_r; of position / sigma_p]|^2.
// The second sum is the jerk regulariser: the third difference of neighbouring control points is
// the jerk of the spline times dt^3 (rotation: the second difference of the increments
// log(R_{j-1}^T R_j)). Every residual depends on four consecutive control points, so the normal
// equations are banded (24 scalars either side of the diagonal) and a band Cholesky solves them
// in O(M). Jacobians are analytic (se3_segment_jacobian.h).

#include <algorithm>
#include <cmath>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "trajectory/bspline_se3.h"
#include "trajectory/control_points.h"
#include "trajectory/se3_segment_jacobian.h"

namespace visim {
namespace {

using Jacobian = Eigen::Matrix<double, 6, 24>;

struct PoseResidualBlock {
  int64_t first_control;  // i - 1
  double u;
  Eigen::Matrix3d R_meas;
  Eigen::Vector3d p_meas;
};

// A symmetric positive definite matrix with half-bandwidth kBand, lower band stored row by row.
class BandMatrix {
 public:
  static constexpr int kBand = 23;  // four 6-blocks: column offsets 0..23
  explicit BandMatrix(int n) : n_(n), a_(static_cast<size_t>(n) * (kBand + 1), 0.0) {}
  int size() const { return n_; }
  double& at(int i, int j) { return a_[static_cast<size_t>(i) * (kBand + 1) + (i - j)]; }
  double at(int i, int j) const { return a_[static_cast<size_t>(i) * (kBand + 1) + (i - j)]; }
  // Adds J^T J of a residual block over the 24 unknowns starting at `base`.
  void AddGram(int base, const Jacobian& J) {
    const Eigen::Matrix<double, 24, 24> H = J.transpose() * J;
    for (int r = 0; r < 24; ++r) {
      for (int c = 0; c <= r; ++c) at(base + r, base + c) += H(r, c);
    }
  }
  // In-place Cholesky (L L^T); false if not positive definite.
  bool Factor() {
    for (int i = 0; i < n_; ++i) {
      const int lo = std::max(0, i - kBand);
      for (int j = lo; j <= i; ++j) {
        double sum = at(i, j);
        for (int k = std::max(lo, j - kBand); k < j; ++k) sum -= at(i, k) * at(j, k);
        if (i == j) {
          if (!(sum > 0.0)) return false;
          at(i, i) = std::sqrt(sum);
        } else {
          at(i, j) = sum / at(j, j);
        }
      }
    }
    return true;
  }
  // Solves L L^T x = b after Factor().
  Eigen::VectorXd Solve(Eigen::VectorXd x) const {
    for (int i = 0; i < n_; ++i) {
      for (int k = std::max(0, i - kBand); k < i; ++k) x[i] -= at(i, k) * x[k];
      x[i] /= at(i, i);
    }
    for (int i = n_ - 1; i >= 0; --i) {
      for (int k = i + 1; k <= std::min(n_ - 1, i + kBand); ++k) x[i] -= at(k, i) * x[k];
      x[i] /= at(i, i);
    }
    return x;
  }

 private:
  int n_;
  std::vector<double> a_;
};

class LeastSquaresProblem {
 public:
  LeastSquaresProblem(const SplineFitOptions& options, std::vector<PoseResidualBlock> blocks)
      : wp_(1.0 / options.position_sigma_m),
        wr_(1.0 / options.rotation_sigma_rad),
        ws_(options.smoothness_weight),
        blocks_(std::move(blocks)) {}

  // The cost, and (when H and g are given) the Gauss-Newton system H, g = J^T r.
  double Evaluate(const std::vector<SE3d>& control, BandMatrix* H, Eigen::VectorXd* g) const {
    double cost = 0.0;
    Jacobian J;
    Vector6d r;
    for (const PoseResidualBlock& block : blocks_) {
      cost += PoseResidual(&control[block.first_control], block, H ? &J : nullptr, &r);
      if (H != nullptr) Accumulate(6 * block.first_control, J, r, H, g);
    }
    if (ws_ > 0.0) {
      for (size_t j = 0; j + 3 < control.size(); ++j) {
        cost += JerkResidual(&control[j], H ? &J : nullptr, &r);
        if (H != nullptr) Accumulate(static_cast<int>(6 * j), J, r, H, g);
      }
    }
    return cost;
  }

 private:
  static void Accumulate(int base, const Jacobian& J, const Vector6d& r, BandMatrix* H,
                         Eigen::VectorXd* g) {
    H->AddGram(base, J);
    g->segment<24>(base) += J.transpose() * r;
  }

  double PoseResidual(const SE3d* c, const PoseResidualBlock& block, Jacobian* J,
                      Vector6d* r) const {
    Jacobian E;
    const SE3d T = SegmentPoseWithJacobian(c, block.u, J ? &E : nullptr);
    const Eigen::Vector3d rot = LogSO3(block.R_meas.transpose() * T.R);
    r->head<3>() = wp_ * (T.p - block.p_meas);
    r->tail<3>() = wr_ * rot;
    if (J != nullptr) {
      // T <- T exp([phi; rho]): p moves by R rho, log(R_meas^T R) by Jr^-1 phi.
      Eigen::Matrix<double, 6, 6> D = Eigen::Matrix<double, 6, 6>::Zero();
      D.block<3, 3>(0, 3) = wp_ * T.R;
      D.block<3, 3>(3, 0) = wr_ * RightJacobianInverseSO3(rot);
      *J = D * E;
    }
    return r->squaredNorm();
  }

  // Third difference of control points c[0..3].
  double JerkResidual(const SE3d* c, Jacobian* J, Vector6d* r) const {
    const double sp = ws_ * wp_, sr = ws_ * wr_;
    Eigen::Vector3d w[3];  // w[k] = log(R_k^T R_{k+1})
    for (int k = 0; k < 3; ++k) w[k] = LogSO3(c[k].R.transpose() * c[k + 1].R);
    r->head<3>() = sp * (c[3].p - 3.0 * c[2].p + 3.0 * c[1].p - c[0].p);
    r->tail<3>() = sr * (w[2] - 2.0 * w[1] + w[0]);
    if (J != nullptr) {
      J->setZero();
      const double position_coefficient[4] = {-1.0, 3.0, -3.0, 1.0};
      for (int k = 0; k < 4; ++k) {
        J->block<3, 3>(0, 6 * k + 3) = sp * position_coefficient[k] * c[k].R;
      }
      const double increment_coefficient[3] = {1.0, -2.0, 1.0};
      for (int k = 0; k < 3; ++k) {
        // d w_k = Jr^-1(w_k) phi_{k+1} - Jl^-1(w_k) phi_k.
        const double s = sr * increment_coefficient[k];
        J->block<3, 3>(3, 6 * (k + 1)) += s * RightJacobianInverseSO3(w[k]);
        J->block<3, 3>(3, 6 * k) -= s * LeftJacobianInverseSO3(w[k]);
      }
    }
    return r->squaredNorm();
  }

  double wp_, wr_, ws_;
  std::vector<PoseResidualBlock> blocks_;
};

// Measured as CheckControlRotationSteps measures them (ControlRotationStep), so that a candidate
// accepted here is never refused by that check for a last-bit difference.
bool RotationStepsWithin(const std::vector<SE3d>& control, double bound) {
  for (size_t j = 1; j < control.size(); ++j) {
    if (!(ControlRotationStep(control[j - 1], control[j]) <= bound)) return false;
  }
  return true;
}

}  // namespace

absl::Status FitSplineLeastSquares(const SplineFitOptions& options, BsplineSe3Trajectory* spline) {
  std::vector<SE3d> control = spline->control_points();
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
  const LeastSquaresProblem problem(options, std::move(blocks));

  double cost = problem.Evaluate(control, nullptr, nullptr);
  // Damping relative to the data weights; it also holds control points that no residual sees
  // (the first one, before the valid range) where they are.
  double lambda = 1e-6 * std::min(1.0 / (options.position_sigma_m * options.position_sigma_m),
                                  1.0 / (options.rotation_sigma_rad * options.rotation_sigma_rad));
  int iterations = 0;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    ++iterations;
    BandMatrix H(n);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
    problem.Evaluate(control, &H, &g);
    // Try steps with increasing damping until the cost goes down. A step that would put more
    // than the rotation bound between neighbours is refused like a worse cost: the spline could
    // not represent it (its increments are logs), so the fit stays on the unambiguous side.
    bool improved = false;
    for (int attempt = 0; attempt < 10 && !improved; ++attempt) {
      BandMatrix damped = H;
      for (int k = 0; k < n; ++k) damped.at(k, k) += lambda;
      if (!damped.Factor()) {
        lambda *= 10.0;
        continue;
      }
      const Eigen::VectorXd delta = damped.Solve(-g);
      std::vector<SE3d> candidate = control;
      for (int64_t j = 0; j < m; ++j) {
        candidate[j] = candidate[j] * ExpSE3(delta.segment<6>(6 * j));
      }
      const double new_cost = RotationStepsWithin(candidate, options.max_rotation_step_rad)
                                  ? problem.Evaluate(candidate, nullptr, nullptr)
                                  : INFINITY;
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

  auto refit = BsplineSe3Trajectory::FromControlPoints(spline->knots_, std::move(control),
                                                       options.max_rotation_step_rad);
  if (!refit.ok()) {
    return absl::Status(refit.status().code(),
                        absl::StrCat("least-squares fit: ", refit.status().message()));
  }
  spline->SetControl((*refit)->control_points());
  SplineFitReport report = ComputeFitResidual(*spline, spline->source_poses_);
  report.iterations = iterations;
  spline->fit_report_ = report;
  return absl::OkStatus();
}

}  // namespace visim
