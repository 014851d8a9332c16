#include "eval/alignment.h"

#include <cmath>

#include "Eigen/Eigenvalues"
#include "Eigen/Geometry"
#include "Eigen/SVD"
#include "absl/strings/str_cat.h"

namespace visim::eval {
namespace {

// Relative size below which a singular value or an extent counts as zero.
constexpr double kDegenerate = 1e-10;

}  // namespace

absl::StatusOr<AlignmentMethod> ParseAlignmentMethod(const std::string& name) {
  if (name == "none") return AlignmentMethod::kNone;
  if (name == "se3") return AlignmentMethod::kSE3;
  if (name == "posyaw") return AlignmentMethod::kPositionYaw;
  if (name == "sim3") return AlignmentMethod::kSim3;
  return absl::InvalidArgumentError(
      absl::StrCat("unknown alignment '", name, "' (se3, posyaw, sim3, none)"));
}

const char* AlignmentMethodName(AlignmentMethod method) {
  switch (method) {
    case AlignmentMethod::kNone:
      return "none";
    case AlignmentMethod::kSE3:
      return "se3";
    case AlignmentMethod::kPositionYaw:
      return "posyaw";
    case AlignmentMethod::kSim3:
      return "sim3";
  }
  return "?";
}

absl::StatusOr<SimilarityTransform> AlignPositions(absl::Span<const Eigen::Vector3d> est,
                                                   absl::Span<const Eigen::Vector3d> gt,
                                                   AlignmentMethod method) {
  if (est.size() != gt.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat("alignment needs pairs: ", est.size(), " estimates, ", gt.size(), " truths"));
  }
  SimilarityTransform transform;
  if (method == AlignmentMethod::kNone) return transform;
  const size_t needed = method == AlignmentMethod::kPositionYaw ? 2 : 3;
  if (est.size() < needed) {
    return absl::InvalidArgumentError(absl::StrCat(AlignmentMethodName(method), " alignment needs ",
                                                   needed, " poses, got ", est.size()));
  }

  const double n = static_cast<double>(est.size());
  Eigen::Vector3d mean_est = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_gt = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < est.size(); ++i) {
    mean_est += est[i];
    mean_gt += gt[i];
  }
  mean_est /= n;
  mean_gt /= n;
  // Cross-covariance M = 1/n sum (gt - mean_gt)(est - mean_est)^T and the estimate's spread.
  Eigen::Matrix3d cross = Eigen::Matrix3d::Zero();
  double spread_est = 0.0;
  for (size_t i = 0; i < est.size(); ++i) {
    const Eigen::Vector3d de = est[i] - mean_est;
    cross += (gt[i] - mean_gt) * de.transpose();
    spread_est += de.squaredNorm();
  }
  cross /= n;
  spread_est /= n;

  if (method == AlignmentMethod::kPositionYaw) {
    const double sine = cross(1, 0) - cross(0, 1);
    const double cosine = cross(0, 0) + cross(1, 1);
    if (std::hypot(sine, cosine) <= kDegenerate * spread_est || spread_est == 0.0) {
      return absl::InvalidArgumentError(
          "posyaw alignment: the trajectory has no horizontal extent to fix the yaw");
    }
    const double yaw = std::atan2(sine, cosine);
    transform.R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    transform.t = mean_gt - transform.R * mean_est;
    return transform;
  }

  Eigen::JacobiSVD<Eigen::Matrix3d> svd(cross, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d sigma = svd.singularValues();
  if (!(sigma(1) > kDegenerate * sigma(0))) {
    return absl::InvalidArgumentError(absl::StrCat(
        AlignmentMethodName(method),
        " alignment: the positions are (nearly) collinear, the rotation is not determined"));
  }
  // A reflection is never a valid answer: flip the weakest direction if U V^T has det -1.
  Eigen::Vector3d signs(1.0, 1.0, 1.0);
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) signs(2) = -1.0;
  transform.R = svd.matrixU() * signs.asDiagonal() * svd.matrixV().transpose();
  if (method == AlignmentMethod::kSim3) transform.s = sigma.dot(signs) / spread_est;
  transform.t = mean_gt - transform.s * (transform.R * mean_est);
  return transform;
}

PositionSpread SpreadOf(absl::Span<const Eigen::Vector3d> positions) {
  PositionSpread spread;
  if (positions.size() < 2) return spread;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : positions) mean += p;
  mean /= static_cast<double>(positions.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : positions) covariance += (p - mean) * (p - mean).transpose();
  covariance /= static_cast<double>(positions.size());
  // Ascending eigenvalues of a symmetric matrix.
  const Eigen::Vector3d lambda =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(covariance, Eigen::EigenvaluesOnly)
          .eigenvalues();
  spread.along_m = std::sqrt(std::max(0.0, lambda(2)));
  spread.across_m = std::sqrt(std::max(0.0, lambda(1)));
  return spread;
}

}  // namespace visim::eval
