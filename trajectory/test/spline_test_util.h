#ifndef VISIM_TRAJECTORY_TEST_SPLINE_TEST_UTIL_H_
#define VISIM_TRAJECTORY_TEST_SPLINE_TEST_UTIL_H_

// Finite-difference checks shared by the trajectory tests.

#include <algorithm>
#include <cmath>
#include <string>

#include "gtest/gtest.h"
#include "trajectory/lie.h"
#include "trajectory/trajectory.h"

namespace visim::testing {

// Largest |analytic - finite difference| per quantity, and the largest |value| seen.
struct DerivativeErrors {
  double w = 0, v = 0, alpha = 0, a = 0;
  double max_w = 0, max_v = 0, max_alpha = 0, max_a = 0;
};

// Evaluates at t + offset_ns (offset may be fractional) through `eval`.
template <typename Eval>
Kinematics At(const Eval& eval, TimeNs t, double fraction, double offset_ns) {
  double f = fraction + offset_ns;
  const double whole = std::floor(f);
  Kinematics k;
  const bool ok = eval(t + static_cast<TimeNs>(whole), f - whole, &k);
  EXPECT_TRUE(ok) << "evaluation failed at " << t << " + " << f << " ns";
  return k;
}

// Compares the analytic derivatives at t (+ fraction ns) with second-order finite differences of
// step h_ns: central, or one-sided forward (when the time is on a knot, so the stencil stays in one
// polynomial piece).
template <typename Eval>
void AccumulateDerivativeErrors(const Eval& eval, TimeNs t, double fraction, double h_ns,
                                bool one_sided, DerivativeErrors* e) {
  const double h = h_ns * 1e-9;
  const Kinematics k = At(eval, t, fraction, 0.0);
  Eigen::Vector3d w_fd, v_fd, alpha_fd, a_fd;
  if (one_sided) {
    const Kinematics k1 = At(eval, t, fraction, h_ns), k2 = At(eval, t, fraction, 2 * h_ns);
    // f'(0) = (-3 f(0) + 4 f(h) - f(2h)) / 2h; rotations through logs relative to R(0).
    const Eigen::Vector3d r1 = LogSO3(k.R_GI.transpose() * k1.R_GI);
    const Eigen::Vector3d r2 = LogSO3(k.R_GI.transpose() * k2.R_GI);
    w_fd = (4 * r1 - r2) / (2 * h);
    v_fd = (-3 * k.p_GI + 4 * k1.p_GI - k2.p_GI) / (2 * h);
    alpha_fd = (-3 * k.w_I + 4 * k1.w_I - k2.w_I) / (2 * h);
    a_fd = (-3 * k.v_G + 4 * k1.v_G - k2.v_G) / (2 * h);
  } else {
    const Kinematics kp = At(eval, t, fraction, h_ns), km = At(eval, t, fraction, -h_ns);
    w_fd = LogSO3(km.R_GI.transpose() * kp.R_GI) / (2 * h);
    v_fd = (kp.p_GI - km.p_GI) / (2 * h);
    alpha_fd = (kp.w_I - km.w_I) / (2 * h);
    a_fd = (kp.v_G - km.v_G) / (2 * h);
  }
  e->w = std::max(e->w, (k.w_I - w_fd).norm());
  e->v = std::max(e->v, (k.v_G - v_fd).norm());
  e->alpha = std::max(e->alpha, (k.alpha_I - alpha_fd).norm());
  e->a = std::max(e->a, (k.a_G - a_fd).norm());
  e->max_w = std::max(e->max_w, k.w_I.norm());
  e->max_v = std::max(e->max_v, k.v_G.norm());
  e->max_alpha = std::max(e->max_alpha, k.alpha_I.norm());
  e->max_a = std::max(e->max_a, k.a_G.norm());
}

// Largest jump across knots (left vs right of each knot) per quantity, and the largest |value|
// seen, for the C2-continuity tests.
struct KnotJumps {
  double p = 0, v = 0, a = 0, w = 0, alpha = 0;
  double max_p = 0, max_v = 0, max_a = 0, max_w = 0, max_alpha = 0;

  void Add(const Kinematics& l, const Kinematics& r) {
    p = std::max(p, (l.p_GI - r.p_GI).norm());
    v = std::max(v, (l.v_G - r.v_G).norm());
    a = std::max(a, (l.a_G - r.a_G).norm());
    w = std::max(w, (l.w_I - r.w_I).norm());
    alpha = std::max(alpha, (l.alpha_I - r.alpha_I).norm());
    max_p = std::max(max_p, l.p_GI.norm());
    max_v = std::max(max_v, l.v_G.norm());
    max_a = std::max(max_a, l.a_G.norm());
    max_w = std::max(max_w, l.w_I.norm());
    max_alpha = std::max(max_alpha, l.alpha_I.norm());
  }

  // Every jump at most `relative` times the largest value of its quantity.
  void ExpectContinuous(double relative) const {
    EXPECT_LE(p, relative * max_p);
    EXPECT_LE(v, relative * max_v);
    EXPECT_LE(a, relative * max_a);
    EXPECT_LE(w, relative * max_w);
    EXPECT_LE(alpha, relative * max_alpha);
  }
};

}  // namespace visim::testing

#endif  // VISIM_TRAJECTORY_TEST_SPLINE_TEST_UTIL_H_
