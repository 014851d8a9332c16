#ifndef VISIM_SIM_DYNAMICS_GUARD_H_
#define VISIM_SIM_DYNAMICS_GUARD_H_

// The dynamics guard every simulation runs: the feasibility check (trajectory/feasibility.h) on
// the span actually simulated, against the limits of a platform, and what to do when the
// trajectory exceeds them (warn, refuse, or clip the IMU measurements to the sensor's range).
//
//   "dynamics": {"platform": "mav", "on_violation": "warn", "max_acceleration_m_s2": 40}

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "imu/imu.h"
#include "nlohmann/json.hpp"
#include "plugins/params.h"
#include "trajectory/feasibility.h"
#include "trajectory/trajectory.h"

namespace visim {

struct DynamicsGuardParams {
  std::string platform = "custom";
  std::string on_violation = "warn";
  // Each overrides the platform's value.
  std::optional<double> max_speed_m_s;
  std::optional<double> max_angular_rate_rad_s;
  std::optional<double> max_acceleration_m_s2;
  std::optional<double> max_angular_acceleration_rad_s2;
  std::optional<double> max_jerk_m_s3;
  // The IMU's measurement range for on_violation = "clip"; default a saturation process's range
  // in the IMU's noise chain, else 2000 deg/s and 16 g (a common MEMS range).
  std::optional<double> gyro_range_rad_s;
  std::optional<double> accel_range_m_s2;

  template <typename V>
  void Fields(V& v) {
    v("platform", platform,
      Field()
          .OneOf({"custom", "handheld", "mav", "car"})
          .Doc("limit preset; custom: 15 rad/s and 50 m/s^2 only (see README)"));
    v("on_violation", on_violation,
      Field()
          .OneOf({"warn", "error", "clip"})
          .Doc("over a limit: warn on stderr, refuse the run, or clip the IMU measurements to the "
               "sensor range (with a count)"));
    v("max_speed_m_s", max_speed_m_s, Field().Positive());
    v("max_angular_rate_rad_s", max_angular_rate_rad_s, Field().Positive());
    v("max_acceleration_m_s2", max_acceleration_m_s2,
      Field().Positive().Doc("kinematic acceleration, gravity not included"));
    v("max_angular_acceleration_rad_s2", max_angular_acceleration_rad_s2, Field().Positive());
    v("max_jerk_m_s3", max_jerk_m_s3, Field().Positive());
    v("gyro_range_rad_s", gyro_range_rad_s, Field().Positive().Doc("clip: gyro range per axis"));
    v("accel_range_m_s2", accel_range_m_s2,
      Field().Positive().Doc("clip: accelerometer range per axis (specific force)"));
  }

  // The platform's limits with the explicit values applied.
  DynamicsLimits Limits() const;
};

// When an IMU stream samples the trajectory: its rate and its first sample.
struct ImuSampling {
  double rate_hz = 0.0;
  TimeNs first_sample_time = 0;
};

// Whether that stream's samples include every time the check samples after span_begin (every
// check_step): true when the IMU's period is a whole number of ns dividing the step (200, 400,
// 800, 1000 Hz... for 5 ms; not 300 or 600 Hz) and its first sample is on the grid.
bool ImuSamplesEveryCheckTime(const ImuSampling& imu, TimeNs span_begin, TimeNs check_step);

class DynamicsGuard {
 public:
  // Checks `trajectory` over `span`. FailedPrecondition when on_violation is "error" and a limit
  // is exceeded, or when the feasibility check finds an error (naming every one).
  //
  // With `imu_sampling` whose samples include the check's times (and on_violation not "error",
  // which must refuse the run before it starts), the sampling is left to the run instead: the
  // IMU hands its kinematics to sampler(), and FinishSampling() completes the report (the same
  // report, without evaluating the trajectory a second time at those times) and returns these
  // errors. The control points' check still fails here.
  static absl::StatusOr<DynamicsGuard> Create(const DynamicsGuardParams& params,
                                              const std::optional<ImuParams>& imu,
                                              const Trajectory& trajectory, TimeRange span,
                                              std::optional<ImuSampling> imu_sampling = {});

  // The check's sampler while the run feeds it, else null.
  KinematicsObserver* sampler() { return sampler_.get(); }
  // The sampling left to the run has stopped at an error; FinishSampling() returns it.
  bool sampling_failed() const { return sampler_ != nullptr && sampler_->sampling_failed(); }
  // Completes a check left to the run (a no-op otherwise): evaluates what the run did not offer
  // and returns the errors Create() would have.
  absl::Status FinishSampling();

  // Complete once Create() (or, with the sampling left to the run, FinishSampling()) has
  // returned; until then ToJson() marks it "pending".
  const FeasibilityReport& report() const { return report_; }
  bool clips() const { return clip_; }
  // Clips one sample's measurements to the IMU range (on_violation = "clip"), counting it.
  void Clip(ImuSample* sample);
  // One line per quantity over its limit.
  const std::vector<std::string>& warnings() const { return report_.warnings; }
  // With on_violation "clip", a warning if more than `share` of the run's `samples` were clipped
  // (as NoiseChainWarnings says of a saturation process); else empty.
  std::string ClipWarning(int64_t samples, double share = 0.01) const;
  // The "feasibility" block of summary.json.
  nlohmann::json ToJson() const;

 private:
  absl::Status CheckReport() const;

  DynamicsGuardParams params_;
  FeasibilityReport report_;
  std::unique_ptr<FeasibilitySampler> sampler_;
  bool clip_ = false;
  double gyro_range_ = 0.0, accel_range_ = 0.0;
  int64_t clipped_samples_ = 0;
};

// Warnings of the noise processes, from Imu::Report(): each process's own ("warning" in its
// report, e.g. a white noise given no density), and one for a process that clipped more than
// `share` of the samples (a saturation range below the motion); each with the process's path.
std::vector<std::string> NoiseChainWarnings(const nlohmann::json& imu_report, double share = 0.01);

}  // namespace visim

#endif  // VISIM_SIM_DYNAMICS_GUARD_H_
