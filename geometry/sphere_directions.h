#ifndef VISIM_GEOMETRY_SPHERE_DIRECTIONS_H_
#define VISIM_GEOMETRY_SPHERE_DIRECTIONS_H_

#include <cmath>
#include <vector>

#include "Eigen/Core"

namespace visim {

// `n` unit directions spread evenly over the whole sphere (a golden-angle spiral, the Fibonacci
// lattice), one at a time: from +z through the equator to -z, each with the same share of the
// sphere's area. Direction i is at azimuth i g (g the golden angle), whose cosine and sine come
// from rotating the previous ones by g (four multiplies) instead of a sincos each: 40000 sincos
// were about 1.5 ms of every run's start-up (VisibilityQuery samples its lens along them). The
// rotation's rounding drifts by about 2e-11 over 40000 steps, nothing next to the lattice's
// spacing of about 1e-2.
class SphereSpiral {
 public:
  explicit SphereSpiral(int n)
      : n_(n), cos_g_(std::cos(kGoldenAngle)), sin_g_(std::sin(kGoldenAngle)) {}

  Eigen::Vector3d Next() {
    const double z = 1.0 - 2.0 * (i_ + 0.5) / n_;
    const double r = std::sqrt(1.0 - z * z);
    const Eigen::Vector3d d(r * cos_, r * sin_, z);
    const double c = cos_ * cos_g_ - sin_ * sin_g_;
    sin_ = sin_ * cos_g_ + cos_ * sin_g_;
    cos_ = c;
    ++i_;
    return d;
  }

 private:
  static constexpr double kGoldenAngle = 2.39996322972865332;  // pi (3 - sqrt 5) rad

  int n_;
  double cos_g_, sin_g_;
  int i_ = 0;
  double cos_ = 1.0, sin_ = 0.0;
};

// All `n` of them, in order.
inline std::vector<Eigen::Vector3d> SphereDirections(int n) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(n > 0 ? n : 0);
  SphereSpiral spiral(n);
  for (int i = 0; i < n; ++i) out.push_back(spiral.Next());
  return out;
}

}  // namespace visim

#endif  // VISIM_GEOMETRY_SPHERE_DIRECTIONS_H_
