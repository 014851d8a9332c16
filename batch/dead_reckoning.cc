#include "batch/dead_reckoning.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "batch/number_format.h"
#include "trajectory/decimal_time.h"
#include "trajectory/lie.h"

namespace visim::batch {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

}  // namespace

absl::StatusOr<DeadReckoning> DeadReckon(const std::vector<ImuRecord>& imu,
                                         const std::vector<GroundTruthRecord>& truth,
                                         double window_s, double gravity) {
  if (!(window_s > 0.0)) return absl::InvalidArgumentError("the window must be positive");
  if (imu.size() != truth.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat(imu.size(), " IMU samples but ", truth.size(), " ground-truth rows"));
  }
  for (size_t i = 0; i < imu.size(); ++i) {
    if (imu[i].t != truth[i].t) {
      return absl::InvalidArgumentError(absl::StrCat("IMU sample ", i, " at ", imu[i].t,
                                                     " ns, ground truth at ", truth[i].t, " ns"));
    }
  }
  DeadReckoning out;
  out.window_s = window_s;
  const TimeNs window_ns = SecondsToNanos(window_s);
  const Eigen::Vector3d g(0.0, 0.0, gravity);
  std::vector<double> position, rotation, velocity;
  size_t begin = 0;
  while (begin < imu.size()) {
    size_t end = begin;
    while (end < imu.size() && imu[end].t - imu[begin].t < window_ns) ++end;
    if (end == imu.size()) break;  // the last partial window is not scored
    Eigen::Matrix3d R = truth[begin].q_GI.toRotationMatrix();
    Eigen::Vector3d p = truth[begin].p_GI, v = truth[begin].v_G;
    for (size_t k = begin; k < end; ++k) {
      const double dt = NanosToSeconds(imu[k + 1].t - imu[k].t);
      const Eigen::Vector3d w0 = imu[k].w - truth[k].bias_gyro;
      const Eigen::Vector3d w1 = imu[k + 1].w - truth[k + 1].bias_gyro;
      const Eigen::Vector3d f0 = imu[k].a - truth[k].bias_accel;
      const Eigen::Vector3d f1 = imu[k + 1].a - truth[k + 1].bias_accel;
      const Eigen::Matrix3d R1 = R * ExpSO3(0.5 * (w0 + w1) * dt);
      const Eigen::Vector3d a = 0.5 * (R * f0 + R1 * f1) - g;
      p += v * dt + 0.5 * a * dt * dt;
      v += a * dt;
      R = R1;
    }
    DeadReckoningWindow w;
    w.begin = imu[begin].t;
    w.end = imu[end].t;
    w.position_m = (p - truth[end].p_GI).norm();
    w.rotation_deg = kRadToDeg * RotationAngleBetween(R, truth[end].q_GI.toRotationMatrix());
    w.velocity_m_s = (v - truth[end].v_G).norm();
    out.windows.push_back(w);
    position.push_back(w.position_m);
    rotation.push_back(w.rotation_deg);
    velocity.push_back(w.velocity_m_s);
    begin = end;
  }
  out.position_m = ComputeErrorStats(std::move(position));
  out.rotation_deg = ComputeErrorStats(std::move(rotation));
  out.velocity_m_s = ComputeErrorStats(std::move(velocity));
  return out;
}

std::string DeadReckoningCsv(const DeadReckoning& result, TimeNs t0) {
  std::string csv = "t_begin_s,t_end_s,position_error_m,rotation_error_deg,velocity_error_m_s\n";
  for (const DeadReckoningWindow& w : result.windows) {
    absl::StrAppend(&csv, FormatDecimalSeconds(w.begin - t0), ",", FormatDecimalSeconds(w.end - t0),
                    ",", ExactNumber(w.position_m), ",", ExactNumber(w.rotation_deg), ",",
                    ExactNumber(w.velocity_m_s), "\n");
  }
  return csv;
}

}  // namespace visim::batch
