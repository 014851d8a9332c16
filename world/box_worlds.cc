// The built-in worlds: axis-aligned boxes of procedurally textured planes, seen from inside.
//   room:         floor, ceiling and four walls of the box [min, max];
//   corridor:     floor, ceiling and the two walls along x (the ends stay open);
//   ground_walls: the floor and four walls, open to the sky.
// Each face is one quad (two triangles, or strips of `segment_m`) with its own texture, drawn
// from (seed, face name).

#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <utility>

#include "absl/strings/str_cat.h"
#include "plugins/registry.h"
#include "world/procedural_texture.h"
#include "world/world.h"

namespace visim {
namespace {

enum class BoxKind { kRoom, kCorridor, kGroundWalls };

struct BoxWorldParams {
  std::array<double, 3> min = {-5.0, -5.0, 0.0};
  std::array<double, 3> max = {5.0, 5.0, 3.0};
  uint64_t seed = 0;
  double segment_m = 0.0;
  ProceduralTextureParams texture;
  template <typename V>
  void Fields(V& v) {
    v("min", min, Field().Doc("lower box corner in G [m]"));
    v("max", max, Field().Doc("upper box corner in G [m]"));
    v("seed", seed, Field().Doc("seed of the procedural textures"));
    v("segment_m", segment_m,
      Field().NonNegative().Doc("split each face into strips this long along its longer edge "
                                "(same texture); 0: one quad per face"));
    v("texture", texture);
  }
  void Validate(const std::string& path, ConfigErrors* errors) const {
    for (int i = 0; i < 3; ++i) {
      if (!(max[i] > min[i])) {
        errors->Add(IndexPath(JoinPath(path, "max"), i),
                    absl::StrCat("must be > min[", i, "] (", min[i], "), got ", max[i]));
      }
    }
  }
};

template <BoxKind kKind>
struct BoxDefaults : BoxWorldParams {};
template <>
struct BoxDefaults<BoxKind::kCorridor> : BoxWorldParams {
  BoxDefaults() {
    min = {-50.0, -1.5, 0.0};
    max = {50.0, 1.5, 3.0};
  }
};
template <>
struct BoxDefaults<BoxKind::kGroundWalls> : BoxWorldParams {
  BoxDefaults() {
    min = {-10.0, -10.0, 0.0};
    max = {10.0, 10.0, 2.0};
  }
};

template <BoxKind kKind>
class BoxWorld : public World {
 public:
  using Params = BoxDefaults<kKind>;
  static absl::StatusOr<std::unique_ptr<BoxWorld>> Create(const Params& params) {
    std::unique_ptr<BoxWorld> world(new BoxWorld());
    world->Build(params);
    return world;
  }

 private:
  void Build(const Params& p) {
    const Eigen::Vector3f lo(p.min[0], p.min[1], p.min[2]), hi(p.max[0], p.max[1], p.max[2]);
    const Eigen::Vector3f size = hi - lo;
    const Eigen::Vector3f ex(size.x(), 0, 0), ey(0, size.y(), 0), ez(0, 0, size.z());
    AddQuad(p, "floor", lo, ex, ey);
    if (kKind != BoxKind::kGroundWalls) AddQuad(p, "ceiling", lo + ez, ex, ey);
    AddQuad(p, "wall_y_min", lo, ex, ez);
    AddQuad(p, "wall_y_max", lo + ey, ex, ez);
    if (kKind != BoxKind::kCorridor) {
      AddQuad(p, "wall_x_min", lo, ey, ez);
      AddQuad(p, "wall_x_max", lo + ex, ey, ez);
    }
    Finish();
  }

  // The quad corner, corner + u, corner + u + v, corner + v, with s along u and t along v.
  void AddQuad(const Params& p, const std::string& name, const Eigen::Vector3f& corner,
               const Eigen::Vector3f& u, const Eigen::Vector3f& v) {
    const double r = p.texture.texels_per_m;
    const int width = std::max(1, static_cast<int>(std::lround(u.norm() * r)));
    const int height = std::max(1, static_cast<int>(std::lround(v.norm() * r)));
    textures_.emplace_back(width, height,
                           MakeProceduralTexture(p.texture, p.seed, name, width, height),
                           Texture::Wrap::kClamp);
    Surface s;
    s.name = name;
    // Strips along the longer edge; s runs along u, t along v either way.
    const bool along_u = u.norm() >= v.norm();
    const double length = along_u ? u.norm() : v.norm();
    const int strips =
        p.segment_m > 0.0 ? std::max(1, static_cast<int>(std::ceil(length / p.segment_m))) : 1;
    for (int k = 0; k < strips; ++k) {
      const float a = static_cast<float>(k) / strips, b = static_cast<float>(k + 1) / strips;
      // The strip's corners as (fraction along u, fraction along v).
      std::array<Eigen::Vector2f, 4> c = {Eigen::Vector2f(a, 0.f), Eigen::Vector2f(b, 0.f),
                                          Eigen::Vector2f(b, 1.f), Eigen::Vector2f(a, 1.f)};
      if (!along_u) {
        for (Eigen::Vector2f& f : c) f = Eigen::Vector2f(f.y(), f.x());
        std::swap(c[1], c[3]);  // keep the winding
      }
      const uint32_t first = static_cast<uint32_t>(s.vertices.size());
      for (const Eigen::Vector2f& f : c) s.vertices.push_back(corner + f.x() * u + f.y() * v);
      s.triangles.push_back({first, first + 1, first + 2});
      s.triangles.push_back({first, first + 2, first + 3});
      s.st.push_back({c[0], c[1], c[2]});
      s.st.push_back({c[0], c[2], c[3]});
    }
    s.texture = static_cast<int>(textures_.size()) - 1;
    s.rectangle = Rectangle{corner, u, v};
    surfaces_.push_back(std::move(s));
  }
};

using RoomWorld = BoxWorld<BoxKind::kRoom>;
using CorridorWorld = BoxWorld<BoxKind::kCorridor>;
using GroundWallsWorld = BoxWorld<BoxKind::kGroundWalls>;

}  // namespace
}  // namespace visim

VISIM_REGISTER_PLUGIN(visim::World, visim::RoomWorld, "room",
                      "a box room: textured floor, ceiling and four walls, seen from inside");
VISIM_REGISTER_PLUGIN(visim::World, visim::CorridorWorld, "corridor",
                      "a corridor along x: textured floor, ceiling and two walls, open ends");
VISIM_REGISTER_PLUGIN(visim::World, visim::GroundWallsWorld, "ground_walls",
                      "a textured ground plane with four walls, open to the sky");
