#include "trajectory/fit_residual.h"

#include <algorithm>
#include <cmath>

#include "trajectory/lie.h"

namespace visim {

SplineFitReport ComputeFitResidual(const Trajectory& trajectory,
                                   absl::Span<const StampedPose> poses) {
  SplineFitReport report;
  double sum_p2 = 0.0, sum_r2 = 0.0;
  Kinematics k;
  for (const StampedPose& pose : poses) {
    if (!trajectory.Evaluate(pose.t, Derivatives::kPose, &k)) continue;
    const double dp = (k.p_GI - pose.p_GI).norm();
    const double dr = RotationAngleBetween(k.R_GI, pose.q_GI.toRotationMatrix());
    sum_p2 += dp * dp;
    sum_r2 += dr * dr;
    report.max_position_m = std::max(report.max_position_m, dp);
    report.max_rotation_rad = std::max(report.max_rotation_rad, dr);
    ++report.residual_count;
  }
  if (report.residual_count > 0) {
    report.rmse_position_m = std::sqrt(sum_p2 / report.residual_count);
    report.rmse_rotation_rad = std::sqrt(sum_r2 / report.residual_count);
  }
  return report;
}

nlohmann::json SplineFitReport::ToJson() const {
  return {{"residual_count", residual_count},     {"rmse_position_m", rmse_position_m},
          {"max_position_m", max_position_m},     {"rmse_rotation_rad", rmse_rotation_rad},
          {"max_rotation_rad", max_rotation_rad}, {"iterations", iterations}};
}

}  // namespace visim
