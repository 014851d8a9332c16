#ifndef VISIM_EVAL_TEST_SYNTHETIC_H_
#define VISIM_EVAL_TEST_SYNTHETIC_H_

// Synthetic trajectories and noise for the evaluation tests.

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "Eigen/Geometry"
#include "eval/trajectory_io.h"
#include "trajectory/pose_file.h"

namespace visim::eval::testing {

// A smooth 3-D path (a helix with a vertical wobble, spread in all three axes) with an
// orientation that turns about every axis; n poses, dt apart, starting at t0.
std::vector<StampedPose> MakeHelix(int n, TimeNs dt, TimeNs t0 = 1'000'000'000);

// Standard normal samples that are the same on every platform: mt19937_64 (fully specified by
// the standard) through a hand-written Box-Muller transform.
class Gaussian {
 public:
  explicit Gaussian(uint64_t seed) : engine_(seed) {}
  double Next();
  Eigen::Vector3d Next3() { return Eigen::Vector3d(Next(), Next(), Next()); }
  // A random symmetric positive-definite matrix with eigenvalues in [min_var, max_var].
  Eigen::Matrix3d Covariance(double min_var, double max_var);
  double Uniform();

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

// x -> s R x + t on positions, R_GI -> R R_GI.
std::vector<StampedPose> Transform(const std::vector<StampedPose>& poses, const Eigen::Matrix3d& R,
                                   const Eigen::Vector3d& t, double s = 1.0);

Eigen::Matrix3d RotationFromVector(const Eigen::Vector3d& w);

// Writes a TUM file (`t x y z qx qy qz qw`, 9 decimals of seconds, 17 significant digits).
void WriteTumFile(const std::string& path, const std::vector<StampedPose>& poses);
// Writes an OpenVINS path file, with the 12 covariance columns when the trajectory has them.
void WriteOpenVinsPathFile(const std::string& path, const EvalTrajectory& trajectory);

}  // namespace visim::eval::testing

#endif  // VISIM_EVAL_TEST_SYNTHETIC_H_
