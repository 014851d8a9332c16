#include "trajectory/feasibility.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_replace.h"
#include "base/decimals_above.h"
#include "trajectory/control_points.h"
#include "trajectory/lie.h"

namespace visim {
namespace {

constexpr size_t kSamplingBlock = 256;  // times per EvaluateSorted call

// Tracks one quantity's peak and its samples over the limit.
void ObservePeak(double value, TimeNs t, DynamicsPeak* peak) {
  if (value > peak->peak) {
    peak->peak = value;
    peak->peak_t = t;
  }
  if (value > peak->limit) {
    if (peak->samples_over == 0) peak->first_over_t = t;
    ++peak->samples_over;
  }
}

// What to check when a quantity is over its limit.
const char* Advice(const std::string& name) {
  if (name == "acceleration" || name == "jerk" || name == "speed") {
    return "check the input poses for jumps (a teleport) or use a larger knot spacing";
  }
  return "check the input for fast spins or rotation jumps, or the platform's limits";
}

double Finite(double v) { return std::isfinite(v) ? v : 0.0; }

}  // namespace

nlohmann::json DynamicsPeak::ToJson() const {
  nlohmann::json j = {{"peak", peak}, {"peak_t_ns", peak_t}, {"samples_over", samples_over}};
  j["limit"] = std::isfinite(limit) ? nlohmann::json(limit) : nlohmann::json();
  if (samples_over > 0) j["first_over_t_ns"] = first_over_t;
  return j;
}

bool FeasibilityReport::over_limits() const {
  return std::any_of(peaks.begin(), peaks.end(),
                     [](const DynamicsPeak& p) { return p.samples_over > 0; });
}

namespace {

// The time-sorted poses with range.begin <= t <= range.end.
absl::Span<const StampedPose> PosesWithin(absl::Span<const StampedPose> poses,
                                          const TimeRange& range) {
  const auto first = std::lower_bound(poses.begin(), poses.end(), range.begin,
                                      [](const StampedPose& p, TimeNs t) { return p.t < t; });
  const auto last = std::upper_bound(first, poses.end(), range.end,
                                     [](TimeNs t, const StampedPose& p) { return t < p.t; });
  return poses.subspan(first - poses.begin(), last - first);
}

}  // namespace

FeasibilitySampler::FeasibilitySampler(const Trajectory& trajectory,
                                       const FeasibilityOptions& options)
    : trajectory_(trajectory),
      range_(options.range.value_or(trajectory.valid_range())),
      step_(std::max<TimeNs>(1, options.sample_step_ns)),
      next_(range_.begin),
      block_(kSamplingBlock) {
  block_times_.reserve(kSamplingBlock);
  report_.begin = range_.begin;
  report_.end = range_.end;
  report_.duration_s = NanosToReportSeconds(range_.duration());
  const DynamicsLimits& limits = options.limits;
  report_.peaks = {
      {"speed", "m/s", 0.0, range_.begin, limits.max_speed_m_s},
      {"angular_rate", "rad/s", 0.0, range_.begin, limits.max_angular_rate_rad_s},
      {"acceleration", "m/s^2", 0.0, range_.begin, limits.max_acceleration_m_s2},
      {"angular_acceleration", "rad/s^2", 0.0, range_.begin,
       limits.max_angular_acceleration_rad_s2},
      {"jerk", "m/s^3", 0.0, range_.begin, limits.max_jerk_m_s3},
  };
  CheckControlPoints(
      trajectory.ControlRotationBoundRad().value_or(options.max_control_point_rotation_rad));
}

void FeasibilitySampler::CheckControlPoints(double max_step_rad) {
  const Trajectory::ControlPoseWindow window = trajectory_.ControlPosesShaping(range_);
  report_.control_point_count = window.total;
  const absl::Span<const StampedPose> shaping = window.poses;
  for (size_t j = 1; j < shaping.size(); ++j) {
    report_.max_control_point_rotation_rad =
        std::max(report_.max_control_point_rotation_rad,
                 RotationAngleBetween(shaping[j - 1].q_GI.toRotationMatrix(),
                                      shaping[j].q_GI.toRotationMatrix()));
  }
  // The same check the spline constructions run, for models that do not run it themselves. It
  // compares the same angles as the loop above with ">", so it can only fail if their maximum is
  // over the bound (and then it names the first step over it).
  if (report_.max_control_point_rotation_rad > max_step_rad) {
    const absl::Status steps = CheckPoseRotationSteps(shaping, max_step_rad, "", window.first);
    if (!steps.ok()) control_point_error_ = absl::StrCat("control points: ", steps.message());
  }
}

void FeasibilitySampler::Observe(absl::Span<const TimeNs> times, const Kinematics* kinematics) {
  for (size_t i = 0; i < times.size() && !finished_sampling_; ++i) {
    if (times[i] < next_) continue;
    if (times[i] > next_) EvaluateGridBefore(times[i]);
    if (!finished_sampling_ && times[i] == next_) Sample(kinematics[i]);
  }
}

void FeasibilitySampler::Advance() {
  if (next_ == range_.end) {
    finished_sampling_ = true;
  } else {
    next_ = std::min(next_ + step_, range_.end);
  }
}

void FeasibilitySampler::EvaluateGridBefore(TimeNs limit) {
  // A block of grid times at a time (EvaluateSorted: the spline's batched kernel).
  std::vector<TimeNs>& times = block_times_;
  std::vector<Kinematics>& block = block_;
  while (!finished_sampling_ && next_ < limit) {
    times.clear();
    TimeNs t = next_;
    for (bool last = false; times.size() < kSamplingBlock && t < limit && !last;) {
      times.push_back(t);
      last = t == range_.end;
      t = std::min(t + step_, range_.end);
    }
    size_t valid = times.size();
    if (!trajectory_.EvaluateSorted(times, Derivatives::kAcceleration, block.data())) {
      // Find the first time that fails, one at a time.
      for (valid = 0; valid < times.size(); ++valid) {
        if (!trajectory_.Evaluate(times[valid], Derivatives::kAcceleration, &block[valid])) break;
      }
    }
    for (size_t b = 0; b < times.size() && !finished_sampling_; ++b) {
      if (b == valid) {
        report_.errors.push_back(
            absl::StrFormat("evaluation failed at t = %d ns inside the range", times[b]));
        finished_sampling_ = true;
        break;
      }
      Sample(block[b]);
    }
  }
}

void FeasibilitySampler::Sample(const Kinematics& k) {
  const TimeNs t = next_;
  if (!(k.R_GI.allFinite() && k.p_GI.allFinite() && k.w_I.allFinite() && k.v_G.allFinite() &&
        k.alpha_I.allFinite() && k.a_G.allFinite())) {
    report_.errors.push_back(
        absl::StrFormat("non-finite kinematics at t = %.9f s", NanosToSeconds(t)));
    finished_sampling_ = true;
    return;
  }
  ++report_.samples;
  ObservePeak(k.v_G.norm(), t, &report_.peaks[0]);
  ObservePeak(k.w_I.norm(), t, &report_.peaks[1]);
  ObservePeak(k.a_G.norm(), t, &report_.peaks[2]);
  ObservePeak(k.alpha_I.norm(), t, &report_.peaks[3]);
  if (have_previous_) {
    report_.path_length_m += (k.p_GI - previous_p_GI_).norm();
    if (t > previous_t_) {
      ObservePeak((k.a_G - previous_a_G_).norm() / NanosToSeconds(t - previous_t_), t,
                  &report_.peaks[4]);
    }
  }
  previous_p_GI_ = k.p_GI;
  previous_a_G_ = k.a_G;
  previous_t_ = t;
  have_previous_ = true;
  Advance();
}

FeasibilityReport FeasibilitySampler::Finish() && {
  EvaluateGridBefore(std::numeric_limits<TimeNs>::max());
  FeasibilityReport report = std::move(report_);
  report.max_speed_m_s = report.peaks[0].peak;
  report.max_angular_rate_rad_s = report.peaks[1].peak;
  report.max_acceleration_m_s2 = report.peaks[2].peak;
  report.max_angular_acceleration_rad_s2 = report.peaks[3].peak;
  report.max_jerk_m_s3 = report.peaks[4].peak;
  if (!control_point_error_.empty()) report.errors.push_back(control_point_error_);

  for (const DynamicsPeak& p : report.peaks) {
    if (p.samples_over == 0) continue;
    // The limit as configured, the peak with the decimals it takes to show it above.
    report.warnings.push_back(absl::StrFormat(
        "implausible %s %.*f %s at t = %.6f s (limit %s; %d of %d samples over it, the first "
        "at t = %.6f s): %s",
        absl::StrReplaceAll(p.name, {{"_", " "}}), DecimalsAbove(p.peak, p.limit), p.peak, p.unit,
        NanosToSeconds(p.peak_t), absl::StrCat(p.limit), p.samples_over, report.samples,
        NanosToSeconds(p.first_over_t), Advice(p.name)));
  }

  const absl::Span<const StampedPose> source = trajectory_.SourcePoses();
  if (!source.empty()) {
    report.fit = ComputeFitResidual(trajectory_, PosesWithin(source, range_));
  }
  return report;
}

FeasibilityReport AnalyzeFeasibility(const Trajectory& trajectory,
                                     const FeasibilityOptions& options) {
  return FeasibilitySampler(trajectory, options).Finish();
}

nlohmann::json FeasibilityReport::ToJson() const {
  nlohmann::json peak_json = nlohmann::json::object();
  for (const DynamicsPeak& p : peaks) peak_json[p.name] = p.ToJson();
  nlohmann::json j = {
      {"begin_ns", begin},
      {"end_ns", end},
      {"duration_s", duration_s},
      {"samples", samples},
      {"path_length_m", path_length_m},
      {"max_speed_m_s", max_speed_m_s},
      {"max_angular_rate_rad_s", max_angular_rate_rad_s},
      {"max_acceleration_m_s2", max_acceleration_m_s2},
      {"max_angular_acceleration_rad_s2", max_angular_acceleration_rad_s2},
      {"max_jerk_m_s3", Finite(max_jerk_m_s3)},
      {"peaks", peak_json},
      {"control_point_count", control_point_count},
      {"max_control_point_rotation_rad", max_control_point_rotation_rad},
      {"errors", errors},
      {"warnings", warnings},
      {"ok", ok()},
  };
  if (fit.has_value()) {
    j["fit"] = fit->ToJson();
    j["fit"].erase("iterations");  // a residual, not a fit: trajectory_build reports those
  }
  return j;
}

}  // namespace visim
