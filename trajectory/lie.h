#ifndef VISIM_TRAJECTORY_LIE_H_
#define VISIM_TRAJECTORY_LIE_H_

// SO(3) and SE(3): exp, log, hat/vee, adjoints and the left/right Jacobians with their inverses.
//
// Conventions: a rotation vector w is axis * angle; an SE(3) twist is xi = [w; v] (rotation
// first). Exp(w + d) ~= Exp(Jl(w) d) Exp(w) ~= Exp(w) Exp(Jr(w) d). Every closed form has a series
// branch near zero, and the logarithm goes through a quaternion and atan2 so that it stays exact
// up to (and at) an angle of pi; q and -q give the same result.

#include "Eigen/Core"
#include "Eigen/Geometry"

namespace visim {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// A rigid transform: x_A = R * x_B + p for T_AB.
struct SE3d {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();

  SE3d() = default;
  SE3d(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation)
      : R(rotation), p(translation) {}

  SE3d operator*(const SE3d& other) const { return SE3d(R * other.R, R * other.p + p); }
  Eigen::Vector3d operator*(const Eigen::Vector3d& x) const { return R * x + p; }
  SE3d inverse() const {
    const Eigen::Matrix3d Rt = R.transpose();
    return SE3d(Rt, -(Rt * p));
  }
  Eigen::Matrix4d matrix() const {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.topLeftCorner<3, 3>() = R;
    m.topRightCorner<3, 1>() = p;
    return m;
  }
};

// ---- SO(3) ----

// [w]x, the skew-symmetric matrix with Hat(a) * b = a x b.
Eigen::Matrix3d Hat(const Eigen::Vector3d& w);
// Inverse of Hat; reads the skew part (R - R^T) / 2 so it tolerates a non-skew input.
Eigen::Vector3d Vee(const Eigen::Matrix3d& m);

Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& w);
Eigen::Quaterniond ExpQuaternion(const Eigen::Vector3d& w);
// Rotation vector with angle in [0, pi]; q and -q give the same vector. `q` must be unit.
Eigen::Vector3d LogQuaternion(const Eigen::Quaterniond& q);
// Goes through Eigen's quaternion extraction (largest-diagonal branch), so R near pi is fine.
Eigen::Vector3d LogSO3(const Eigen::Matrix3d& R);

Eigen::Matrix3d LeftJacobianSO3(const Eigen::Vector3d& w);
Eigen::Matrix3d RightJacobianSO3(const Eigen::Vector3d& w);
// Defined for angles below 2 pi (singular there).
Eigen::Matrix3d LeftJacobianInverseSO3(const Eigen::Vector3d& w);
Eigen::Matrix3d RightJacobianInverseSO3(const Eigen::Vector3d& w);

// ---- SE(3) ----

// The 4x4 matrix [Hat(w) v; 0 0].
Eigen::Matrix4d HatSE3(const Vector6d& xi);
Vector6d VeeSE3(const Eigen::Matrix4d& m);

SE3d ExpSE3(const Vector6d& xi);
Vector6d LogSE3(const SE3d& T);

// Ad_T with Ad_T xi = Vee(T Hat(xi) T^-1): [R 0; Hat(p) R  R].
Matrix6d AdjointSE3(const SE3d& T);
// ad_xi with ad_xi eta = Vee([Hat(xi), Hat(eta)]): [Hat(w) 0; Hat(v) Hat(w)].
Matrix6d SmallAdjointSE3(const Vector6d& xi);
// Ad_T xi and Ad_{T^-1} xi without forming the 6x6 matrix.
Vector6d AdjointTimes(const SE3d& T, const Vector6d& xi);
Vector6d AdjointInverseTimes(const SE3d& T, const Vector6d& xi);
// ad_a b, the Lie bracket of two twists.
Vector6d LieBracket(const Vector6d& a, const Vector6d& b);

Matrix6d LeftJacobianSE3(const Vector6d& xi);
Matrix6d RightJacobianSE3(const Vector6d& xi);
Matrix6d LeftJacobianInverseSE3(const Vector6d& xi);
Matrix6d RightJacobianInverseSE3(const Vector6d& xi);

// Scalar coefficients of the closed forms above, each with its series near zero, for code that
// builds Exp itself from precomputed parts (the spline hot loops):
// sin(t)/t, (1 - cos t)/t^2, (t - sin t)/t^3.
double SinOverT(double t);
double OneMinusCosOverT2(double t);
double TMinusSinOverT3(double t);

// Angle of the rotation R_a^T R_b in [0, pi] (robust near 0 and pi).
double RotationAngleBetween(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b);

}  // namespace visim

#endif  // VISIM_TRAJECTORY_LIE_H_
