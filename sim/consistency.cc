#include "sim/consistency.h"

#include <algorithm>
#include <cmath>

#include "Eigen/Geometry"
#include "absl/strings/str_cat.h"
#include "trajectory/lie.h"

namespace visim {
namespace {

struct ImuSample {
  Eigen::Vector3d w_I;
  Eigen::Vector3d f_I;
};

// The integrated state; q is (w, x, y, z) so that RK4 can add and scale it as a vector.
struct State {
  Eigen::Vector4d q;
  Eigen::Vector3d v;
  Eigen::Vector3d p;
};

Eigen::Quaterniond ToQuaternion(const Eigen::Vector4d& q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
}

State Derivative(const State& s, const ImuSample& imu, double gravity) {
  State d;
  const double qw = s.q[0];
  const Eigen::Vector3d qv = s.q.tail<3>();
  // q (x) [0, w] = [-qv . w, qw w + qv x w]
  d.q[0] = -0.5 * qv.dot(imu.w_I);
  d.q.tail<3>() = 0.5 * (qw * imu.w_I + qv.cross(imu.w_I));
  d.v = ToQuaternion(s.q) * imu.f_I - Eigen::Vector3d(0.0, 0.0, gravity);
  d.p = s.v;
  return d;
}

State Add(const State& s, const State& d, double h) {
  return {s.q + h * d.q, s.v + h * d.v, s.p + h * d.p};
}

ImuSample Combine(const ImuSample* s, const double* weights, int n) {
  ImuSample out{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  for (int i = 0; i < n; ++i) {
    out.w_I += weights[i] * s[i].w_I;
    out.f_I += weights[i] * s[i].f_I;
  }
  return out;
}

// The IMU halfway between samples k and k+1 by 4-point Lagrange interpolation.
ImuSample Midpoint(const std::vector<ImuSample>& s, size_t k) {
  static constexpr double kCentered[4] = {-1.0 / 16, 9.0 / 16, 9.0 / 16, -1.0 / 16};
  static constexpr double kLeft[4] = {5.0 / 16, 15.0 / 16, -5.0 / 16, 1.0 / 16};
  static constexpr double kRight[4] = {1.0 / 16, -5.0 / 16, 15.0 / 16, 5.0 / 16};
  if (s.size() < 4) {
    const double linear[2] = {0.5, 0.5};
    return Combine(&s[k], linear, 2);
  }
  if (k == 0) return Combine(&s[0], kLeft, 4);
  if (k + 2 >= s.size()) return Combine(&s[s.size() - 4], kRight, 4);
  return Combine(&s[k - 1], kCentered, 4);
}

}  // namespace

nlohmann::json ConsistencyReport::ToJson() const {
  return {{"imu_rate_hz", imu_rate_hz},
          {"window_s", window_s},
          {"windows", windows.size()},
          {"max_position_error_m", max_position_error_m},
          {"rms_position_error_m", rms_position_error_m},
          {"max_rotation_error_rad", max_rotation_error_rad},
          {"rms_rotation_error_rad", rms_rotation_error_rad},
          {"max_velocity_error_m_s", max_velocity_error_m_s},
          {"integrator", "RK4 on (q, v, p), 4-point Lagrange half-step IMU"}};
}

absl::StatusOr<ConsistencyReport> CheckImuConsistency(const Trajectory& trajectory, TimeRange range,
                                                      double imu_rate_hz, double window_s,
                                                      double gravity) {
  if (!(imu_rate_hz > 0.0) || !(window_s > 0.0)) {
    return absl::InvalidArgumentError("IMU consistency: the rate and the window must be positive");
  }
  if (!(gravity >= 0.0 && gravity <= 100.0)) {
    return absl::InvalidArgumentError("IMU consistency: gravity must be within [0, 100] m/s^2");
  }
  const TimeRange valid = trajectory.valid_range();
  range.begin = std::max(range.begin, valid.begin);
  range.end = std::min(range.end, valid.end);
  const int64_t per_window = std::llround(window_s * imu_rate_hz);
  const double period_ns = 1e9 / imu_rate_hz;
  // Sample k at begin + round(k * period): integer times, no accumulated rounding.
  auto sample_time = [&](int64_t k) {
    return range.begin + static_cast<TimeNs>(std::llround(static_cast<double>(k) * period_ns));
  };
  int64_t last = static_cast<int64_t>(std::floor(NanosToSeconds(range.duration()) * imu_rate_hz));
  while (last > 0 && sample_time(last) > range.end) --last;
  if (per_window < 1 || range.end <= range.begin || last < per_window) {
    return absl::InvalidArgumentError(absl::StrCat(
        "IMU consistency: the range [", NanosToSeconds(range.begin), ", ",
        NanosToSeconds(range.end), "] s is shorter than one window of ", window_s, " s"));
  }

  ConsistencyReport report;
  report.imu_rate_hz = imu_rate_hz;
  report.window_s = window_s;
  std::vector<TimeNs> times;
  std::vector<Kinematics> kin;
  std::vector<ImuSample> imu;
  double sum_p2 = 0.0, sum_r2 = 0.0;
  for (int64_t a = 0; a + per_window <= last; a += per_window) {
    const int64_t b = a + per_window;
    // One extra sample on each side where the range allows, for centered stencils.
    const int64_t lo = std::max<int64_t>(0, a - 1), hi = std::min(last, b + 1);
    times.resize(hi - lo + 1);
    for (int64_t k = lo; k <= hi; ++k) times[k - lo] = sample_time(k);
    kin.resize(times.size());
    if (!trajectory.EvaluateSorted(times, Derivatives::kAcceleration, kin.data())) {
      return absl::InternalError("IMU consistency: the trajectory failed inside its valid range");
    }
    imu.resize(times.size());
    for (size_t i = 0; i < times.size(); ++i) {
      imu[i].w_I = kin[i].w_I;
      imu[i].f_I = kin[i].R_GI.transpose() * (kin[i].a_G + Eigen::Vector3d(0.0, 0.0, gravity));
    }
    const size_t first = a - lo, end = b - lo;
    const Eigen::Quaterniond q0(kin[first].R_GI);
    State s{Eigen::Vector4d(q0.w(), q0.x(), q0.y(), q0.z()), kin[first].v_G, kin[first].p_GI};
    for (size_t k = first; k < end; ++k) {
      const double h = NanosToSeconds(times[k + 1] - times[k]);
      const ImuSample mid = Midpoint(imu, k);
      const State k1 = Derivative(s, imu[k], gravity);
      const State k2 = Derivative(Add(s, k1, 0.5 * h), mid, gravity);
      const State k3 = Derivative(Add(s, k2, 0.5 * h), mid, gravity);
      const State k4 = Derivative(Add(s, k3, h), imu[k + 1], gravity);
      s.q += h / 6.0 * (k1.q + 2.0 * k2.q + 2.0 * k3.q + k4.q);
      s.v += h / 6.0 * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v);
      s.p += h / 6.0 * (k1.p + 2.0 * k2.p + 2.0 * k3.p + k4.p);
      s.q.normalize();
    }
    ConsistencyWindow w;
    w.begin = times[first];
    w.end = times[end];
    w.position_error_m = (s.p - kin[end].p_GI).norm();
    w.velocity_error_m_s = (s.v - kin[end].v_G).norm();
    w.rotation_error_rad =
        RotationAngleBetween(ToQuaternion(s.q).toRotationMatrix(), kin[end].R_GI);
    report.max_position_error_m = std::max(report.max_position_error_m, w.position_error_m);
    report.max_rotation_error_rad = std::max(report.max_rotation_error_rad, w.rotation_error_rad);
    report.max_velocity_error_m_s = std::max(report.max_velocity_error_m_s, w.velocity_error_m_s);
    sum_p2 += w.position_error_m * w.position_error_m;
    sum_r2 += w.rotation_error_rad * w.rotation_error_rad;
    report.windows.push_back(w);
  }
  const double n = static_cast<double>(report.windows.size());
  report.rms_position_error_m = std::sqrt(sum_p2 / n);
  report.rms_rotation_error_rad = std::sqrt(sum_r2 / n);
  return report;
}

}  // namespace visim
