#include "eval/test/synthetic.h"

#include <cmath>
#include <cstdio>

namespace visim::eval::testing {

std::vector<StampedPose> MakeHelix(int n, TimeNs dt, TimeNs t0) {
  std::vector<StampedPose> poses(n);
  for (int i = 0; i < n; ++i) {
    const double s = 1e-9 * static_cast<double>(i * dt);
    StampedPose& pose = poses[i];
    pose.t = t0 + i * dt;
    pose.p_GI = Eigen::Vector3d(5.0 * std::cos(0.3 * s) + 0.5 * s, 4.0 * std::sin(0.3 * s),
                                1.5 * std::sin(0.7 * s) + 0.1 * s);
    pose.q_GI = Eigen::AngleAxisd(0.3 * s, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(0.2 * std::sin(0.5 * s), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(0.3 * std::cos(0.4 * s), Eigen::Vector3d::UnitX());
  }
  return poses;
}

double Gaussian::Uniform() {
  // 53 random bits into (0, 1): never 0, so log() below is finite.
  return (static_cast<double>(engine_() >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

double Gaussian::Next() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double r = std::sqrt(-2.0 * std::log(Uniform()));
  const double phi = 2.0 * M_PI * Uniform();
  spare_ = r * std::sin(phi);
  has_spare_ = true;
  return r * std::cos(phi);
}

Eigen::Matrix3d Gaussian::Covariance(double min_var, double max_var) {
  const Eigen::Matrix3d Q = RotationFromVector(Next3());
  Eigen::Vector3d eig;
  for (int k = 0; k < 3; ++k) eig(k) = min_var + (max_var - min_var) * Uniform();
  return Q * eig.asDiagonal() * Q.transpose();
}

Eigen::Matrix3d RotationFromVector(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

std::vector<StampedPose> Transform(const std::vector<StampedPose>& poses, const Eigen::Matrix3d& R,
                                   const Eigen::Vector3d& t, double s) {
  std::vector<StampedPose> out = poses;
  const Eigen::Quaterniond q(R);
  for (StampedPose& pose : out) {
    pose.p_GI = s * (R * pose.p_GI) + t;
    pose.q_GI = (q * pose.q_GI).normalized();
  }
  return out;
}

namespace {

void WritePoseColumns(std::FILE* f, const StampedPose& p) {
  std::fprintf(f, "%lld.%09lld %.17g %.17g %.17g %.17g %.17g %.17g %.17g",
               static_cast<long long>(p.t / kNanosPerSecond),
               static_cast<long long>(p.t % kNanosPerSecond), p.p_GI.x(), p.p_GI.y(), p.p_GI.z(),
               p.q_GI.x(), p.q_GI.y(), p.q_GI.z(), p.q_GI.w());
}

void WriteUpper(std::FILE* f, const Eigen::Matrix3d& m) {
  std::fprintf(f, " %.17g %.17g %.17g %.17g %.17g %.17g", m(0, 0), m(0, 1), m(0, 2), m(1, 1),
               m(1, 2), m(2, 2));
}

}  // namespace

void WriteTumFile(const std::string& path, const std::vector<StampedPose>& poses) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  std::fprintf(f, "# t x y z qx qy qz qw\n");
  for (const StampedPose& p : poses) {
    WritePoseColumns(f, p);
    std::fprintf(f, "\n");
  }
  std::fclose(f);
}

void WriteOpenVinsPathFile(const std::string& path, const EvalTrajectory& trajectory) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  std::fprintf(f,
               "# timestamp(s) tx ty tz qx qy qz qw Pr11 Pr12 Pr13 Pr22 Pr23 Pr33 Pt11 Pt12 Pt13 "
               "Pt22 Pt23 Pt33\n");
  for (size_t i = 0; i < trajectory.poses.size(); ++i) {
    WritePoseColumns(f, trajectory.poses[i]);
    if (trajectory.has_covariance()) {
      WriteUpper(f, trajectory.cov_orientation[i]);
      WriteUpper(f, trajectory.cov_position[i]);
    }
    std::fprintf(f, "\n");
  }
  std::fclose(f);
}

}  // namespace visim::eval::testing
