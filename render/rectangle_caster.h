#ifndef VISIM_RENDER_RECTANGLE_CASTER_H_
#define VISIM_RENDER_RECTANGLE_CASTER_H_

// Analytic ray casting for worlds made of a few rectangles (the built-in boxes): per ray, the
// nearest of at most kMaxRectangles plane hits inside its rectangle. For such a world this is
// several times cheaper than Embree's BVH walk, and the texture coordinates come out directly.
// The AVX2 path (eight rays at a time) performs the portable path's IEEE operations in the same
// order, so both give the same bits.

#include <memory>
#include <vector>

#include "world/world.h"

namespace visim {

// The hits of 16 rays: `surface` is the hit surface's index in the world, or -1.
struct RectangleHits {
  alignas(32) int surface[16];
  alignas(32) float range[16];  // distance along the unit ray [m]
  alignas(32) float s[16];      // texture coordinates
  alignas(32) float t[16];
  alignas(32) float cosine[16];  // |normal . direction|
};

class RectangleCaster {
 public:
  static constexpr int kMaxRectangles = 16;
  // Hits up to this far outside a rectangle's edges (as a fraction of the edge) still count, so
  // that rays through the shared edge of two faces find one of them despite rounding.
  static constexpr float kEdgeTolerance = 1e-5f;

  // Null unless every surface of `world` is a rectangle and there are at most kMaxRectangles.
  static std::unique_ptr<RectangleCaster> ForWorld(const World& world);

  // 16 rays from `origin` along unit directions (dir_x[i], dir_y[i], dir_z[i]); lanes with
  // valid[i] == 0 get no hit. `lanes`: use the AVX2 path (the caller checks the processor).
  void Cast(const float origin[3], const float* dir_x, const float* dir_y, const float* dir_z,
            const int* valid, bool lanes, RectangleHits* hits) const;

 private:
  struct Plane {
    float nx, ny, nz;  // unit normal
    float ux, uy, uz;  // u / |u|^2: a = (p - corner) . this
    float vx, vy, vz;  // v / |v|^2
    float cx, cy, cz;  // corner
  };
  // Per cast: the origin's part of each plane's equations.
  struct FromOrigin {
    float height[kMaxRectangles];  // normal . (corner - origin)
    float a0[kMaxRectangles];      // (origin - corner) . u / |u|^2
    float b0[kMaxRectangles];
  };
  explicit RectangleCaster(std::vector<Plane> planes) : planes_(std::move(planes)) {}
  void CastPortable(const FromOrigin& from, const float* dir_x, const float* dir_y,
                    const float* dir_z, const int* valid, int lane, RectangleHits* hits) const;
  void CastAvx2(const FromOrigin& from, const float* dir_x, const float* dir_y, const float* dir_z,
                const int* valid, int first_lane, RectangleHits* hits) const;

  std::vector<Plane> planes_;
};

}  // namespace visim

#endif  // VISIM_RENDER_RECTANGLE_CASTER_H_
