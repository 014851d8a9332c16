#ifndef VISIM_TRAJECTORY_BSPLINE_SE3_KERNEL_H_
#define VISIM_TRAJECTORY_BSPLINE_SE3_KERNEL_H_

// The kinematics of one segment of the cumulative cubic B-spline on SE(3) (bspline_se3.h), written
// once over a scalar type T: a double for one sample, simd::Lanes4 for four samples at a time in a
// function compiled for AVX2 (simd/isa.h). Both perform the same IEEE operations in the same order,
// so they give the same bits.
//
// That order is also Eigen's, so these results are the bits the Eigen expressions gave before this
// kernel existed (outputs stayed byte-identical): Eigen 3.4 on SSE2 sums a 3 x 3 matrix row as
// (a0 b0 + a1 b1) + a2 b2 for rows 0 and 1 (two rows per packet) and as a0 b0 + (a1 b1 + a2 b2)
// for row 2 (the scalar remainder), and a transposed matrix's rows (contiguous columns) all the
// first way. RowSum below encodes that; //trajectory:bspline_se3_kernel_test checks it.

#include <cmath>
#include <cstdint>
#include <type_traits>

#include "Eigen/Core"
#include "simd/lanes.h"
#include "simd/sin_cos.h"
#include "trajectory/lie.h"
#include "trajectory/trajectory.h"

// The helpers return lane values by value: none is ever called as a function (each is forced
// inline into the AVX2 or the plain caller), so gcc's warning that a 32-byte vector returned
// without AVX changes the calling convention (-Wpsabi) concerns no real call; the library that
// instantiates the AVX2 copy turns it off.
// Lambdas inside the kernel are forced inline too, so that none is compiled as an out-of-line
// function of the baseline instruction set.
#define VISIM_LANES_LAMBDA __attribute__((always_inline))

namespace visim {
namespace spline_kernel {

// The log of T_{j-1}^-1 T_j and the parts of its exp that do not depend on the scale.
struct Increment {
  Eigen::Vector3d w, v;   // twist
  Eigen::Vector3d w_x_v;  // w x v
  Eigen::Vector3d w_x_w_x_v;
  double theta = 0.0;  // |w|
};

// What one sample needs: its segment's first control point, its three increments and u.
struct SegmentRef {
  const SE3d* control;   // control point i - 1
  const Increment* inc;  // increments i, i + 1, i + 2 (consecutive)
  double u;              // position in the segment, [0, 1]
};

template <typename T>
struct Vec3 {
  T x, y, z;
};

// Row-major: m[r][c].
template <typename T>
struct Mat3 {
  T m[3][3];
};

// One field of every lane's sample: get(ref) for each of the lanes.
template <typename T, typename Get>
VISIM_LANES_INLINE T Gather(const SegmentRef* refs, Get get) {
  if constexpr (std::is_same_v<T, double>) {
    return get(refs[0]);
  } else {
    T out;
    for (int l = 0; l < simd::LaneCount<T>(); ++l) out[l] = get(refs[l]);
    return out;
  }
}

// Row r of a matrix product: a0 b0 + a1 b1 + a2 b2 in Eigen's order (see the file comment).
template <typename T>
VISIM_LANES_INLINE T RowSum(int r, const T& a0, const T& b0, const T& a1, const T& b1, const T& a2,
                            const T& b2) {
  return r < 2 ? (a0 * b0 + a1 * b1) + a2 * b2 : a0 * b0 + (a1 * b1 + a2 * b2);
}

// a * b.
template <typename T>
VISIM_LANES_INLINE Mat3<T> Mul(const Mat3<T>& a, const Mat3<T>& b) {
  Mat3<T> out;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      out.m[r][c] = RowSum(r, a.m[r][0], b.m[0][c], a.m[r][1], b.m[1][c], a.m[r][2], b.m[2][c]);
    }
  }
  return out;
}

