#ifndef VISIM_WORLD_WORLD_H_
#define VISIM_WORLD_WORLD_H_

// The world category: the textured scene geometry that camera images are rendered from, in the
// global frame G (z up). A world is a set of triangle surfaces, each with one texture; it is
// built once by its plugin and immutable afterwards.
//
// Thread safety: a World's const methods are called concurrently (the renderer's row threads,
// the map generator); they must not modify shared state.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "Eigen/Geometry"
#include "world/texture.h"

namespace visim {

// A planar rectangle corner + a u + b v, (a, b) in [0, 1]^2.
struct Rectangle {
  Eigen::Vector3f corner, u, v;  // in G [m]; u and v orthogonal
};

// One textured triangle mesh.
struct Surface {
  std::string name;
  std::vector<Eigen::Vector3f> vertices;           // in G [m]
  std::vector<std::array<uint32_t, 3>> triangles;  // vertex indices, any winding
  std::vector<std::array<Eigen::Vector2f, 3>> st;  // texture coordinates of each corner
  int texture = 0;                                 // index into World::textures()
  // Set where the triangles tile exactly this rectangle with texture coordinates (s, t) = (a, b)
  // and one texel density: a renderer may then intersect it analytically.
  std::optional<Rectangle> rectangle;
};

class World {
 public:
  static constexpr char kCategory[] = "world";
  static constexpr char kCategoryDescription[] =
      "textured scene geometry (planes, boxes, OBJ meshes) that camera images are rendered from";

  virtual ~World() = default;

  const std::vector<Surface>& surfaces() const { return surfaces_; }
  const std::vector<Texture>& textures() const { return textures_; }
  size_t num_triangles() const;

  // Level-0 texels per metre on triangle `tri` of surface `s` (the square root of texel area over
  // world area): what a renderer needs to pick a mip level from a footprint in metres.
  float TexelsPerMetre(size_t s, size_t tri) const { return texels_per_metre_[s][tri]; }

 protected:
  World() = default;
  // Plugins fill these in their Create, then call Finish().
  std::vector<Surface> surfaces_;
  std::vector<Texture> textures_;
  // Checks the indices (CHECK: a plugin bug, not user input) and computes the per-triangle data.
  void Finish();

 private:
  std::vector<std::vector<float>> texels_per_metre_;
};

}  // namespace visim

#endif  // VISIM_WORLD_WORLD_H_
