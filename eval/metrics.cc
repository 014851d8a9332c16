#include "eval/metrics.h"

#include <algorithm>
#include <cmath>

#include "base/status_macros.h"

namespace visim::eval {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

double Angle(const Eigen::Quaterniond& q) { return QuaternionLog(q).norm(); }

}  // namespace

Eigen::Vector3d QuaternionLog(const Eigen::Quaterniond& q) {
  // q and -q are the same rotation; take w >= 0 so the angle is in [0, pi].
  const double sign = q.w() < 0.0 ? -1.0 : 1.0;
  const Eigen::Vector3d v = sign * q.vec();
  const double w = sign * q.w();
  const double sin_half = v.norm();
  if (sin_half < 1e-8) {
    // angle / sin(angle / 2) = 2 / w * (1 + sin_half^2 / (6 w^2) ...); the cubic term is below
    // 1e-16 relative here.
    return (2.0 / w) * v;
  }
  return (2.0 * std::atan2(sin_half, w) / sin_half) * v;
}

ErrorSample ComputeErrorSample(const StampedPose& gt, const StampedPose& est,
                               const Eigen::Matrix3d* cov_position,
                               const Eigen::Matrix3d* cov_orientation) {
  ErrorSample sample;
  sample.t = gt.t;
  sample.position_error = gt.p_GI - est.p_GI;
  sample.orientation_error = QuaternionLog(est.q_GI.conjugate() * gt.q_GI);
  if (cov_position == nullptr || cov_orientation == nullptr) return sample;
  const Eigen::Matrix3d& P_p = *cov_position;
  const Eigen::Matrix3d& P_o = *cov_orientation;
  sample.position_sigma = P_p.diagonal().cwiseSqrt();
  sample.orientation_sigma = P_o.diagonal().cwiseSqrt();
  // LDLT solves stay accurate for the badly conditioned covariances filters produce.
  sample.nees_position = sample.position_error.dot(P_p.ldlt().solve(sample.position_error));
  sample.nees_orientation =
      sample.orientation_error.dot(P_o.ldlt().solve(sample.orientation_error));
  return sample;
}

std::vector<ErrorSample> ComputeErrorSeries(const MatchedTrajectories& matched) {
  VISIM_CHECK(matched.gt.size() == matched.est.size()) << "unmatched trajectories";
  const bool with_covariance = matched.has_covariance();
  if (with_covariance) {
    VISIM_CHECK(matched.cov_position.size() == matched.est.size() &&
                matched.cov_orientation.size() == matched.est.size())
        << "one covariance per pose";
  }
  std::vector<ErrorSample> series(matched.gt.size());
  for (size_t i = 0; i < series.size(); ++i) {
    series[i] = ComputeErrorSample(matched.gt[i], matched.est[i],
                                   with_covariance ? &matched.cov_position[i] : nullptr,
                                   with_covariance ? &matched.cov_orientation[i] : nullptr);
  }
  return series;
}

AteResult ComputeAte(absl::Span<const ErrorSample> series) {
  AteResult ate;
  ate.samples = series.size();
  std::vector<double> position, orientation;
  position.reserve(series.size());
  orientation.reserve(series.size());
  for (const ErrorSample& sample : series) {
    position.push_back(sample.position_error.norm());
    orientation.push_back(sample.orientation_error.norm() * kRadToDeg);
  }
  ate.position_m = Summarize(std::move(position));
  ate.orientation_deg = Summarize(std::move(orientation));
  ate.position_rmse_m = ate.position_m.rmse;
  ate.orientation_rmse_deg = ate.orientation_deg.rmse;
  return ate;
}

std::vector<RpeResult> ComputeRpe(const MatchedTrajectories& matched,
                                  absl::Span<const double> lengths_m, double tolerance_m) {
  VISIM_CHECK(matched.gt.size() == matched.est.size()) << "unmatched trajectories";
  const size_t n = matched.gt.size();
  std::vector<double> travelled(n, 0.0);
  for (size_t i = 1; i < n; ++i) {
    travelled[i] = travelled[i - 1] + (matched.gt[i].p_GI - matched.gt[i - 1].p_GI).norm();
  }
  std::vector<RpeResult> results;
  results.reserve(lengths_m.size());
  for (const double length : lengths_m) {
    RpeResult result;
    result.length_m = length;
    std::vector<double> positions, orientations;
    // The travelled distance is non-decreasing, so the closest end for start i is next to the
    // first j with travelled[j] >= target, and that j never decreases with i.
    size_t j = 0;
    for (size_t i = 0; i < n; ++i) {
      const double target = travelled[i] + length;
      j = std::max(j, i);
      while (j < n && travelled[j] < target) ++j;
      // Candidates: j (first at or past the target) and j - 1 (last before it, if >= i). On a
      // tie the earlier pose wins, as in ov_eval.
      size_t end = n;
      double mismatch = tolerance_m;
      if (j > i && std::abs(travelled[j - 1] - target) < mismatch) {
        end = j - 1;
        mismatch = std::abs(travelled[j - 1] - target);
      }
      if (j < n && std::abs(travelled[j] - target) < mismatch) end = j;
      if (end == n) continue;

      const StampedPose& g0 = matched.gt[i];
      const StampedPose& g1 = matched.gt[end];
      const StampedPose& e0 = matched.est[i];
      const StampedPose& e1 = matched.est[end];
      // Relative motions T_0^-1 T_1 of both, then the error E = T_rel_gt^-1 T_rel_est.
      const Eigen::Quaterniond q_rel_gt = g0.q_GI.conjugate() * g1.q_GI;
      const Eigen::Vector3d p_rel_gt = g0.q_GI.conjugate() * (g1.p_GI - g0.p_GI);
      const Eigen::Quaterniond q_rel_est = e0.q_GI.conjugate() * e1.q_GI;
      const Eigen::Vector3d p_rel_est = e0.q_GI.conjugate() * (e1.p_GI - e0.p_GI);
      const Eigen::Quaterniond q_error = q_rel_gt.conjugate() * q_rel_est;
      const Eigen::Vector3d p_error = q_rel_gt.conjugate() * (p_rel_est - p_rel_gt);
      positions.push_back(p_error.norm());
      orientations.push_back(Angle(q_error) * kRadToDeg);
    }
    result.segments = positions.size();
    result.position_m = Summarize(std::move(positions));
    result.orientation_deg = Summarize(std::move(orientations));
    result.position_mean_m = result.position_m.mean;
    result.position_rmse_m = result.position_m.rmse;
    result.orientation_mean_deg = result.orientation_deg.mean;
    result.orientation_rmse_deg = result.orientation_deg.rmse;
    results.push_back(result);
  }
  return results;
}

NeesResult ComputeNees(absl::Span<const ErrorSample> series, double confidence) {
  VISIM_CHECK(!series.empty()) << "NEES of an empty series";
  NeesResult nees;
  nees.samples = series.size();
  for (const ErrorSample& sample : series) {
    VISIM_CHECK(!std::isnan(sample.nees_position)) << "NEES needs covariances";
    nees.mean_position += sample.nees_position;
    nees.mean_orientation += sample.nees_orientation;
  }
  nees.mean_position /= static_cast<double>(series.size());
  nees.mean_orientation /= static_cast<double>(series.size());
  nees.bounds = AverageNeesBounds(3, static_cast<int>(series.size()), confidence);
  return nees;
}

}  // namespace visim::eval
