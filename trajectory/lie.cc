#include "trajectory/lie.h"

#include <cmath>

namespace visim {
namespace {

// The scalar coefficients of the closed forms, each with a series below the angle where the
// closed form loses digits to cancellation. Thresholds: the series' first dropped term is below
// 1e-16 relative there, and the closed form's rounding error above it is below ~1e-12 relative.

}  // namespace

// sin(t) / t
double SinOverT(double t) {
  if (t < 1e-4) {
    const double t2 = t * t;
    return 1.0 - t2 / 6.0 * (1.0 - t2 / 20.0);
  }
  return std::sin(t) / t;
}

// (1 - cos t) / t^2, written as 2 sin^2(t/2) / t^2 so it has no cancellation.
double OneMinusCosOverT2(double t) {
  if (t < 1e-4) {
    const double t2 = t * t;
    return 0.5 - t2 / 24.0 * (1.0 - t2 / 30.0);
  }
  const double s = std::sin(0.5 * t) / t;
  return 2.0 * s * s;
}

// (t - sin t) / t^3
double TMinusSinOverT3(double t) {
  const double t2 = t * t;
  if (t < 0.05) {
    return 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0 - t2 * t2 * t2 / 362880.0;
  }
  return (t - std::sin(t)) / (t2 * t);
}

namespace {

// (1 - (t/2) cot(t/2)) / t^2, the coefficient of Hat(w)^2 in the inverse Jacobians; finite up to
// and including pi (cot(pi/2) = 0), singular at 2 pi.
double InverseJacobianCoefficient(double t) {
  const double t2 = t * t;
  if (t < 0.05) {
    return 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0 + t2 * t2 * t2 / 1209600.0;
  }
  const double half = 0.5 * t;
  return (1.0 - half * std::cos(half) / std::sin(half)) / t2;
}

// (t^2/2 + cos t - 1) / t^4
double SE3CoefficientE(double t) {
  const double t2 = t * t;
  if (t < 0.2) {
    return 1.0 / 24.0 - t2 / 720.0 + t2 * t2 / 40320.0 - t2 * t2 * t2 / 3628800.0;
  }
  return (0.5 * t2 + std::cos(t) - 1.0) / (t2 * t2);
}

// (2t - 3 sin t + t cos t) / (2 t^5)
double SE3CoefficientF(double t) {
  const double t2 = t * t;
  if (t < 0.2) {
    return 1.0 / 120.0 - t2 / 2520.0 + t2 * t2 / 120960.0 - t2 * t2 * t2 / 9979200.0;
  }
  return (2.0 * t - 3.0 * std::sin(t) + t * std::cos(t)) / (2.0 * t2 * t2 * t);
}

// The block Q of the SE(3) left Jacobian that couples rotation into translation (Barfoot's form).
Eigen::Matrix3d SE3JacobianQ(const Eigen::Vector3d& w, const Eigen::Vector3d& v) {
  const double t = w.norm();
  const Eigen::Matrix3d W = Hat(w);
  const Eigen::Matrix3d V = Hat(v);
  const Eigen::Matrix3d WV = W * V;
  const Eigen::Matrix3d VW = V * W;
  const Eigen::Matrix3d WVW = WV * W;
  return 0.5 * V + TMinusSinOverT3(t) * (WV + VW + WVW) +
         SE3CoefficientE(t) * (W * WV + VW * W - 3.0 * WVW) +
         SE3CoefficientF(t) * (WVW * W + W * WVW);
}

}  // namespace

Eigen::Matrix3d Hat(const Eigen::Vector3d& w) {
  Eigen::Matrix3d m;
  m << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return m;
}

Eigen::Vector3d Vee(const Eigen::Matrix3d& m) {
  return 0.5 * Eigen::Vector3d(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1));
}

Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& w) {
  const double t = w.norm();
  const Eigen::Matrix3d W = Hat(w);
  return Eigen::Matrix3d::Identity() + SinOverT(t) * W + OneMinusCosOverT2(t) * (W * W);
}

Eigen::Quaterniond ExpQuaternion(const Eigen::Vector3d& w) {
  const double t = w.norm();
  const double half = 0.5 * t;
  // sin(t/2) / t = SinOverT(t/2) / 2.
  const Eigen::Vector3d xyz = (0.5 * SinOverT(half)) * w;
  return Eigen::Quaterniond(std::cos(half), xyz.x(), xyz.y(), xyz.z());
}

Eigen::Vector3d LogQuaternion(const Eigen::Quaterniond& q_in) {
  // q and -q are the same rotation; the one with w >= 0 has the angle in [0, pi].
  const double sign = q_in.w() < 0.0 ? -1.0 : 1.0;
  const double w = sign * q_in.w();
  const Eigen::Vector3d v = sign * q_in.vec();
  const double n = v.norm();
  // angle = 2 atan2(n, w); the vector is v * angle / n. atan2 stays accurate near pi where
  // acos(w) would not, and near zero a series avoids 0/0.
  double factor;
  if (n < 1e-8) {
    factor = 2.0 / w * (1.0 - n * n / (3.0 * w * w));
  } else {
    factor = 2.0 * std::atan2(n, w) / n;
  }
  return factor * v;
}

