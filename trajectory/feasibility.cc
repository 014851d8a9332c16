#include "trajectory/feasibility.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_format.h"
#include "trajectory/lie.h"

namespace visim {

FeasibilityReport AnalyzeFeasibility(const Trajectory& trajectory,
                                     const FeasibilityOptions& options) {
  FeasibilityReport report;
  const TimeRange range = trajectory.valid_range();
  report.duration_s = NanosToSeconds(range.duration());

  // Kinematics on a regular grid (plus the end point).
  const TimeNs step = std::max<TimeNs>(1, options.sample_step_ns);
  Kinematics k, previous;
  bool have_previous = false;
  TimeNs worst_acceleration_t = range.begin, worst_rate_t = range.begin;
  for (TimeNs t = range.begin;; t = std::min(t + step, range.end)) {
    if (!trajectory.Evaluate(t, Derivatives::kAcceleration, &k)) {
      report.errors.push_back(
          absl::StrFormat("evaluation failed at t = %d ns inside the range", t));
      break;
    }
    if (!(k.R_GI.allFinite() && k.p_GI.allFinite() && k.w_I.allFinite() && k.v_G.allFinite() &&
          k.alpha_I.allFinite() && k.a_G.allFinite())) {
      report.errors.push_back(
          absl::StrFormat("non-finite kinematics at t = %.9f s", NanosToSeconds(t)));
      break;
    }
    if (have_previous) report.path_length_m += (k.p_GI - previous.p_GI).norm();
    report.max_speed_m_s = std::max(report.max_speed_m_s, k.v_G.norm());
    if (k.w_I.norm() > report.max_angular_rate_rad_s) {
      report.max_angular_rate_rad_s = k.w_I.norm();
      worst_rate_t = t;
    }
    if (k.a_G.norm() > report.max_acceleration_m_s2) {
      report.max_acceleration_m_s2 = k.a_G.norm();
      worst_acceleration_t = t;
    }
    report.max_angular_acceleration_rad_s2 =
        std::max(report.max_angular_acceleration_rad_s2, k.alpha_I.norm());
    previous = k;
    have_previous = true;
    if (t == range.end) break;
  }

  const std::vector<StampedPose> control = trajectory.ControlPoses();
  report.control_point_count = control.size();
  for (size_t j = 1; j < control.size(); ++j) {
    const double angle = RotationAngleBetween(control[j - 1].q_GI.toRotationMatrix(),
                                              control[j].q_GI.toRotationMatrix());
    report.max_control_point_rotation_rad = std::max(report.max_control_point_rotation_rad, angle);
    if (angle > options.max_control_point_rotation_rad) {
      report.errors.push_back(absl::StrFormat(
          "control points %d and %d (t = %.6f s) differ by %.4f rad, more than 0.9 pi: the spline "
          "turns the short way round between them; use a smaller knot spacing",
          j - 1, j, NanosToSeconds(control[j].t), angle));
    }
  }

  if (report.max_acceleration_m_s2 > options.plausible_acceleration_m_s2) {
    report.warnings.push_back(absl::StrFormat(
        "implausible acceleration %.1f m/s^2 at t = %.6f s (above %.1f): check the input poses "
        "for jumps or use a larger knot spacing",
        report.max_acceleration_m_s2, NanosToSeconds(worst_acceleration_t),
        options.plausible_acceleration_m_s2));
  }
  if (report.max_angular_rate_rad_s > options.plausible_angular_rate_rad_s) {
    report.warnings.push_back(
        absl::StrFormat("implausible angular rate %.1f rad/s at t = %.6f s (above %.1f)",
                        report.max_angular_rate_rad_s, NanosToSeconds(worst_rate_t),
                        options.plausible_angular_rate_rad_s));
  }

  const absl::Span<const StampedPose> source = trajectory.SourcePoses();
  if (!source.empty()) report.fit = ComputeFitResidual(trajectory, source);
  return report;
}

nlohmann::json FeasibilityReport::ToJson() const {
  nlohmann::json j = {
      {"duration_s", duration_s},
      {"path_length_m", path_length_m},
      {"max_speed_m_s", max_speed_m_s},
      {"max_angular_rate_rad_s", max_angular_rate_rad_s},
      {"max_acceleration_m_s2", max_acceleration_m_s2},
      {"max_angular_acceleration_rad_s2", max_angular_acceleration_rad_s2},
      {"control_point_count", control_point_count},
      {"max_control_point_rotation_rad", max_control_point_rotation_rad},
      {"errors", errors},
      {"warnings", warnings},
      {"ok", ok()},
  };
  if (fit.has_value()) {
    j["fit"] = {
        {"residual_count", fit->residual_count},     {"rmse_position_m", fit->rmse_position_m},
        {"max_position_m", fit->max_position_m},     {"rmse_rotation_rad", fit->rmse_rotation_rad},
        {"max_rotation_rad", fit->max_rotation_rad}, {"iterations", fit->iterations}};
  }
  return j;
}

}  // namespace visim
