#include "trajectory/analytic.h"

#include <cmath>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "plugins/registry.h"

namespace visim {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;

TimeRange RangeOf(double start_s, double duration_s) {
  const TimeNs begin = SecondsToNanos(start_s);
  return TimeRange{begin, begin + SecondsToNanos(duration_s)};
}

// Seconds since the start: an exact integer difference first, then one rounding.
double SecondsSince(TimeNs t, TimeNs start) { return NanosToSeconds(t - start); }

// value, first and second derivative of base + A sin(2 pi tau / P + phase), per component.
struct Sinusoid3 {
  Eigen::Vector3d x, dx, ddx;
};
Sinusoid3 EvaluateSinusoids(double tau, const Eigen::Vector3d& base,
                            const Eigen::Vector3d& amplitude, const Eigen::Vector3d& period,
                            const Eigen::Vector3d& phase) {
  Sinusoid3 out;
  for (int k = 0; k < 3; ++k) {
    const double omega = kTwoPi / period[k];
    const double s = std::sin(omega * tau + phase[k]), c = std::cos(omega * tau + phase[k]);
    out.x[k] = base[k] + amplitude[k] * s;
    out.dx[k] = amplitude[k] * omega * c;
    out.ddx[k] = -amplitude[k] * omega * omega * s;
  }
  return out;
}

}  // namespace

// ---- circle ----

CircleTrajectory::CircleTrajectory(const Params& params)
    : params_(params),
      range_(RangeOf(params.start_time_s, params.duration_s)),
      rate_((params.clockwise ? -1.0 : 1.0) * kTwoPi / params.period_s) {}

absl::StatusOr<std::unique_ptr<CircleTrajectory>> CircleTrajectory::Create(const Params& params) {
  return std::unique_ptr<CircleTrajectory>(new CircleTrajectory(params));
}

bool CircleTrajectory::Evaluate(TimeNs t, Derivatives order, Kinematics* out) const {
  if (!range_.Contains(t)) return false;
  const double tau = SecondsSince(t, range_.begin);
  const double angle = params_.start_angle_rad + rate_ * tau;
  const double c = std::cos(angle), s = std::sin(angle);
  const double r = params_.radius_m;
  out->p_GI = params_.center + Eigen::Vector3d(r * c, r * s, params_.climb_rate_m_s * tau);
  // Heading = direction of the horizontal velocity, a quarter turn ahead of the radius:
  // yaw = angle + pi/2 (counter-clockwise) or angle - pi/2 (clockwise).
  const double sign = rate_ > 0.0 ? 1.0 : -1.0;
  const double cos_yaw = -sign * s, sin_yaw = sign * c;
  out->R_GI << cos_yaw, -sin_yaw, 0.0, sin_yaw, cos_yaw, 0.0, 0.0, 0.0, 1.0;
  if (order == Derivatives::kPose) return true;
  out->w_I = Eigen::Vector3d(0.0, 0.0, rate_);
  out->v_G = Eigen::Vector3d(-r * rate_ * s, r * rate_ * c, params_.climb_rate_m_s);
  if (order == Derivatives::kVelocity) return true;
  out->alpha_I.setZero();
  out->a_G = Eigen::Vector3d(-r * rate_ * rate_ * c, -r * rate_ * rate_ * s, 0.0);
  return true;
}

// ---- lissajous ----

LissajousTrajectory::LissajousTrajectory(const Params& params)
    : params_(params), range_(RangeOf(params.start_time_s, params.duration_s)) {}

absl::StatusOr<std::unique_ptr<LissajousTrajectory>> LissajousTrajectory::Create(
    const Params& params) {
  return std::unique_ptr<LissajousTrajectory>(new LissajousTrajectory(params));
}

bool LissajousTrajectory::Evaluate(TimeNs t, Derivatives order, Kinematics* out) const {
  if (!range_.Contains(t)) return false;
  const double tau = SecondsSince(t, range_.begin);
  const Sinusoid3 p = EvaluateSinusoids(tau, params_.center, params_.amplitude_m, params_.period_s,
                                        params_.phase_rad);
  const Sinusoid3 e = EvaluateSinusoids(tau, params_.angle_base_rad, params_.angle_amplitude_rad,
                                        params_.angle_period_s, params_.angle_phase_rad);
  // ZYX Euler angles: roll phi about x, pitch theta about y, yaw psi about z.
  const double sf = std::sin(e.x[0]), cf = std::cos(e.x[0]);
  const double st = std::sin(e.x[1]), ct = std::cos(e.x[1]);
  const double sp = std::sin(e.x[2]), cp = std::cos(e.x[2]);
  out->R_GI << cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf,  //
      sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf,           //
      -st, ct * sf, ct * cf;
  out->p_GI = p.x;
  if (order == Derivatives::kPose) return true;
  const double df = e.dx[0], dt = e.dx[1], dp = e.dx[2];
  // Body rates of R = Rz(psi) Ry(theta) Rx(phi).
  out->w_I = Eigen::Vector3d(df - dp * st, dt * cf + dp * ct * sf, -dt * sf + dp * ct * cf);
  out->v_G = p.dx;
  if (order == Derivatives::kVelocity) return true;
  const double ddf = e.ddx[0], ddt = e.ddx[1], ddp = e.ddx[2];
  // Time derivative of the body rates above.
  out->alpha_I = Eigen::Vector3d(
      ddf - ddp * st - dp * dt * ct,
      ddt * cf - dt * df * sf + ddp * ct * sf - dp * dt * st * sf + dp * df * ct * cf,
      -ddt * sf - dt * df * cf + ddp * ct * cf - dp * dt * st * cf - dp * df * ct * sf);
  out->a_G = p.ddx;
  return true;
}

// ---- static ----

void StaticParams::Validate(const std::string& path, ConfigErrors* errors) const {
  const double norm = orientation_xyzw.norm();
  if (std::abs(norm - 1.0) > 1e-3) {
    errors->Add(JoinPath(path, "orientation_xyzw"),
                absl::StrCat("quaternion norm ", norm, " is off unit by more than 1e-3"));
  }
}

absl::StatusOr<std::unique_ptr<StaticTrajectory>> StaticTrajectory::Create(const Params& params) {
  std::unique_ptr<StaticTrajectory> out(new StaticTrajectory());
  out->range_ = RangeOf(params.start_time_s, params.duration_s);
  const Eigen::Vector4d q = params.orientation_xyzw.normalized();
  out->R_GI_ = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).toRotationMatrix();
  out->p_GI_ = params.position;
  return out;
}

bool StaticTrajectory::Evaluate(TimeNs t, Derivatives order, Kinematics* out) const {
  if (!range_.Contains(t)) return false;
  out->R_GI = R_GI_;
  out->p_GI = p_GI_;
  if (order == Derivatives::kPose) return true;
  out->w_I.setZero();
  out->v_G.setZero();
  if (order == Derivatives::kVelocity) return true;
  out->alpha_I.setZero();
  out->a_G.setZero();
  return true;
}

}  // namespace visim

VISIM_REGISTER_PLUGIN(visim::Trajectory, visim::CircleTrajectory, "circle",
                      "analytic circle or helix, body x along the heading, z up");
VISIM_REGISTER_PLUGIN(visim::Trajectory, visim::LissajousTrajectory, "lissajous",
                      "analytic 3D Lissajous curve with oscillating roll, pitch and yaw");
VISIM_REGISTER_PLUGIN(visim::Trajectory, visim::StaticTrajectory, "static", "one fixed pose");