Eigen::Vector3d LogSO3(const Eigen::Matrix3d& R) { return LogQuaternion(Eigen::Quaterniond(R)); }

Eigen::Matrix3d LeftJacobianSO3(const Eigen::Vector3d& w) {
  const double t = w.norm();
  const Eigen::Matrix3d W = Hat(w);
  return Eigen::Matrix3d::Identity() + OneMinusCosOverT2(t) * W + TMinusSinOverT3(t) * (W * W);
}

Eigen::Matrix3d RightJacobianSO3(const Eigen::Vector3d& w) { return LeftJacobianSO3(-w); }

Eigen::Matrix3d LeftJacobianInverseSO3(const Eigen::Vector3d& w) {
  const double t = w.norm();
  const Eigen::Matrix3d W = Hat(w);
  return Eigen::Matrix3d::Identity() - 0.5 * W + InverseJacobianCoefficient(t) * (W * W);
}

Eigen::Matrix3d RightJacobianInverseSO3(const Eigen::Vector3d& w) {
  return LeftJacobianInverseSO3(-w);
}

Eigen::Matrix4d HatSE3(const Vector6d& xi) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m.topLeftCorner<3, 3>() = Hat(xi.head<3>());
  m.topRightCorner<3, 1>() = xi.tail<3>();
  return m;
}

Vector6d VeeSE3(const Eigen::Matrix4d& m) {
  Vector6d xi;
  xi.head<3>() = Vee(m.topLeftCorner<3, 3>());
  xi.tail<3>() = m.topRightCorner<3, 1>();
  return xi;
}

SE3d ExpSE3(const Vector6d& xi) {
  const Eigen::Vector3d w = xi.head<3>();
  return SE3d(ExpSO3(w), LeftJacobianSO3(w) * xi.tail<3>());
}

Vector6d LogSE3(const SE3d& T) {
  Vector6d xi;
  const Eigen::Vector3d w = LogSO3(T.R);
  xi.head<3>() = w;
  xi.tail<3>() = LeftJacobianInverseSO3(w) * T.p;
  return xi;
}

Matrix6d AdjointSE3(const SE3d& T) {
  Matrix6d ad = Matrix6d::Zero();
  ad.topLeftCorner<3, 3>() = T.R;
  ad.bottomRightCorner<3, 3>() = T.R;
  ad.bottomLeftCorner<3, 3>() = Hat(T.p) * T.R;
  return ad;
}

Matrix6d SmallAdjointSE3(const Vector6d& xi) {
  Matrix6d ad = Matrix6d::Zero();
  const Eigen::Matrix3d W = Hat(xi.head<3>());
  ad.topLeftCorner<3, 3>() = W;
  ad.bottomRightCorner<3, 3>() = W;
  ad.bottomLeftCorner<3, 3>() = Hat(xi.tail<3>());
  return ad;
}

Vector6d AdjointTimes(const SE3d& T, const Vector6d& xi) {
  Vector6d out;
  const Eigen::Vector3d Rw = T.R * xi.head<3>();
  out.head<3>() = Rw;
  out.tail<3>() = T.R * xi.tail<3>() + T.p.cross(Rw);
  return out;
}

Vector6d AdjointInverseTimes(const SE3d& T, const Vector6d& xi) {
  Vector6d out;
  const Eigen::Vector3d w = xi.head<3>();
  out.head<3>() = T.R.transpose() * w;
  out.tail<3>() = T.R.transpose() * (xi.tail<3>() - T.p.cross(w));
  return out;
}

Vector6d LieBracket(const Vector6d& a, const Vector6d& b) {
  Vector6d out;
  out.head<3>() = a.head<3>().cross(b.head<3>());
  out.tail<3>() = a.head<3>().cross(b.tail<3>()) + a.tail<3>().cross(b.head<3>());
  return out;
}

Matrix6d LeftJacobianSE3(const Vector6d& xi) {
  const Eigen::Matrix3d J = LeftJacobianSO3(xi.head<3>());
  Matrix6d out = Matrix6d::Zero();
  out.topLeftCorner<3, 3>() = J;
  out.bottomRightCorner<3, 3>() = J;
  out.bottomLeftCorner<3, 3>() = SE3JacobianQ(xi.head<3>(), xi.tail<3>());
  return out;
}

Matrix6d RightJacobianSE3(const Vector6d& xi) { return LeftJacobianSE3(-xi); }

Matrix6d LeftJacobianInverseSE3(const Vector6d& xi) {
  const Eigen::Matrix3d Jinv = LeftJacobianInverseSO3(xi.head<3>());
  Matrix6d out = Matrix6d::Zero();
  out.topLeftCorner<3, 3>() = Jinv;
  out.bottomRightCorner<3, 3>() = Jinv;
  out.bottomLeftCorner<3, 3>() = -Jinv * SE3JacobianQ(xi.head<3>(), xi.tail<3>()) * Jinv;
  return out;
}

Matrix6d RightJacobianInverseSE3(const Vector6d& xi) { return LeftJacobianInverseSE3(-xi); }

double RotationAngleBetween(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  return LogSO3(R_a.transpose() * R_b).norm();
}

}  // namespace visim
