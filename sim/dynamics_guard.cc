#include "sim/dynamics_guard.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "base/status_macros.h"

namespace visim {
namespace {

constexpr double kDefaultGyroRange = 2000.0 * M_PI / 180.0;  // rad/s
constexpr double kDefaultAccelRange = 16.0 * 9.80665;        // m/s^2

// The platforms' limits. A handheld rig (walking, turning by hand), an aggressive multirotor,
// a road car; values are generous plausibility bounds, not typical values.
DynamicsLimits PlatformLimits(const std::string& platform) {
  DynamicsLimits l;  // custom: today's plausibility bounds
  if (platform == "handheld") {
    l.max_speed_m_s = 3.0;
    l.max_angular_rate_rad_s = 10.0;
    l.max_acceleration_m_s2 = 20.0;
    l.max_angular_acceleration_rad_s2 = 200.0;
  } else if (platform == "mav") {
    l.max_speed_m_s = 25.0;
    l.max_angular_rate_rad_s = 20.0;
    l.max_acceleration_m_s2 = 40.0;
    l.max_angular_acceleration_rad_s2 = 500.0;
  } else if (platform == "car") {
    l.max_speed_m_s = 70.0;
    l.max_angular_rate_rad_s = 3.0;
    l.max_acceleration_m_s2 = 15.0;
    l.max_angular_acceleration_rad_s2 = 50.0;
  }
  return l;
}

// The range of the first saturation process in a noise chain, if any.
std::optional<double> SaturationRange(const std::vector<PluginSpec<NoiseProcess>>& chain) {
  for (const auto& spec : chain) {
    if (spec.type() == "saturation" && spec.config.contains("range")) {
      return spec.config["range"].get<double>();
    }
  }
  return std::nullopt;
}

bool ClipAxes(double range, Eigen::Vector3d* v) {
  bool clipped = false;
  for (int i = 0; i < 3; ++i) {
    const double c = std::clamp((*v)[i], -range, range);
    clipped |= c != (*v)[i];
    (*v)[i] = c;
  }
  return clipped;
}

}  // namespace

DynamicsLimits DynamicsGuardParams::Limits() const {
  DynamicsLimits l = PlatformLimits(platform);
  if (max_speed_m_s) l.max_speed_m_s = *max_speed_m_s;
  if (max_angular_rate_rad_s) l.max_angular_rate_rad_s = *max_angular_rate_rad_s;
  if (max_acceleration_m_s2) l.max_acceleration_m_s2 = *max_acceleration_m_s2;
  if (max_angular_acceleration_rad_s2) {
    l.max_angular_acceleration_rad_s2 = *max_angular_acceleration_rad_s2;
  }
  if (max_jerk_m_s3) l.max_jerk_m_s3 = *max_jerk_m_s3;
  return l;
}

bool ImuSamplesEveryCheckTime(const ImuSampling& imu, TimeNs span_begin, TimeNs check_step) {
  // The IMU's sample k is at first + round(k 1e9 / rate); with a whole number P of nanoseconds a
  // period it is first + k P exactly, so it hits every multiple of P after span_begin once first
  // does, and every check time if P divides the step.
  const double period = 1e9 / imu.rate_hz;
  if (!(period >= 1.0) || period != std::floor(period) || period > 1e12) return false;
  const TimeNs p = static_cast<TimeNs>(period);
  const TimeNs lead = imu.first_sample_time - span_begin;
  return check_step % p == 0 && lead > 0 && lead <= check_step && lead % p == 0;
}

absl::StatusOr<DynamicsGuard> DynamicsGuard::Create(const DynamicsGuardParams& params,
                                                    const std::optional<ImuParams>& imu,
                                                    const Trajectory& trajectory, TimeRange span,
                                                    std::optional<ImuSampling> imu_sampling) {
  DynamicsGuard guard;
  guard.params_ = params;
  FeasibilityOptions options;
  options.range = span;
  options.limits = params.Limits();
  guard.clip_ = params.on_violation == "clip" && imu.has_value();
  if (imu.has_value()) {
    guard.gyro_range_ = params.gyro_range_rad_s.value_or(
        SaturationRange(imu->gyro_noise).value_or(kDefaultGyroRange));
    guard.accel_range_ = params.accel_range_m_s2.value_or(
        SaturationRange(imu->accel_noise).value_or(kDefaultAccelRange));
  }
  // "error" refuses the run before it starts, so it needs the whole report now.
  if (params.on_violation != "error" && imu_sampling.has_value() &&
      ImuSamplesEveryCheckTime(*imu_sampling, span.begin, options.sample_step_ns)) {
    guard.sampler_ = std::make_unique<FeasibilitySampler>(trajectory, options);
    // An error known now still refuses the run before it starts.
    if (!guard.sampler_->control_points_failed()) return guard;
    guard.sampler_.reset();
  }
  guard.report_ = AnalyzeFeasibility(trajectory, options);
  VISIM_RETURN_IF_ERROR(guard.CheckReport());
  return guard;
}

absl::Status DynamicsGuard::FinishSampling() {
  if (sampler_ == nullptr) return absl::OkStatus();
  report_ = std::move(*sampler_).Finish();
  sampler_.reset();
  return CheckReport();
}

absl::Status DynamicsGuard::CheckReport() const {
  if (!report_.ok()) {
    return absl::FailedPreconditionError(absl::StrCat("the trajectory fails the dynamics check: ",
                                                      absl::StrJoin(report_.errors, "; ")));
  }
  if (params_.on_violation == "error" && report_.over_limits()) {
    return absl::FailedPreconditionError(absl::StrCat(
        "the trajectory exceeds the limits of platform \"", params_.platform,
        "\" (dynamics.on_violation = \"error\"): ", absl::StrJoin(report_.warnings, "; ")));
  }
  return absl::OkStatus();
}

void DynamicsGuard::Clip(ImuSample* sample) {
  const bool gyro = ClipAxes(gyro_range_, &sample->wm);
  const bool accel = ClipAxes(accel_range_, &sample->am);
  clipped_samples_ += gyro || accel;
}

std::string DynamicsGuard::ClipWarning(int64_t samples, double share) const {
  if (!clip_ || samples <= 0) return "";
  const double fraction = static_cast<double>(clipped_samples_) / static_cast<double>(samples);
  if (fraction <= share) return "";
  return absl::StrFormat(
      "dynamics.on_violation \"clip\" clipped %.1f %% of the IMU samples (%d of %d) to the "
      "range of %g rad/s and %g m/s^2 per axis: the motion exceeds it, so those measurements "
      "are not the trajectory's",
      100.0 * fraction, clipped_samples_, samples, gyro_range_, accel_range_);
}

nlohmann::json DynamicsGuard::ToJson() const {
  nlohmann::json j = report_.ToJson();
  // Asked for before the run has finished the check it feeds (Simulator::Summary() mid-run).
  if (sampler_ != nullptr) j["pending"] = true;
  j["platform"] = params_.platform;
  j["on_violation"] = params_.on_violation;
  j["over_limits"] = report_.over_limits();
  if (clip_) {
    j["clip"] = {{"gyro_range_rad_s", gyro_range_},
                 {"accel_range_m_s2", accel_range_},
                 {"clipped_samples", clipped_samples_}};
  }
  return j;
}

std::vector<std::string> NoiseChainWarnings(const nlohmann::json& imu_report, double share) {
  std::vector<std::string> warnings;
  const int64_t samples = imu_report.value("samples", int64_t{0});
  for (const char* chain : {"gyro_noise", "accel_noise"}) {
    if (!imu_report.contains(chain)) continue;
    const nlohmann::json& processes = imu_report[chain];
    for (size_t i = 0; i < processes.size(); ++i) {
      const nlohmann::json& own =
          processes[i].contains("warning") ? processes[i]["warning"] : nlohmann::json();
      if (own.is_string()) {
        warnings.push_back(absl::StrFormat("imu.%s[%d] (%s): %s", chain, i,
                                           processes[i].value("type", std::string("?")),
                                           own.get<std::string>()));
      }
      if (samples <= 0) continue;
      const int64_t clipped = processes[i].value("clipped_samples", int64_t{0});
      const double fraction = static_cast<double>(clipped) / static_cast<double>(samples);
      if (fraction <= share) continue;
      warnings.push_back(absl::StrFormat(
          "imu.%s[%d] (%s) clipped %.1f %% of the samples (%d of %d): the motion exceeds the "
          "sensor range; raise the range or check the trajectory",
          chain, i, processes[i].value("type", std::string("?")), 100.0 * fraction, clipped,
          samples));
    }
  }
  return warnings;
}

}  // namespace visim