// a * x.
template <typename T>
VISIM_LANES_INLINE Vec3<T> Mul(const Mat3<T>& a, const Vec3<T>& x) {
  return {RowSum(0, a.m[0][0], x.x, a.m[0][1], x.y, a.m[0][2], x.z),
          RowSum(1, a.m[1][0], x.x, a.m[1][1], x.y, a.m[1][2], x.z),
          RowSum(2, a.m[2][0], x.x, a.m[2][1], x.y, a.m[2][2], x.z)};
}

// a^T * x (every row summed left to right, see the file comment).
template <typename T>
VISIM_LANES_INLINE Vec3<T> MulTransposed(const Mat3<T>& a, const Vec3<T>& x) {
  return {(a.m[0][0] * x.x + a.m[1][0] * x.y) + a.m[2][0] * x.z,
          (a.m[0][1] * x.x + a.m[1][1] * x.y) + a.m[2][1] * x.z,
          (a.m[0][2] * x.x + a.m[1][2] * x.y) + a.m[2][2] * x.z};
}

template <typename T>
VISIM_LANES_INLINE Vec3<T> Cross(const Vec3<T>& a, const Vec3<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

template <typename T>
VISIM_LANES_INLINE Vec3<T> operator+(const Vec3<T>& a, const Vec3<T>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <typename T>
VISIM_LANES_INLINE Vec3<T> operator-(const Vec3<T>& a, const Vec3<T>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <typename T, typename S>
VISIM_LANES_INLINE Vec3<T> operator*(const S& s, const Vec3<T>& a) {
  return {s * a.x, s * a.y, s * a.z};
}

template <typename T>
struct Pose {
  Mat3<T> R;
  Vec3<T> p;
};

// a * b on SE(3): [R_a R_b, R_a p_b + p_a].
template <typename T>
VISIM_LANES_INLINE Pose<T> Compose(const Pose<T>& a, const Pose<T>& b) {
  return {Mul(a.R, b.R), Mul(a.R, b.p) + a.p};
}

// Where `mask` holds, a, else b.
template <typename T, typename M>
VISIM_LANES_INLINE T Select(const M& mask, const T& a, const T& b) {
  return mask ? a : b;
}

// The three scale functions of exp(beta [w; v]) (below), for phi = beta |w|: sin(phi)/phi,
// (1 - cos phi)/phi^2 and (phi - sin phi)/phi^3, each by its series where the closed form cancels.
template <typename T>
VISIM_LANES_INLINE void ScaleFunctions(const T& phi, T* sin_over, T* one_minus_cos_over,
                                       T* t_minus_sin_over) {
  const T p2 = phi * phi;
  // Below 1e-4 (all three from the series; the closed forms lose digits).
  const auto series_sin = [&]() VISIM_LANES_LAMBDA { return 1.0 - p2 / 6.0 * (1.0 - p2 / 20.0); };
  const auto series_cos = [&]() VISIM_LANES_LAMBDA { return 0.5 - p2 / 24.0 * (1.0 - p2 / 30.0); };
  const auto series_t_minus_sin = [&]() VISIM_LANES_LAMBDA {
    return 1.0 / 6.0 - p2 / 120.0 + p2 * p2 / 5040.0;
  };
  // 1 - cos without cancellation on both sides of pi/2; (phi - sin) by its series below 0.05.
  const auto closed = [&](const T& s, const T& c) VISIM_LANES_LAMBDA {
    *sin_over = s / phi;
    *one_minus_cos_over = Select(c > 0.0, s * s / (1.0 + c), 1.0 - c) / p2;
    *t_minus_sin_over =
        Select(phi < 0.05, 1.0 / 6.0 - p2 / 120.0 + p2 * p2 / 5040.0 - p2 * p2 * p2 / 362880.0,
               (phi - s) / (p2 * phi));
  };
  if constexpr (std::is_same_v<T, double>) {
    if (phi < 1e-4) {
      *sin_over = series_sin();
      *one_minus_cos_over = series_cos();
      *t_minus_sin_over = series_t_minus_sin();
    } else {
      double s, c;
      simd::SinCos(phi, &s, &c);
      closed(s, c);
    }
  } else {
    // Every lane takes both branches (the closed form's divisions by a zero phi give values the
    // selection drops); sin and cos are simd/sin_cos.h's on lanes, the bits of a double's.
    T s, c;
    simd::SinCos(phi, &s, &c);
    closed(s, c);
    const auto small = phi < 1e-4;
    *sin_over = Select(small, series_sin(), *sin_over);
    *one_minus_cos_over = Select(small, series_cos(), *one_minus_cos_over);
    *t_minus_sin_over = Select(small, series_t_minus_sin(), *t_minus_sin_over);
  }
}

// An increment in lanes.
template <typename T>
struct IncrementLanes {
  Vec3<T> w, v, w_x_v, w_x_w_x_v;
  T theta;
};

// The three doubles at field(ref) of every lane's sample. Each lane's pointer is taken once:
// calling field() once per axis instead measured 40 % slower for the whole batched kernel
// (trajectory benchmark, sorted batch 99 -> 136 ns).
template <typename T, typename Field>
VISIM_LANES_INLINE Vec3<T> GatherVec(const SegmentRef* refs, Field field) {
  const double* p[simd::LaneCount<T>()];
  for (int l = 0; l < simd::LaneCount<T>(); ++l) p[l] = field(refs[l]);
  const auto axis = [&](int a) VISIM_LANES_LAMBDA {
    return Gather<T>(refs, [&](const SegmentRef& r) VISIM_LANES_LAMBDA { return p[&r - refs][a]; });
  };
  return {axis(0), axis(1), axis(2)};
}

template <typename T>
VISIM_LANES_INLINE IncrementLanes<T> LoadIncrement(const SegmentRef* refs, int k) {
  IncrementLanes<T> out;
  out.w =
      GatherVec<T>(refs, [k](const SegmentRef& r) VISIM_LANES_LAMBDA { return r.inc[k].w.data(); });
  out.v =
      GatherVec<T>(refs, [k](const SegmentRef& r) VISIM_LANES_LAMBDA { return r.inc[k].v.data(); });
  out.w_x_v = GatherVec<T>(
      refs, [k](const SegmentRef& r) VISIM_LANES_LAMBDA { return r.inc[k].w_x_v.data(); });
  out.w_x_w_x_v = GatherVec<T>(
      refs, [k](const SegmentRef& r) VISIM_LANES_LAMBDA { return r.inc[k].w_x_w_x_v.data(); });
  out.theta =
      Gather<T>(refs, [k](const SegmentRef& r) VISIM_LANES_LAMBDA { return r.inc[k].theta; });
  return out;
}

// exp(beta [w; v]) with R = I + s1 W + s2 W^2 and p = beta v + s2 (w x v) + s3 w x (w x v),
// s1 = beta sin(phi)/phi, s2 = beta^2 (1 - cos phi)/phi^2, s3 = beta^3 (phi - sin phi)/phi^3.
template <typename T>
VISIM_LANES_INLINE Pose<T> ScaledExp(const IncrementLanes<T>& inc, const T& beta) {
  const T phi = beta * inc.theta;
  T sin_over, one_minus_cos_over, t_minus_sin_over;
  ScaleFunctions(phi, &sin_over, &one_minus_cos_over, &t_minus_sin_over);
  const T s1 = beta * sin_over;
  const T s2 = beta * beta * one_minus_cos_over;
  const T s3 = beta * beta * beta * t_minus_sin_over;
  const Vec3<T>& w = inc.w;
  // W^2 = w w^T - |w|^2 I.
  const T theta2 = inc.theta * inc.theta;
  Pose<T> out;
  out.R.m[0][0] = 1.0 + s2 * (w.x * w.x - theta2);
  out.R.m[1][1] = 1.0 + s2 * (w.y * w.y - theta2);
  out.R.m[2][2] = 1.0 + s2 * (w.z * w.z - theta2);
  const T xy = s2 * w.x * w.y, xz = s2 * w.x * w.z, yz = s2 * w.y * w.z;
  out.R.m[0][1] = xy - s1 * w.z;
  out.R.m[1][0] = xy + s1 * w.z;
  out.R.m[0][2] = xz + s1 * w.y;
  out.R.m[2][0] = xz - s1 * w.y;
  out.R.m[1][2] = yz - s1 * w.x;
  out.R.m[2][1] = yz + s1 * w.x;
  out.p = beta * inc.v + s2 * inc.w_x_v + s3 * inc.w_x_w_x_v;
  return out;
}

template <typename T>
VISIM_LANES_INLINE Pose<T> LoadControl(const SegmentRef* refs) {
  Pose<T> out;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      out.R.m[r][c] = Gather<T>(
          refs, [&](const SegmentRef& s) VISIM_LANES_LAMBDA { return s.control->R(r, c); });
    }
  }
  out.p = {
      Gather<T>(refs, [](const SegmentRef& s) VISIM_LANES_LAMBDA { return s.control->p.x(); }),
      Gather<T>(refs, [](const SegmentRef& s) VISIM_LANES_LAMBDA { return s.control->p.y(); }),
      Gather<T>(refs, [](const SegmentRef& s) VISIM_LANES_LAMBDA { return s.control->p.z(); })};
  return out;
}

// Writes lane l of a value to a double.
template <typename T>
VISIM_LANES_INLINE double LaneOf(const T& x, int l) {
  if constexpr (std::is_same_v<T, double>) {
    return x;
  } else {
    return x[l];
  }
}

template <typename T>
VISIM_LANES_INLINE void StoreVec(const Vec3<T>& x, int l, Eigen::Vector3d* out) {
  *out = Eigen::Vector3d(LaneOf(x.x, l), LaneOf(x.y, l), LaneOf(x.z, l));
}

template <typename T>
VISIM_LANES_INLINE void StoreMat(const Mat3<T>& x, int l, Eigen::Matrix3d* out) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) (*out)(r, c) = LaneOf(x.m[r][c], l);
  }
}

