#include "render/test/render_test_util.h"

#include "base/status_macros.h"
#include "nlohmann/json.hpp"
#include "plugins/registry.h"
#include "world/procedural_texture.h"

namespace visim {
namespace testing {

QuadWorld::QuadWorld(const Eigen::Vector3f& corner, const Eigen::Vector3f& u,
                     const Eigen::Vector3f& v, int width, int height, std::vector<uint8_t> texels) {
  textures_.emplace_back(width, height, std::move(texels), Texture::Wrap::kClamp);
  AddQuad(corner, u, v);
}

void QuadWorld::AddQuad(const Eigen::Vector3f& corner, const Eigen::Vector3f& u,
                        const Eigen::Vector3f& v) {
  Surface s;
  s.name = "quad" + std::to_string(surfaces_.size());
  s.vertices = {corner, corner + u, corner + u + v, corner + v};
  s.triangles = {{0, 1, 2}, {0, 2, 3}};
  const Eigen::Vector2f a(0, 0), b(1, 0), c(1, 1), d(0, 1);
  s.st = {{a, b, c}, {a, c, d}};
  surfaces_.push_back(s);
  Finish();
}

bool LinearTrajectory::Evaluate(TimeNs t, Derivatives, Kinematics* out) const {
  if (t < 0 || t > valid_range().end) return false;
  out->R_GI = R_GI_;
  out->p_GI = p0_ + velocity_ * (static_cast<double>(t) * 1e-9);
  out->v_G = velocity_;
  out->w_I.setZero();
  out->alpha_I.setZero();
  out->a_G.setZero();
  return true;
}

std::unique_ptr<CameraModel> MakeLens(const std::string& json) {
  auto lens = Registry<CameraModel>::Get().Create(nlohmann::json::parse(json));
  VISIM_CHECK(lens.ok()) << lens.status().message();
  return std::move(lens).value();
}

std::unique_ptr<CameraModel> MakePinhole(int width, int height, double f) {
  return MakeLens(nlohmann::json{{"type", "pinhole"},
                                 {"width", width},
                                 {"height", height},
                                 {"fx", f},
                                 {"fy", f},
                                 {"cx", 0.5 * (width - 1)},
                                 {"cy", 0.5 * (height - 1)}}
                      .dump());
}

std::unique_ptr<ImageRenderer> MakeRenderer(const std::string& config, const World& world,
                                            const Trajectory& trajectory, const CameraModel& lens,
                                            uint64_t seed, TimeNs frame_period_ns) {
  nlohmann::json j = nlohmann::json::parse(config);
  j["type"] = "embree";
  auto renderer = Registry<ImageRenderer>::Get().Create(j);
  VISIM_CHECK(renderer.ok()) << renderer.status().message();
  RenderSetup setup;
  setup.world = &world;
  setup.trajectory = &trajectory;
  setup.cameras = {RenderCamera{"cam0", &lens}};
  setup.cameras[0].frame_period_ns = frame_period_ns;
  setup.seed = seed;
  const absl::Status status = (*renderer)->Prepare(setup);
  VISIM_CHECK(status.ok()) << status.message();
  return std::move(renderer).value();
}

std::vector<uint8_t> SmoothTexels(int width, int height, uint64_t seed) {
  ProceduralTextureParams params;
  params.pattern = "noise";
  params.texels_per_m = 32.0;  // octaves from 32 texels down to 4
  return MakeProceduralTexture(params, seed, "smooth", width, height);
}

}  // namespace testing
}  // namespace visim
