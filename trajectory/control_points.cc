#include "trajectory/control_points.h"

#include <algorithm>
#include <cmath>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "base/decimals_above.h"

namespace visim {
namespace {

std::vector<TimeNs> Intervals(absl::Span<const StampedPose> poses) {
  std::vector<TimeNs> d;
  d.reserve(poses.size());
  for (size_t i = 1; i < poses.size(); ++i) d.push_back(poses[i].t - poses[i - 1].t);
  return d;
}

// "file:line: " when both are known, "file: " or "" otherwise.
std::string Where(const std::string& source, int line) {
  if (source.empty()) return line > 0 ? absl::StrCat("line ", line, ": ") : "";
  return line > 0 ? absl::StrCat(source, ":", line, ": ") : absl::StrCat(source, ": ");
}

constexpr double kDegPerRad = 180.0 / M_PI;

std::string AmbiguityNote(double angle, double bound) {
  const double angle_deg = angle * kDegPerRad, bound_deg = bound * kDegPerRad;
  // A bound of 179.9 and a step of 179.96 deg print as 179.96.
  const int digits = DecimalsAbove(angle_deg, bound_deg);
  return absl::StrFormat(
      "%.*f deg, above the %s deg bound: a step this large is ambiguous (it may as well be "
      "%.*f deg the other way) and the spline would turn the short way round",
      digits, angle_deg, absl::StrCat(bound_deg), digits, 360.0 - angle_deg);
}

}  // namespace

const char* KnotSpacingChoice::RuleName() const {
  switch (rule) {
    case Rule::kFixed:
      return "fixed";
    case Rule::kMedian:
      return "median";
    default:
      return "mean_floored";
  }
}

absl::StatusOr<UniformKnots> ChooseKnots(absl::Span<const StampedPose> poses,
                                         const KnotSpacingChoice& choice) {
  if (poses.size() < 2) {
    return absl::InvalidArgumentError(
        absl::StrCat("a spline needs at least 2 poses, got ", poses.size()));
  }
  const TimeNs origin = poses.front().t;
  if (choice.rule == KnotSpacingChoice::Rule::kFixed) {
    if (!(choice.fixed_s > 0.0) || !std::isfinite(choice.fixed_s)) {
      return absl::InvalidArgumentError(
          absl::StrCat("knot spacing must be positive, got ", choice.fixed_s, " s"));
    }
    const TimeNs spacing = SecondsToNanos(choice.fixed_s);
    if (spacing < 1) return absl::InvalidArgumentError("knot spacing is below 1 ns");
    return UniformKnots::WholeNanos(origin, spacing);
  }
  if (choice.rule == KnotSpacingChoice::Rule::kMedian) {
    std::vector<TimeNs> d = Intervals(poses);
    const size_t half = d.size() / 2;
    std::nth_element(d.begin(), d.begin() + half, d.end());
    const TimeNs upper = d[half];
    if (d.size() % 2 == 1) return UniformKnots::WholeNanos(origin, upper);
    const TimeNs lower = *std::max_element(d.begin(), d.begin() + half);
    return UniformKnots(origin, lower + upper, 2);  // the exact mean of the two middle ones
  }
  // OpenVINS's floor of 0.05 s on the mean spacing.
  constexpr TimeNs kMinSpacing = 50000000;
  const TimeNs span = poses.back().t - origin;
  const int64_t intervals = static_cast<int64_t>(poses.size()) - 1;
  if (static_cast<__int128>(span) < static_cast<__int128>(kMinSpacing) * intervals) {
    return UniformKnots::WholeNanos(origin, kMinSpacing);
  }
  return UniformKnots(origin, span, intervals);
}

InputSpacing MeasureInputSpacing(absl::Span<const StampedPose> poses) {
  InputSpacing s;
  if (poses.size() < 2) return s;
  const std::vector<TimeNs> d = Intervals(poses);
  // The median by selection, not a sort: a whole file's intervals are read once per run.
  std::vector<TimeNs> order = d;
  const size_t n = order.size();
  std::nth_element(order.begin(), order.begin() + n / 2, order.end());
  const TimeNs upper = order[n / 2];
  const double median_ns =
      n % 2 == 1
          ? static_cast<double>(upper)
          : 0.5 * (static_cast<double>(*std::max_element(order.begin(), order.begin() + n / 2)) +
                   static_cast<double>(upper));
  const auto [shortest, longest] = std::minmax_element(d.begin(), d.end());
  s.intervals = static_cast<int64_t>(n);
  s.median_s = median_ns / 1e9;
  s.min_s = NanosToReportSeconds(*shortest);
  s.max_s = NanosToReportSeconds(*longest);
  double worst_ratio = 1.0;
  for (size_t i = 0; i < d.size(); ++i) {
    const double value = static_cast<double>(d[i]);
    const double ratio = std::max(value / median_ns, median_ns / value);
    if (ratio > InputSpacing::kIrregularRatio) ++s.irregular_intervals;
    if (ratio > worst_ratio) {
      worst_ratio = ratio;
      s.worst_interval_s = value / 1e9;
      s.worst_line = poses[i + 1].line;
    }
  }
  return s;
}

std::string InputSpacing::Warning(const std::string& source) const {
  if (!irregular()) return "";
  return absl::StrFormat(
      "%sirregular input spacing: %d of %d pose intervals lie outside [1/%.1f, %.1f] x the "
      "median %.6f s (min %.6f s, max %.6f s; the worst, %.6f s, ends at this line); a uniform "
      "spline is too fine across the gaps and too coarse where the poses are dense: resample the "
      "poses uniformly or set knot_spacing_s to the coarsest spacing you trust",
      Where(source, worst_line), irregular_intervals, intervals, kIrregularRatio, kIrregularRatio,
      median_s, min_s, max_s, worst_interval_s);
}

absl::Status CheckPoseRotationSteps(absl::Span<const StampedPose> poses, double max_step_rad,
                                    const std::string& source, size_t first_number) {
  // A screen before the exact measure (two rotation matrices and a log, for every pair of a whole
  // file): between unit quaternions the rotation angle is 2 acos |q_a . q_b|, so a dot product
  // above cos((bound - margin) / 2) proves the step below the bound, whatever the last bits of
  // either measure. The margin dwarfs their difference (1e-15 here; acos near 1, 1e-8), and
  // steps near or over the bound, and quaternions not of unit length, take the exact measure.
  // "Unit" is |q|^2 within 1e-14 of 1: a norm off by d inflates the dot product by up to d and
  // lets angles up to sqrt((bound - margin)^2 + 8 d) through, which stays below the bound for
  // every bound above the margin only while 8 d < margin^2 (pose files normalise to 1e-16).
  constexpr double kScreenMarginRad = 1e-6;
  constexpr double kUnitTolerance = 1e-14;
  const bool screen = max_step_rad > kScreenMarginRad;
  const double screen_dot = screen ? std::cos(0.5 * (max_step_rad - kScreenMarginRad)) : 2.0;
  const auto unit = [](const Eigen::Quaterniond& q) {
    return std::abs(q.squaredNorm() - 1.0) < kUnitTolerance;
  };
  for (size_t i = 1; i < poses.size(); ++i) {
    const Eigen::Quaterniond& qa = poses[i - 1].q_GI;
    const Eigen::Quaterniond& qb = poses[i].q_GI;
    if (std::abs(qa.dot(qb)) > screen_dot && unit(qa) && unit(qb)) continue;
    const double angle = RotationAngleBetween(qa.toRotationMatrix(), qb.toRotationMatrix());
    if (angle > max_step_rad) {
      const std::string previous = poses[i - 1].line > 0
                                       ? absl::StrCat("line ", poses[i - 1].line)
                                       : absl::StrCat("pose ", first_number + i - 1);
      return absl::InvalidArgumentError(absl::StrFormat(
          "%sthe rotation from the previous pose (%s, %.6f s earlier) is %s; record or resample "
          "the poses at a finer rate (or raise max_rotation_step_deg if the motion really is "
          "this fast and you are sure of its direction)",
          Where(source, poses[i].line), previous, NanosToSeconds(poses[i].t - poses[i - 1].t),
          AmbiguityNote(angle, max_step_rad)));
    }
  }
  return absl::OkStatus();
}

absl::Status CheckControlRotationSteps(absl::Span<const SE3d> control, const UniformKnots& knots,
                                       double max_step_rad, const std::string& source,
                                       absl::Span<const StampedPose> poses) {
  return CheckControlRotationSteps(
      [&](size_t j) { return ControlRotationStep(control[j - 1], control[j]); }, control.size(),
      knots, max_step_rad, source, poses);
}

double ControlRotationStep(const SE3d& a, const SE3d& b) {
  // BsplineSe3Trajectory's increment: LogSE3(a.inverse() * b), whose rotation part is
  // this log (RotationAngleBetween's product a.R^T b.R is evaluated differently, and can differ
  // in the last bit).
  return LogSO3((a.inverse() * b).R).norm();
}

absl::Status CheckControlRotationSteps(absl::FunctionRef<double(size_t)> step_angle_rad,
                                       size_t num_control, const UniformKnots& knots,
                                       double max_step_rad, const std::string& source,
                                       absl::Span<const StampedPose> poses) {
  for (size_t j = 1; j < num_control; ++j) {
    const double angle = step_angle_rad(j);
    if (!(angle <= max_step_rad)) {
      // The first input pose at or after the later control point's knot, for file:line.
      const TimeNs knot = knots.KnotCeil(static_cast<int64_t>(j));
      const auto after = std::lower_bound(poses.begin(), poses.end(), knot,
                                          [](const StampedPose& p, TimeNs t) { return p.t < t; });
      const int line = after != poses.end() ? after->line : 0;
      return absl::InvalidArgumentError(absl::StrFormat(
          "%scontrol points %d and %d (t = %.9f s and %.9f s after the start) differ by a "
          "rotation of %s; use a smaller knot_spacing_s, or record or resample the poses at a "
          "finer rate",
          Where(source, line), j - 1, j, knots.KnotOffsetSeconds(static_cast<int64_t>(j) - 1),
          knots.KnotOffsetSeconds(static_cast<int64_t>(j)), AmbiguityNote(angle, max_step_rad)));
    }
  }
  return absl::OkStatus();
}

std::vector<SE3d> SampleControlPoints(absl::Span<const StampedPose> poses,
                                      const UniformKnots& knots, PoseInterpolation interpolation,
                                      bool include_last_pose) {
  std::vector<SE3d> control;
  if (poses.empty()) return control;
  // One control point per knot from the first pose to the last (the count, give or take two).
  const double span_knots = NanosToSeconds(poses.back().t - poses.front().t) / knots.spacing_s();
  if (span_knots >= 0.0 && span_knots < 1e9) control.reserve(static_cast<size_t>(span_knots) + 3);
  size_t a = 0;  // index of the bracketing pose before (or at) the knot
  for (int64_t k = 0;; ++k) {
    // Advance to the last pose at or before the knot.
    AdvanceToLastPoseAtOrBefore(poses, knots, k, &a);
    if (knots.CompareKnot(k, poses[a].t) < 0) break;  // knot before the first pose
    if (a + 1 == poses.size()) {
      if (include_last_pose && knots.CompareKnot(k, poses[a].t) == 0) {
        control.push_back(ToSE3(poses[a]));
      }
      break;
    }
    control.push_back(InterpolateControlPoint(knots, k, poses[a], poses[a + 1], interpolation));
  }
  return control;
}

int64_t SampledControlPointCount(absl::Span<const StampedPose> poses, const UniformKnots& knots) {
  // SampleControlPoints stops at the first knot before the first pose or at (or after) the last.
  if (poses.size() < 2 || knots.CompareKnot(0, poses.front().t) < 0) return 0;
  // The first knot at or after the last pose: ceil((t_last - origin) den / num).
  const __int128 offset =
      static_cast<__int128>(poses.back().t - knots.origin()) * knots.denominator();
  __int128 k = offset / knots.numerator();
  if (offset % knots.numerator() != 0 && offset > 0) ++k;
  return static_cast<int64_t>(std::max<__int128>(k, 0));
}

size_t LastPoseAtOrBefore(absl::Span<const StampedPose> poses, const UniformKnots& knots,
                          int64_t k) {
  const auto after = std::partition_point(poses.begin(), poses.end(), [&](const StampedPose& p) {
    return knots.CompareKnot(k, p.t) >= 0;
  });
  return after == poses.begin() ? 0 : static_cast<size_t>(after - poses.begin()) - 1;
}

SE3d InterpolateControlPoint(const UniformKnots& knots, int64_t k, const StampedPose& a,
                             const StampedPose& b, PoseInterpolation interpolation) {
  const double lambda = knots.FractionBetween(k, a.t, b.t);
  const SE3d T_a = ToSE3(a);
  const SE3d T_b = ToSE3(b);
  if (interpolation == PoseInterpolation::kSE3) {
    return ExpSE3(lambda * LogSE3(T_b * T_a.inverse())) * T_a;
  }
  const Eigen::Matrix3d R = T_a.R * ExpSO3(lambda * LogSO3(T_a.R.transpose() * T_b.R));
  return SE3d(R, (1.0 - lambda) * T_a.p + lambda * T_b.p);
}

ControlStepScreen::ControlStepScreen(absl::Span<const StampedPose> poses, const UniformKnots& knots,
                                     double max_step_rad)
    : poses_(poses), knots_(knots) {
  constexpr double kMarginRad = 1e-6;
  constexpr double kLargestScreenedRad = 2.5;
  const double threshold = max_step_rad - kMarginRad;
  threshold_rad_ = threshold > 0.0 && threshold <= kLargestScreenedRad ? threshold : -1.0;
}

double ControlStepScreen::PoseStepBound(size_t k) {
  if (k == cached_k_) return cached_bound_;
  // As in CheckPoseRotationSteps: a quaternion is unit when |q|^2 is within 1e-14 of 1, which
  // moves the rotation matrices it gives, and so the angles, by about 1e-14.
  constexpr double kUnitTolerance = 1e-14;
  const Eigen::Quaterniond& qa = poses_[k].q_GI;
  const Eigen::Quaterniond& qb = poses_[k + 1].q_GI;
  double bound = INFINITY;
  if (std::abs(qa.squaredNorm() - 1.0) < kUnitTolerance &&
      std::abs(qb.squaredNorm() - 1.0) < kUnitTolerance) {
    // The angle theta of q_a^-1 q_b has tan(theta / 2) = |vector part| / |scalar|, and
    // tan(x) >= x: 2 |v| / |w| bounds it from above, within 0.3 % up to 10 deg, without an atan
    // (and without acos of the scalar, which loses half the digits near zero). Near 180 deg the
    // bound grows without limit and the exact measure decides.
    const Eigen::Quaterniond relative = qa.conjugate() * qb;
    const double w = std::abs(relative.w());
    if (w > 0.0) bound = 2.0 * relative.vec().norm() / w;
  }
  cached_k_ = k;
  cached_bound_ = bound;
  return bound;
}

bool ControlStepScreen::ProvenWithin(int64_t j) {
  if (threshold_rad_ < 0.0 || poses_.size() < 2) return false;
  size_t previous = bracket_;
  if (bracket_knot_ != j - 1) previous = LastPoseAtOrBefore(poses_, knots_, j - 1);
  size_t current = previous;
  AdvanceToLastPoseAtOrBefore(poses_, knots_, j, &current);
  bracket_ = current;
  bracket_knot_ = j;
  // Control point j - 1 lies between poses `previous` and previous + 1, control point j between
  // `current` and current + 1: the pose steps from the one to the other bound the step.
  if (current + 1 >= poses_.size()) return false;  // no bracket: not a control point
  double sum = 0.0;
  for (size_t k = previous; k <= current && sum <= threshold_rad_; ++k) sum += PoseStepBound(k);
  return sum <= threshold_rad_;
}

std::vector<StampedPose> StampedControlPoses(const UniformKnots& knots,
                                             absl::Span<const SE3d> control) {
  std::vector<StampedPose> poses(control.size());
  for (size_t j = 0; j < control.size(); ++j) {
    poses[j] = StampedControlPose(knots, static_cast<int64_t>(j), control[j]);
  }
  return poses;
}

StampedPose StampedControlPose(const UniformKnots& knots, int64_t j, const SE3d& control) {
  StampedPose pose;
  pose.t = knots.KnotFloor(j);
  pose.q_GI = Eigen::Quaterniond(control.R).normalized();
  pose.p_GI = control.p;
  return pose;
}

}  // namespace visim
