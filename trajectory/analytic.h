#ifndef VISIM_TRAJECTORY_ANALYTIC_H_
#define VISIM_TRAJECTORY_ANALYTIC_H_

// Trajectories with closed-form kinematics: no input file, exact derivatives.
//   circle     a circle or helix, the body's x axis along the horizontal heading, z up
//   lissajous  a 3D Lissajous curve with smoothly oscillating roll, pitch and yaw (the default
//              scene's trajectory: about 1 m/s and well under 1 rad/s, closing after 60 s)
//   static     one fixed pose

#include <array>
#include <memory>
#include <string>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "plugins/params.h"
#include "trajectory/trajectory.h"

namespace visim {

struct CircleParams {
  double start_time_s = 0.0;
  double duration_s = 60.0;
  Eigen::Vector3d center = Eigen::Vector3d(0.0, 0.0, 1.5);
  double radius_m = 3.0;
  double period_s = 20.0;        // one loop; about 0.94 m/s and 0.31 rad/s by default
  bool clockwise = false;        // seen from above
  double climb_rate_m_s = 0.0;   // non-zero makes a helix
  double start_angle_rad = 0.0;  // where on the circle t = start lies (0: +x of the center)

  template <typename V>
  void Fields(V& v) {
    v("start_time_s", start_time_s,
      Field().Range(-kMaxSeconds, kMaxSeconds).Doc("time of the first valid pose [s]"));
    v("duration_s", duration_s, Field().Positive().Max(kMaxSeconds));
    v("center", center, Field().Doc("circle center in G [m]"));
    v("radius_m", radius_m, Field().Positive());
    v("period_s", period_s, Field().Positive().Doc("time for one loop [s]"));
    v("clockwise", clockwise);
    v("climb_rate_m_s", climb_rate_m_s, Field().Doc("vertical speed (helix) [m/s]"));
    v("start_angle_rad", start_angle_rad);
  }
};

class CircleTrajectory : public Trajectory {
 public:
  using Params = CircleParams;
  static absl::StatusOr<std::unique_ptr<CircleTrajectory>> Create(const Params& params);

  TimeRange valid_range() const override { return range_; }
  bool Evaluate(TimeNs t, Derivatives order, Kinematics* out) const override;

 private:
  explicit CircleTrajectory(const Params& params);
  Params params_;
  TimeRange range_;
  double rate_;  // signed angular rate of the position around the center [rad/s]
};

// Each position component and each angle is base + amplitude * sin(2 pi (t - start) / period +
// phase).
struct LissajousParams {
  double start_time_s = 0.0;
  double duration_s = 60.0;
  // Position in G [m]. Periods divide 60 s, so the default path closes on itself after 60 s.
  Eigen::Vector3d center = Eigen::Vector3d(0.0, 0.0, 1.5);
  Eigen::Vector3d amplitude_m = Eigen::Vector3d(4.0, 3.0, 0.3);
  Eigen::Vector3d period_s = Eigen::Vector3d(30.0, 20.0, 4.0);
  Eigen::Vector3d phase_rad = Eigen::Vector3d(0.0, 0.0, 0.0);
  // Orientation R_GI = Rz(yaw) Ry(pitch) Rx(roll), angles [roll, pitch, yaw] [rad].
  Eigen::Vector3d angle_base_rad = Eigen::Vector3d(0.0, 0.0, 0.0);
  Eigen::Vector3d angle_amplitude_rad = Eigen::Vector3d(0.2, 0.25, 0.8);
  Eigen::Vector3d angle_period_s = Eigen::Vector3d(7.5, 10.0, 12.0);
  Eigen::Vector3d angle_phase_rad = Eigen::Vector3d(0.0, 0.0, 0.0);

  template <typename V>
  void Fields(V& v) {
    v("start_time_s", start_time_s, Field().Range(-kMaxSeconds, kMaxSeconds));
    v("duration_s", duration_s, Field().Positive().Max(kMaxSeconds));
    v("center", center, Field().Doc("center of the curve in G [m]"));
    v("amplitude_m", amplitude_m, Field().NonNegative());
    v("period_s", period_s, Field().Positive());
    v("phase_rad", phase_rad);
    v("angle_base_rad", angle_base_rad, Field().Doc("[roll, pitch, yaw] offsets, ZYX Euler"));
    v("angle_amplitude_rad", angle_amplitude_rad, Field().Range(0.0, 1.5));
    v("angle_period_s", angle_period_s, Field().Positive());
    v("angle_phase_rad", angle_phase_rad);
  }
};

class LissajousTrajectory : public Trajectory {
 public:
  using Params = LissajousParams;
  static absl::StatusOr<std::unique_ptr<LissajousTrajectory>> Create(const Params& params);

  TimeRange valid_range() const override { return range_; }
  bool Evaluate(TimeNs t, Derivatives order, Kinematics* out) const override;

 private:
  explicit LissajousTrajectory(const Params& params);
  Params params_;
  TimeRange range_;
};

struct StaticParams {
  double start_time_s = 0.0;
  double duration_s = 60.0;
  Eigen::Vector3d position = Eigen::Vector3d(0.0, 0.0, 1.0);
  Eigen::Vector4d orientation_xyzw = Eigen::Vector4d(0.0, 0.0, 0.0, 1.0);

  template <typename V>
  void Fields(V& v) {
    v("start_time_s", start_time_s, Field().Range(-kMaxSeconds, kMaxSeconds));
    v("duration_s", duration_s, Field().Positive().Max(kMaxSeconds));
    v("position", position, Field().Doc("p_GI [m]"));
    v("orientation_xyzw", orientation_xyzw, Field().Doc("Hamilton quaternion of R_GI, x y z w"));
  }
  void Validate(const std::string& path, ConfigErrors* errors) const;
};

class StaticTrajectory : public Trajectory {
 public:
  using Params = StaticParams;
  static absl::StatusOr<std::unique_ptr<StaticTrajectory>> Create(const Params& params);

  TimeRange valid_range() const override { return range_; }
  bool Evaluate(TimeNs t, Derivatives order, Kinematics* out) const override;

 private:
  StaticTrajectory() = default;
  TimeRange range_;
  Eigen::Matrix3d R_GI_;
  Eigen::Vector3d p_GI_;
};

}  // namespace visim

#endif  // VISIM_TRAJECTORY_ANALYTIC_H_
