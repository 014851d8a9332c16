#include "trajectory/feasibility.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_replace.h"
#include "trajectory/control_points.h"
#include "trajectory/lie.h"

namespace visim {
namespace {

// Tracks one quantity's peak and its samples over the limit.
void Observe(double value, TimeNs t, DynamicsPeak* peak) {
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

FeasibilityReport AnalyzeFeasibility(const Trajectory& trajectory,
                                     const FeasibilityOptions& options) {
  FeasibilityReport report;
  const TimeRange range = options.range.value_or(trajectory.valid_range());
  report.begin = range.begin;
  report.end = range.end;
  report.duration_s = NanosToReportSeconds(range.duration());
  const DynamicsLimits& limits = options.limits;
  report.peaks = {
      {"speed", "m/s", 0.0, range.begin, limits.max_speed_m_s},
      {"angular_rate", "rad/s", 0.0, range.begin, limits.max_angular_rate_rad_s},
      {"acceleration", "m/s^2", 0.0, range.begin, limits.max_acceleration_m_s2},
      {"angular_acceleration", "rad/s^2", 0.0, range.begin, limits.max_angular_acceleration_rad_s2},
      {"jerk", "m/s^3", 0.0, range.begin, limits.max_jerk_m_s3},
  };
  DynamicsPeak& speed = report.peaks[0];
  DynamicsPeak& rate = report.peaks[1];
  DynamicsPeak& acceleration = report.peaks[2];
  DynamicsPeak& angular_acceleration = report.peaks[3];
  DynamicsPeak& jerk = report.peaks[4];

  // Kinematics on a regular grid (plus the end point), evaluated a block of times at a time
  // (EvaluateSorted: the spline's batched kernel).
  const TimeNs step = std::max<TimeNs>(1, options.sample_step_ns);
  constexpr size_t kBlock = 256;
  std::vector<TimeNs> times;
  std::vector<Kinematics> block(kBlock);
  times.reserve(kBlock);
  Kinematics previous;
  TimeNs previous_t = range.begin;
  bool have_previous = false;
  bool done = false;
  for (TimeNs next = range.begin; !done;) {
    times.clear();
    while (times.size() < kBlock && !done) {
      times.push_back(next);
      done = next == range.end;
      next = std::min(next + step, range.end);
    }
    size_t valid = times.size();
    if (!trajectory.EvaluateSorted(times, Derivatives::kAcceleration, block.data())) {
      // Find the first time that fails, one at a time.
      for (valid = 0; valid < times.size(); ++valid) {
        if (!trajectory.Evaluate(times[valid], Derivatives::kAcceleration, &block[valid])) break;
      }
    }
    bool stop = false;
    for (size_t b = 0; b < times.size(); ++b) {
      const TimeNs t = times[b];
      const Kinematics& k = block[b];
      if (b == valid) {
        report.errors.push_back(
            absl::StrFormat("evaluation failed at t = %d ns inside the range", t));
        stop = true;
        break;
      }
      if (!(k.R_GI.allFinite() && k.p_GI.allFinite() && k.w_I.allFinite() && k.v_G.allFinite() &&
            k.alpha_I.allFinite() && k.a_G.allFinite())) {
        report.errors.push_back(
            absl::StrFormat("non-finite kinematics at t = %.9f s", NanosToSeconds(t)));
        stop = true;
        break;
      }
      ++report.samples;
      Observe(k.v_G.norm(), t, &speed);
      Observe(k.w_I.norm(), t, &rate);
      Observe(k.a_G.norm(), t, &acceleration);
      Observe(k.alpha_I.norm(), t, &angular_acceleration);
      if (have_previous) {
        report.path_length_m += (k.p_GI - previous.p_GI).norm();
        if (t > previous_t) {
          Observe((k.a_G - previous.a_G).norm() / NanosToSeconds(t - previous_t), t, &jerk);
        }
      }
      previous = k;
      previous_t = t;
      have_previous = true;
    }
    if (stop) break;
  }
  report.max_speed_m_s = speed.peak;
  report.max_angular_rate_rad_s = rate.peak;
  report.max_acceleration_m_s2 = acceleration.peak;
  report.max_angular_acceleration_rad_s2 = angular_acceleration.peak;
  report.max_jerk_m_s3 = jerk.peak;

  const Trajectory::ControlPoseWindow window = trajectory.ControlPosesShaping(range);
  report.control_point_count = window.total;
  const absl::Span<const StampedPose> shaping = window.poses;
  for (size_t j = 1; j < shaping.size(); ++j) {
    report.max_control_point_rotation_rad =
        std::max(report.max_control_point_rotation_rad,
                 RotationAngleBetween(shaping[j - 1].q_GI.toRotationMatrix(),
                                      shaping[j].q_GI.toRotationMatrix()));
  }
  // The same check the spline constructions run, for models that do not run it themselves. It
  // compares the same angles as the loop above with ">", so it can only fail if their maximum is
  // over the bound (and then it names the first step over it).
  if (report.max_control_point_rotation_rad > options.max_control_point_rotation_rad) {
    const absl::Status steps =
        CheckPoseRotationSteps(shaping, options.max_control_point_rotation_rad, "", window.first);
    if (!steps.ok()) report.errors.push_back(absl::StrCat("control points: ", steps.message()));
  }

  for (const DynamicsPeak& p : report.peaks) {
    if (p.samples_over == 0) continue;
    report.warnings.push_back(absl::StrFormat(
        "implausible %s %.1f %s at t = %.6f s (limit %.1f; %d of %d samples over it, the first "
        "at t = %.6f s): %s",
        absl::StrReplaceAll(p.name, {{"_", " "}}), p.peak, p.unit, NanosToSeconds(p.peak_t),
        p.limit, p.samples_over, report.samples, NanosToSeconds(p.first_over_t), Advice(p.name)));
  }

  const absl::Span<const StampedPose> source = trajectory.SourcePoses();
  if (!source.empty()) {
    report.fit = ComputeFitResidual(trajectory, PosesWithin(source, range));
  }
  return report;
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
