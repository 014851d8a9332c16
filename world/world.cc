#include "world/world.h"

#include <cmath>

#include "base/status_macros.h"

namespace visim {

size_t World::num_triangles() const {
  size_t n = 0;
  for (const Surface& s : surfaces_) n += s.triangles.size();
  return n;
}

void World::Finish() {
  texels_per_metre_.resize(surfaces_.size());
  for (size_t s = 0; s < surfaces_.size(); ++s) {
    const Surface& surface = surfaces_[s];
    VISIM_CHECK(surface.texture >= 0 && surface.texture < static_cast<int>(textures_.size()))
        << "surface " << surface.name << " has no texture " << surface.texture;
    VISIM_CHECK(surface.st.size() == surface.triangles.size()) << surface.name;
    const Texture& texture = textures_[surface.texture];
    const double texels = static_cast<double>(texture.width()) * texture.height();
    std::vector<float>& density = texels_per_metre_[s];
    density.resize(surface.triangles.size());
    for (size_t t = 0; t < surface.triangles.size(); ++t) {
      const auto& tri = surface.triangles[t];
      for (uint32_t v : tri) VISIM_CHECK(v < surface.vertices.size()) << surface.name;
      const Eigen::Vector3d a = surface.vertices[tri[0]].cast<double>();
      const Eigen::Vector3d b = surface.vertices[tri[1]].cast<double>();
      const Eigen::Vector3d c = surface.vertices[tri[2]].cast<double>();
      const double world_area = 0.5 * (b - a).cross(c - a).norm();
      const Eigen::Vector2d sa = surface.st[t][0].cast<double>();
      const Eigen::Vector2d sb = surface.st[t][1].cast<double>() - sa;
      const Eigen::Vector2d sc = surface.st[t][2].cast<double>() - sa;
      const double texel_area = 0.5 * std::abs(sb.x() * sc.y() - sb.y() * sc.x()) * texels;
      density[t] = world_area > 0.0 ? static_cast<float>(std::sqrt(texel_area / world_area)) : 0.f;
    }
  }
}

}  // namespace visim
