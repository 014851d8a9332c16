#ifndef VISIM_BATCH_REFERENCE_MOTION_H_
#define VISIM_BATCH_REFERENCE_MOTION_H_

// A closed-form motion built from sums of sines, for the reference-motion suite of the report
// (reference_suite.h): enough to mimic a handheld walk, an aggressive MAV, a car, a fast spin or
// hand jitter, with exact angular velocity, acceleration and angular acceleration.
//
//   p_GI(tau) = center + circle(tau) + [x(tau), y(tau), z(tau)]
//   circle    = radius [cos a, sin a, 0], a = start_angle + 2 pi tau / period (absent: radius 0)
//   R_GI(tau) = Rz(yaw(tau)) Ry(pitch(tau)) Rx(roll(tau))      (ZYX Euler angles)
// where tau is the time since the start and every scalar channel is
//   c(tau) = base + rate * tau + sum_i A_i sin(2 pi f_i tau + phase_i).

#include <memory>
#include <vector>

#include "Eigen/Core"
#include "trajectory/trajectory.h"

namespace visim::batch {

struct Sine {
  double amplitude = 0.0;
  double frequency_hz = 0.0;
  double phase_rad = 0.0;
};

// One scalar channel: base + rate * tau + sines.
struct MotionChannel {
  double base = 0.0;
  double rate = 0.0;
  std::vector<Sine> sines;
};

struct ReferenceMotionParams {
  double duration_s = 20.0;
  Eigen::Vector3d center = Eigen::Vector3d(0.0, 0.0, 1.5);
  double circle_radius_m = 0.0;
  double circle_period_s = 10.0;  // negative: clockwise
  double circle_start_angle_rad = 0.0;
  MotionChannel x, y, z;           // added to center + circle [m]
  MotionChannel roll, pitch, yaw;  // [rad]
};

class ReferenceMotion : public Trajectory {
 public:
  explicit ReferenceMotion(const ReferenceMotionParams& params);

  TimeRange valid_range() const override { return range_; }
  bool Evaluate(TimeNs t, Derivatives order, Kinematics* out) const override;

  const ReferenceMotionParams& params() const { return params_; }

 private:
  ReferenceMotionParams params_;
  TimeRange range_;
};

}  // namespace visim::batch

#endif  // VISIM_BATCH_REFERENCE_MOTION_H_
