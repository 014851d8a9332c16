#include "geometry/sphere_directions.h"

#include <cmath>

#include "gtest/gtest.h"

namespace visim {
namespace {

// The spiral's rotated cosines and sines stay on the closed form's lattice (direction i at height
// 1 - 2 (i + 1/2) / n and azimuth i times the golden angle) to far better than its spacing, and
// every direction stays of unit length, over the 40000 directions a lens is sampled along.
TEST(SphereSpiral, FollowsTheClosedFormLattice) {
  constexpr int kN = 40000;
  const double golden_angle = M_PI * (3.0 - std::sqrt(5.0));
  SphereSpiral spiral(kN);
  double worst = 0.0, worst_norm = 0.0;
  for (int i = 0; i < kN; ++i) {
    const Eigen::Vector3d d = spiral.Next();
    const double z = 1.0 - 2.0 * (i + 0.5) / kN;
    const double r = std::sqrt(1.0 - z * z);
    const Eigen::Vector3d expected(r * std::cos(golden_angle * i), r * std::sin(golden_angle * i),
                                   z);
    worst = std::max(worst, (d - expected).norm());
    worst_norm = std::max(worst_norm, std::abs(d.norm() - 1.0));
  }
  EXPECT_LT(worst, 1e-10);
  EXPECT_LT(worst_norm, 1e-11);
  // SphereDirections is the same walk.
  const std::vector<Eigen::Vector3d> all = SphereDirections(kN);
  SphereSpiral again(kN);
  for (int i = 0; i < kN; ++i) ASSERT_EQ(all[i], again.Next()) << i;
}

}  // namespace
}  // namespace visim
