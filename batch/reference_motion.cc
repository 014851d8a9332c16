#include "batch/reference_motion.h"

#include <cmath>

namespace visim::batch {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;

// Value and first two time derivatives of a channel at tau.
struct Channel3 {
  double x = 0.0, dx = 0.0, ddx = 0.0;
};

Channel3 EvaluateChannel(const MotionChannel& c, double tau) {
  Channel3 out{c.base + c.rate * tau, c.rate, 0.0};
  for (const Sine& s : c.sines) {
    const double omega = kTwoPi * s.frequency_hz;
    const double arg = omega * tau + s.phase_rad;
    out.x += s.amplitude * std::sin(arg);
    out.dx += s.amplitude * omega * std::cos(arg);
    out.ddx -= s.amplitude * omega * omega * std::sin(arg);
  }
  return out;
}

}  // namespace

ReferenceMotion::ReferenceMotion(const ReferenceMotionParams& params)
    : params_(params), range_{0, SecondsToNanos(params.duration_s)} {}

bool ReferenceMotion::Evaluate(TimeNs t, Derivatives order, Kinematics* out) const {
  if (!range_.Contains(t)) return false;
  const double tau = NanosToSeconds(t - range_.begin);
  const Channel3 x = EvaluateChannel(params_.x, tau), y = EvaluateChannel(params_.y, tau),
                 z = EvaluateChannel(params_.z, tau);
  const Channel3 roll = EvaluateChannel(params_.roll, tau),
                 pitch = EvaluateChannel(params_.pitch, tau),
                 yaw = EvaluateChannel(params_.yaw, tau);
  const double r = params_.circle_radius_m;
  const double omega = r == 0.0 ? 0.0 : kTwoPi / params_.circle_period_s;
  const double a = params_.circle_start_angle_rad + omega * tau;
  const double ca = std::cos(a), sa = std::sin(a);

  const double sf = std::sin(roll.x), cf = std::cos(roll.x);
  const double st = std::sin(pitch.x), ct = std::cos(pitch.x);
  const double sp = std::sin(yaw.x), cp = std::cos(yaw.x);
  out->R_GI << cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf,  //
      sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf,           //
      -st, ct * sf, ct * cf;
  out->p_GI = params_.center + Eigen::Vector3d(r * ca + x.x, r * sa + y.x, z.x);
  if (order == Derivatives::kPose) return true;

  // Body rates w_I = E(roll, pitch) * [roll', pitch', yaw'] for R = Rz Ry Rx; the angular
  // acceleration is E * angles'' + E' * angles'.
  Eigen::Matrix3d E;
  E << 1.0, 0.0, -st,    //
      0.0, cf, sf * ct,  //
      0.0, -sf, cf * ct;
  const Eigen::Vector3d rates(roll.dx, pitch.dx, yaw.dx);
  out->w_I = E * rates;
  out->v_G = Eigen::Vector3d(-r * omega * sa + x.dx, r * omega * ca + y.dx, z.dx);
  if (order == Derivatives::kVelocity) return true;

  Eigen::Matrix3d dE;
  dE << 0.0, 0.0, -ct * pitch.dx,                                  //
      0.0, -sf * roll.dx, cf * ct * roll.dx - sf * st * pitch.dx,  //
      0.0, -cf * roll.dx, -sf * ct * roll.dx - cf * st * pitch.dx;
  out->alpha_I = E * Eigen::Vector3d(roll.ddx, pitch.ddx, yaw.ddx) + dE * rates;
  out->a_G =
      Eigen::Vector3d(-r * omega * omega * ca + x.ddx, -r * omega * omega * sa + y.ddx, z.ddx);
  return true;
}

}  // namespace visim::batch
