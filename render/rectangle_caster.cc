#include "render/rectangle_caster.h"

#include <cmath>
#include <utility>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace visim {

std::unique_ptr<RectangleCaster> RectangleCaster::ForWorld(const World& world) {
  const std::vector<Surface>& surfaces = world.surfaces();
  if (surfaces.empty() || surfaces.size() > kMaxRectangles) return nullptr;
  std::vector<Plane> planes;
  for (const Surface& surface : surfaces) {
    if (!surface.rectangle.has_value()) return nullptr;
    const Rectangle& r = *surface.rectangle;
    const Eigen::Vector3f n = r.u.cross(r.v).normalized();
    const Eigen::Vector3f u = r.u / r.u.squaredNorm(), v = r.v / r.v.squaredNorm();
    planes.push_back(Plane{n.x(), n.y(), n.z(), u.x(), u.y(), u.z(), v.x(), v.y(), v.z(),
                           r.corner.x(), r.corner.y(), r.corner.z()});
  }
  return std::unique_ptr<RectangleCaster>(new RectangleCaster(std::move(planes)));
}

void RectangleCaster::Cast(const float origin[3], const float* dir_x, const float* dir_y,
                           const float* dir_z, const int* valid, bool lanes,
                           RectangleHits* hits) const {
  FromOrigin from;
  for (size_t k = 0; k < planes_.size(); ++k) {
    const Plane& p = planes_[k];
    const float ox = origin[0] - p.cx, oy = origin[1] - p.cy, oz = origin[2] - p.cz;
    from.height[k] = -(p.nx * ox + p.ny * oy + p.nz * oz);
    from.a0[k] = p.ux * ox + p.uy * oy + p.uz * oz;
    from.b0[k] = p.vx * ox + p.vy * oy + p.vz * oz;
  }
#if defined(__x86_64__) || defined(__i386__)
  if (lanes) {
    CastAvx2(from, dir_x, dir_y, dir_z, valid, 0, hits);
    CastAvx2(from, dir_x, dir_y, dir_z, valid, 8, hits);
    return;
  }
#endif
  for (int i = 0; i < 16; ++i) CastPortable(from, dir_x, dir_y, dir_z, valid, i, hits);
}

// Along the ray, the plane is at range height / (normal . direction): the nearest positive
// range whose point lies in the rectangle wins (a zero denominator gives inf or NaN, which the
// range test rejects).
void RectangleCaster::CastPortable(const FromOrigin& from, const float* dir_x, const float* dir_y,
                                   const float* dir_z, const int* valid, int i,
                                   RectangleHits* hits) const {
  const float lo = -kEdgeTolerance, hi = 1.0f + kEdgeTolerance;
  const float dx = dir_x[i], dy = dir_y[i], dz = dir_z[i];
  int best_surface = -1;
  float best = INFINITY, best_s = 0.0f, best_t = 0.0f, best_cosine = 0.0f;
  if (valid[i] != 0) {
    for (size_t k = 0; k < planes_.size(); ++k) {
      const Plane& p = planes_[k];
      const float denominator = p.nx * dx + p.ny * dy + p.nz * dz;
      const float range = from.height[k] / denominator;
      if (!(range > 0.0f && range < best)) continue;
      const float a = from.a0[k] + range * (p.ux * dx + p.uy * dy + p.uz * dz);
      const float b = from.b0[k] + range * (p.vx * dx + p.vy * dy + p.vz * dz);
      if (!(a >= lo && a <= hi && b >= lo && b <= hi)) continue;
      best = range;
      best_surface = static_cast<int>(k);
      best_s = a;
      best_t = b;
      best_cosine = std::abs(denominator);
    }
  }
  hits->surface[i] = best_surface;
  hits->range[i] = best;
  hits->s[i] = best_s;
  hits->t[i] = best_t;
  hits->cosine[i] = best_cosine;
}

