// Every reference case's analytic truth is self-consistent: its velocity, angular velocity,
// acceleration and angular acceleration match central finite differences of its pose (and
// velocity / angular velocity). A wrong Euler-rate formula in a preset would show as an error far
// above the finite-difference truncation (of order h^2 |x'''|).

#include "batch/reference_motion.h"

#include <cmath>

#include "batch/reference_suite.h"
#include "gtest/gtest.h"
#include "trajectory/lie.h"

namespace visim::batch {
namespace {

TEST(ReferenceMotionTest, DerivativesMatchFiniteDifferences) {
  for (const ReferenceCase& c : ReferenceCases(3.0)) {
    if (!c.motion.has_value()) continue;
    SCOPED_TRACE(c.name);
    const ReferenceMotion motion(*c.motion);
    const TimeNs h = 10000;  // 10 us
    const double hs = NanosToSeconds(h);
    for (TimeNs t = 100000000; t < 2900000000; t += 123456789) {
      Kinematics k, before, after;
      ASSERT_TRUE(motion.Evaluate(t, Derivatives::kAcceleration, &k));
      ASSERT_TRUE(motion.Evaluate(t - h, Derivatives::kAcceleration, &before));
      ASSERT_TRUE(motion.Evaluate(t + h, Derivatives::kAcceleration, &after));
      const Eigen::Vector3d v = (after.p_GI - before.p_GI) / (2 * hs);
      const Eigen::Vector3d a = (after.v_G - before.v_G) / (2 * hs);
      // w_I from R(t)^T R(t + h) and R(t - h)^T R(t): body-frame rotation increments.
      const Eigen::Vector3d w =
          (LogSO3(k.R_GI.transpose() * after.R_GI) + LogSO3(before.R_GI.transpose() * k.R_GI)) /
          (2 * hs);
      const Eigen::Vector3d alpha = (after.w_I - before.w_I) / (2 * hs);
      const double scale_w = 1.0 + k.w_I.norm();
      EXPECT_LT((v - k.v_G).norm(), 1e-6 * (1.0 + k.v_G.norm())) << t;
      EXPECT_LT((a - k.a_G).norm(), 1e-5 * (1.0 + k.a_G.norm())) << t;
      EXPECT_LT((w - k.w_I).norm(), 1e-5 * scale_w * scale_w) << t;
      EXPECT_LT((alpha - k.alpha_I).norm(), 1e-4 * (1.0 + k.alpha_I.norm())) << t;
      EXPECT_NEAR(k.R_GI.determinant(), 1.0, 1e-12);
    }
  }
}

TEST(ReferenceMotionTest, PresetsHaveTheAdvertisedDynamics) {
  for (const ReferenceCase& c : ReferenceCases(4.0)) {
    if (!c.motion.has_value()) continue;
    const ReferenceMotion motion(*c.motion);
    Kinematics k;
    ASSERT_TRUE(motion.Evaluate(SecondsToNanos(1.0), Derivatives::kAcceleration, &k));
    if (c.name == "fast_spin") {
      // 2000 deg/s about body z, give or take the slow roll / pitch swings.
      EXPECT_NEAR(k.w_I.norm(), 2000.0 * M_PI / 180.0, 0.5) << c.name;
    } else if (c.name == "aggressive_mav") {
      EXPECT_NEAR(k.v_G.head<2>().norm(), 2.0 * 2.0 * M_PI / 4.0, 1e-9);  // 3.14 m/s
    } else if (c.name == "handheld_jitter") {
      EXPECT_LT(k.v_G.norm(), 0.2);
    }
  }
}

}  // namespace
}  // namespace visim::batch