// Ad(A^-1) [w; v] = [R^T w; R^T (v - p x w)].
template <typename T>
VISIM_LANES_INLINE void ApplyInverseAdjoint(const Pose<T>& A, const Vec3<T>& w, const Vec3<T>& v,
                                            Vec3<T>* w_out, Vec3<T>* v_out) {
  *w_out = MulTransposed(A.R, w);
  *v_out = MulTransposed(A.R, v - Cross(A.p, w));
}

// The kinematics of simd::LaneCount<T>() samples, refs[l] for lane l, to out[l]; inv_dt is 1 / the
// knot spacing in seconds.
template <typename T>
VISIM_LANES_INLINE void EvaluateSegments(const SegmentRef* refs, double inv_dt, Derivatives order,
                                         Kinematics* const* out) {
  constexpr int kLanes = simd::LaneCount<T>();
  const T u = Gather<T>(refs, [](const SegmentRef& r) VISIM_LANES_LAMBDA { return r.u; });
  const T u2 = u * u, u3 = u2 * u;
  constexpr double kSixth = 1.0 / 6.0;
  const T b0 = kSixth * (5.0 + 3.0 * u - 3.0 * u2 + u3);
  const T b1 = kSixth * (1.0 + 3.0 * u + 3.0 * u2 - 2.0 * u3);
  const T b2 = kSixth * u3;
  const IncrementLanes<T> inc0 = LoadIncrement<T>(refs, 0);
  const IncrementLanes<T> inc1 = LoadIncrement<T>(refs, 1);
  const IncrementLanes<T> inc2 = LoadIncrement<T>(refs, 2);
  const Pose<T> A0 = ScaledExp(inc0, b0);
  const Pose<T> A1 = ScaledExp(inc1, b1);
  const Pose<T> A2 = ScaledExp(inc2, b2);
  const Pose<T> pose = Compose(Compose(Compose(LoadControl<T>(refs), A0), A1), A2);
  for (int l = 0; l < kLanes; ++l) {
    StoreMat(pose.R, l, &out[l]->R_GI);
    StoreVec(pose.p, l, &out[l]->p_GI);
  }
  if (order == Derivatives::kPose) return;

  // Body twist xi = T^-1 dT/dt = [w_I; R^T v_G], accumulated one factor at a time:
  // xi_j = Ad(A_j^-1) xi_{j-1} + b_j' W_j.
  const T d0 = kSixth * inv_dt * (3.0 - 6.0 * u + 3.0 * u2);
  const T d1 = kSixth * inv_dt * (3.0 + 6.0 * u - 6.0 * u2);
  const T d2 = kSixth * inv_dt * (3.0 * u2);
  const Vec3<T> w = d0 * inc0.w, v = d0 * inc0.v;
  Vec3<T> w1, v1, w2, v2;
  ApplyInverseAdjoint(A1, w, v, &w1, &v1);
  w1 = w1 + d1 * inc1.w;
  v1 = v1 + d1 * inc1.v;
  ApplyInverseAdjoint(A2, w1, v1, &w2, &v2);
  w2 = w2 + d2 * inc2.w;
  v2 = v2 + d2 * inc2.v;
  const Vec3<T> v_G = Mul(pose.R, v2);
  for (int l = 0; l < kLanes; ++l) {
    StoreVec(w2, l, &out[l]->w_I);
    StoreVec(v_G, l, &out[l]->v_G);
  }
  if (order == Derivatives::kVelocity) return;

  // d/dt xi_j = Ad(A_j^-1) d/dt xi_{j-1} + b_j'' W_j + [xi_j, b_j' W_j].
  const double inv_dt2 = inv_dt * inv_dt;
  const T dd0 = kSixth * inv_dt2 * (-6.0 + 6.0 * u);
  const T dd1 = kSixth * inv_dt2 * (6.0 - 12.0 * u);
  const T dd2 = kSixth * inv_dt2 * (6.0 * u);
  // [xi, d W] = [xw x (d w); xw x (d v) + xv x (d w)], added to (aw, av).
  const auto bracket_add = [](const Vec3<T>& xw, const Vec3<T>& xv, const T& d,
                              const IncrementLanes<T>& inc, Vec3<T>* aw, Vec3<T>* av)
                               VISIM_LANES_LAMBDA {
                                 *aw = *aw + d * Cross(xw, inc.w);
                                 *av = *av + d * (Cross(xw, inc.v) + Cross(xv, inc.w));
                               };
  const Vec3<T> aw = dd0 * inc0.w, av = dd0 * inc0.v;
  Vec3<T> aw1, av1, aw2, av2;
  ApplyInverseAdjoint(A1, aw, av, &aw1, &av1);
  aw1 = aw1 + dd1 * inc1.w;
  av1 = av1 + dd1 * inc1.v;
  bracket_add(w1, v1, d1, inc1, &aw1, &av1);
  ApplyInverseAdjoint(A2, aw1, av1, &aw2, &av2);
  aw2 = aw2 + dd2 * inc2.w;
  av2 = av2 + dd2 * inc2.v;
  bracket_add(w2, v2, d2, inc2, &aw2, &av2);
  // p' = R nu, so p'' = R (w x nu + nu').
  const Vec3<T> a_G = Mul(pose.R, Cross(w2, v2) + av2);
  for (int l = 0; l < kLanes; ++l) {
    StoreVec(aw2, l, &out[l]->alpha_I);
    StoreVec(a_G, l, &out[l]->a_G);
  }
}

}  // namespace spline_kernel
}  // namespace visim

#undef VISIM_LANES_LAMBDA

#endif  // VISIM_TRAJECTORY_BSPLINE_SE3_KERNEL_H_
