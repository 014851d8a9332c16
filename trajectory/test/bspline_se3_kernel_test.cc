// The batched spline kinematics: the AVX2 path gives the portable path's bits at every sample,
// across the branch edges of the scale functions, and the kernel's matrix products sum in Eigen's
// order (the reason visim's outputs did not change when the kernel replaced Eigen expressions).

#include "trajectory/bspline_se3_kernel.h"

#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <vector>

#include "gtest/gtest.h"
#include "simd/isa.h"
#include "trajectory/bspline_se3.h"
#include "trajectory/lie.h"

namespace visim {
namespace {

bool SameBits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

void ExpectSameBits(const Kinematics& a, const Kinematics& b, Derivatives order, TimeNs t) {
  EXPECT_TRUE(SameBits(a.R_GI, b.R_GI)) << "R at t = " << t;
  EXPECT_TRUE(SameBits(a.p_GI, b.p_GI)) << "p at t = " << t;
  if (order == Derivatives::kPose) return;
  EXPECT_TRUE(SameBits(a.w_I, b.w_I)) << "w at t = " << t;
  EXPECT_TRUE(SameBits(a.v_G, b.v_G)) << "v at t = " << t;
  if (order == Derivatives::kVelocity) return;
  EXPECT_TRUE(SameBits(a.alpha_I, b.alpha_I)) << "alpha at t = " << t;
  EXPECT_TRUE(SameBits(a.a_G, b.a_G)) << "a at t = " << t;
}

// Control points 0.1 s apart turning about a tilted axis by the given angles per step (and moving),
// so the scale functions' phi = beta |w| sweeps each branch and its edges: 0, below and above 1e-4
// (series / closed form), 0.05 ((phi - sin phi) series / closed form) and pi / 2 (the two forms of
// 1 - cos).
std::unique_ptr<BsplineSe3Trajectory> SplineWithSteps(const std::vector<double>& angles) {
  std::vector<SE3d> control;
  SE3d pose;
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  for (size_t j = 0; j < angles.size(); ++j) {
    control.push_back(pose);
    Vector6d xi;
    xi << angles[j] * axis, Eigen::Vector3d(0.4, 0.1 * j, -0.2);
    pose = pose * ExpSE3(xi);
  }
  auto spline = BsplineSe3Trajectory::FromControlPoints(UniformKnots::WholeNanos(0, 100'000'000),
                                                        control, /*max_rotation_step_rad=*/3.0);
  EXPECT_TRUE(spline.ok()) << spline.status();
  return spline.ok() ? std::move(*spline) : nullptr;
}

void ExpectBatchMatchesPortable(const Trajectory& trajectory, const std::vector<TimeNs>& times) {
  for (Derivatives order :
       {Derivatives::kPose, Derivatives::kVelocity, Derivatives::kAcceleration}) {
    std::vector<Kinematics> portable(times.size()), batched(times.size());
    {
      simd::ScopedIsaCap cap(simd::Isa::kPortable);
      ASSERT_TRUE(trajectory.EvaluateSorted(times, order, portable.data()));
    }
    ASSERT_TRUE(trajectory.EvaluateSorted(times, order, batched.data()));
    for (size_t k = 0; k < times.size(); ++k) {
      Kinematics single;
      ASSERT_TRUE(trajectory.Evaluate(times[k], order, &single));
      ExpectSameBits(portable[k], batched[k], order, times[k]);
      ExpectSameBits(portable[k], single, order, times[k]);
    }
  }
}

TEST(SplineKernel, BatchedGivesThePortableBitsAcrossTheBranchEdges) {
  if (!simd::IsaAvailable(simd::Isa::kAvx2)) {
    GTEST_SKIP() << "this processor has no AVX2: only the portable path runs";
  }
  // Steps of 0 and 1e-5 (series throughout), 2e-4 (crosses 1e-4 within a segment, as beta runs
  // over [0, 1]), 0.06 (crosses 0.05), 2.5 (crosses pi / 2), then ordinary steps.
  const auto spline =
      SplineWithSteps({0.0, 0.0, 1e-5, 2e-4, 1.2e-4, 0.06, 0.055, 2.5, 2.0, 0.3, 0.1, 0.7, 0.0});
  ASSERT_NE(spline, nullptr);
  const TimeRange range = spline->valid_range();
  std::vector<TimeNs> times;
  // Dense (many samples per segment, each block in one segment) with the knots themselves ...
  for (TimeNs t = range.begin; t <= range.end; t += 2'500'000) times.push_back(t);
  times.push_back(range.end);
  ExpectBatchMatchesPortable(*spline, times);
  // ... and sparse: the four lanes of a block in different segments.
  std::mt19937_64 random(7);
  std::uniform_int_distribution<TimeNs> any(range.begin, range.end);
  times.clear();
  for (int k = 0; k < 4001; ++k) times.push_back(any(random));
  std::sort(times.begin(), times.end());
  ExpectBatchMatchesPortable(*spline, times);
}

TEST(SplineKernel, BatchStopsAtTheFirstTimeOutsideTheRange) {
  const auto spline = SplineWithSteps({0.1, 0.2, 0.1, 0.3, 0.2, 0.1, 0.2});
  ASSERT_NE(spline, nullptr);
  const TimeRange range = spline->valid_range();
  // The fifth time (in the second block of four) is past the end.
  const std::vector<TimeNs> times = {range.begin,   range.begin + 1, range.begin + 2,
                                     range.end - 1, range.end + 1,   range.end + 2};
  std::vector<Kinematics> out(times.size());
  EXPECT_FALSE(spline->EvaluateSorted(times, Derivatives::kAcceleration, out.data()));
  Kinematics expected;
  ASSERT_TRUE(spline->Evaluate(range.end - 1, Derivatives::kAcceleration, &expected));
  ExpectSameBits(out[3], expected, Derivatives::kAcceleration, times[3]);
}

TEST(SplineKernel, MatrixProductsSumInEigensOrder) {
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  for (int trial = 0; trial < 20000; ++trial) {
    Eigen::Matrix3d a, b;
    Eigen::Vector3d x;
    spline_kernel::Mat3<double> ka, kb;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        ka.m[r][c] = a(r, c) = value(random);
        kb.m[r][c] = b(r, c) = value(random);
      }
      x(r) = value(random);
    }
    const spline_kernel::Vec3<double> kx{x.x(), x.y(), x.z()};
    const Eigen::Matrix3d ab = a * b;
    const Eigen::Vector3d ax = a * x, atx = a.transpose() * x;
    const spline_kernel::Mat3<double> kab = spline_kernel::Mul(ka, kb);
    const spline_kernel::Vec3<double> kax = spline_kernel::Mul(ka, kx);
    const spline_kernel::Vec3<double> katx = spline_kernel::MulTransposed(ka, kx);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) ASSERT_EQ(ab(r, c), kab.m[r][c]) << r << "," << c;
    }
    ASSERT_EQ(ax, Eigen::Vector3d(kax.x, kax.y, kax.z));
    ASSERT_EQ(atx, Eigen::Vector3d(katx.x, katx.y, katx.z));
  }
}

}  // namespace
}  // namespace visim
