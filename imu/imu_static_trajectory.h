#ifndef VISIM_IMU_IMU_STATIC_TRAJECTORY_H_
#define VISIM_IMU_IMU_STATIC_TRAJECTORY_H_

// A trajectory that stands still: the input of a static IMU (Allan-variance self-checks, noise
// benchmarks). Not a plugin; tools build it directly.

#include "Eigen/Core"
#include "trajectory/trajectory.h"

namespace visim {

class ImuStaticTrajectory : public Trajectory {
 public:
  ImuStaticTrajectory(TimeRange range, const Eigen::Matrix3d& R_GI = Eigen::Matrix3d::Identity(),
                      const Eigen::Vector3d& p_GI = Eigen::Vector3d::Zero())
      : range_(range) {
    pose_.R_GI = R_GI;
    pose_.p_GI = p_GI;
  }
  TimeRange valid_range() const override { return range_; }
  bool Evaluate(TimeNs t, Derivatives, Kinematics* out) const override {
    if (!range_.Contains(t)) return false;
    *out = pose_;
    return true;
  }

 private:
  TimeRange range_;
  Kinematics pose_;  // velocities and accelerations are zero
};

}  // namespace visim

#endif  // VISIM_IMU_IMU_STATIC_TRAJECTORY_H_
