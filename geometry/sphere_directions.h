#ifndef VISIM_GEOMETRY_SPHERE_DIRECTIONS_H_
#define VISIM_GEOMETRY_SPHERE_DIRECTIONS_H_

#include <cmath>
#include <vector>

#include "Eigen/Core"

namespace visim {

// Direction i (0 <= i < n) of `n` unit directions spread evenly over the whole sphere (a
// golden-angle spiral, the Fibonacci lattice): from +z through the equator to -z, each with the
// same share of the sphere's area.
inline Eigen::Vector3d SphereDirection(int i, int n) {
  const double golden_angle = M_PI * (3.0 - std::sqrt(5.0));
  const double z = 1.0 - 2.0 * (i + 0.5) / n;
  const double r = std::sqrt(1.0 - z * z);
  return Eigen::Vector3d(r * std::cos(golden_angle * i), r * std::sin(golden_angle * i), z);
}

// All `n` of them, in order.
inline std::vector<Eigen::Vector3d> SphereDirections(int n) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(n > 0 ? n : 0);
  for (int i = 0; i < n; ++i) out.push_back(SphereDirection(i, n));
  return out;
}

}  // namespace visim

#endif  // VISIM_GEOMETRY_SPHERE_DIRECTIONS_H_