#if defined(__x86_64__) || defined(__i386__)
namespace {

// x dx + y dy + z dz, summed in that order (as the portable path).
__attribute__((target("avx2"))) inline __m256 Dot3(float x, float y, float z, __m256 dx, __m256 dy,
                                                   __m256 dz) {
  return _mm256_add_ps(
      _mm256_add_ps(_mm256_mul_ps(_mm256_set1_ps(x), dx), _mm256_mul_ps(_mm256_set1_ps(y), dy)),
      _mm256_mul_ps(_mm256_set1_ps(z), dz));
}

}  // namespace

__attribute__((target("avx2"))) void RectangleCaster::CastAvx2(const FromOrigin& from,
                                                               const float* dir_x,
                                                               const float* dir_y,
                                                               const float* dir_z, const int* valid,
                                                               int o, RectangleHits* hits) const {
  const __m256 lo = _mm256_set1_ps(-kEdgeTolerance), hi = _mm256_set1_ps(1.0f + kEdgeTolerance);
  const __m256 dx = _mm256_loadu_ps(dir_x + o), dy = _mm256_loadu_ps(dir_y + o),
               dz = _mm256_loadu_ps(dir_z + o);
  // All ones where valid[i] != 0.
  const __m256 ray = _mm256_xor_ps(
      _mm256_castsi256_ps(_mm256_cmpeq_epi32(
          _mm256_loadu_si256(reinterpret_cast<const __m256i*>(valid + o)), _mm256_setzero_si256())),
      _mm256_castsi256_ps(_mm256_set1_epi32(-1)));
  __m256i best_surface = _mm256_set1_epi32(-1);
  __m256 best = _mm256_set1_ps(INFINITY), best_s = _mm256_setzero_ps(),
         best_t = _mm256_setzero_ps(), best_cosine = _mm256_setzero_ps();
  for (size_t k = 0; k < planes_.size(); ++k) {
    const Plane& p = planes_[k];
    const __m256 denominator = Dot3(p.nx, p.ny, p.nz, dx, dy, dz);
    const __m256 range = _mm256_div_ps(_mm256_set1_ps(from.height[k]), denominator);
    const __m256 a = _mm256_add_ps(_mm256_set1_ps(from.a0[k]),
                                   _mm256_mul_ps(range, Dot3(p.ux, p.uy, p.uz, dx, dy, dz)));
    const __m256 b = _mm256_add_ps(_mm256_set1_ps(from.b0[k]),
                                   _mm256_mul_ps(range, Dot3(p.vx, p.vy, p.vz, dx, dy, dz)));
    __m256 take = _mm256_and_ps(_mm256_cmp_ps(range, _mm256_setzero_ps(), _CMP_GT_OQ),
                                _mm256_cmp_ps(range, best, _CMP_LT_OQ));
    take = _mm256_and_ps(
        take, _mm256_and_ps(_mm256_cmp_ps(a, lo, _CMP_GE_OQ), _mm256_cmp_ps(a, hi, _CMP_LE_OQ)));
    take = _mm256_and_ps(
        take, _mm256_and_ps(_mm256_cmp_ps(b, lo, _CMP_GE_OQ), _mm256_cmp_ps(b, hi, _CMP_LE_OQ)));
    take = _mm256_and_ps(take, ray);
    best = _mm256_blendv_ps(best, range, take);
    best_surface = _mm256_castps_si256(
        _mm256_blendv_ps(_mm256_castsi256_ps(best_surface),
                         _mm256_castsi256_ps(_mm256_set1_epi32(static_cast<int>(k))), take));
    best_s = _mm256_blendv_ps(best_s, a, take);
    best_t = _mm256_blendv_ps(best_t, b, take);
    best_cosine =
        _mm256_blendv_ps(best_cosine, _mm256_andnot_ps(_mm256_set1_ps(-0.0f), denominator), take);
  }
  _mm256_store_si256(reinterpret_cast<__m256i*>(hits->surface + o), best_surface);
  _mm256_store_ps(hits->range + o, best);
  _mm256_store_ps(hits->s + o, best_s);
  _mm256_store_ps(hits->t + o, best_t);
  _mm256_store_ps(hits->cosine + o, best_cosine);
}
#endif

}  // namespace visim
