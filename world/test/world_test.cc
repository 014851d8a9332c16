// The world layer: mip pyramids and trilinear sampling, seeded procedural textures with corners
// at several scales, the built-in boxes, OBJ meshes with their MTL textures (and their errors),
// and the from_world map on the surfaces.

#include "world/world.h"

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "features/feature_map_generator.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "opencv2/imgcodecs.hpp"
#include "opencv2/imgproc.hpp"
#include "plugins/registry.h"
#include "simd/isa.h"
#include "world/procedural_texture.h"
#include "world/texture.h"

namespace visim {
namespace {

std::string TempDir() {
  const char* tmp = std::getenv("TEST_TMPDIR");
  return tmp != nullptr ? tmp : "/tmp";
}

TEST(Texture, MipPyramidAndSampling) {
  std::vector<uint8_t> texels(8 * 4);
  for (int i = 0; i < 32; ++i) texels[i] = static_cast<uint8_t>(8 * i);
  const Texture t(8, 4, texels, Texture::Wrap::kClamp);
  ASSERT_EQ(t.num_levels(), 4);  // 8x4, 4x2, 2x1, 1x1
  EXPECT_EQ(t.level_width(1), 4);
  EXPECT_EQ(t.level_height(2), 1);
  // Level 1 texel (0, 0) is the rounded mean of level 0's top-left 2x2.
  EXPECT_EQ(t.Texel(1, 0, 0), (0 + 8 + 64 + 72 + 2) / 4);
  // At a texel centre the bilinear sample is the texel; half way it is the mean.
  EXPECT_FLOAT_EQ(t.SampleLevel(0, 2.5f / 8, 1.5f / 4), texels[1 * 8 + 2] / 255.0f);
  EXPECT_FLOAT_EQ(t.SampleLevel(0, 3.0f / 8, 1.5f / 4), (texels[10] + texels[11]) / 510.0f);
  // Trilinear: lod 0.5 is the mean of levels 0 and 1.
  const float s = 1.0f / 8, u = 1.0f / 4;
  EXPECT_FLOAT_EQ(t.Sample(s, u, 0.5f), 0.5f * (t.SampleLevel(0, s, u) + t.SampleLevel(1, s, u)));
  EXPECT_FLOAT_EQ(t.Sample(s, u, -3.0f), t.SampleLevel(0, s, u));
  EXPECT_FLOAT_EQ(t.Sample(s, u, 99.0f), t.SampleLevel(3, s, u));
  // Repeat wraps, clamp holds the edge.
  const Texture r(8, 4, texels, Texture::Wrap::kRepeat);
  EXPECT_FLOAT_EQ(r.SampleLevel(0, 1.0f + 2.5f / 8, 1.5f / 4),
                  t.SampleLevel(0, 2.5f / 8, 1.5f / 4));
  EXPECT_FLOAT_EQ(t.SampleLevel(0, 1.5f, 0.5f / 4), texels[7] / 255.0f);
}

// The renderer's eight-lane sampler gives Sample()'s bits: in the texture, past its edges
// (clamped), at every level, at integer lods (blend 0), at and beyond the last level, and below 0.
TEST(Texture, LaneSamplingGivesTheScalarBits) {
  ASSERT_TRUE(simd::IsaAvailable(simd::Isa::kAvx2)) << "this machine class has AVX2";
  std::mt19937 rng(5);
  std::vector<uint8_t> texels(37 * 1030);
  for (uint8_t& v : texels) v = static_cast<uint8_t>(rng());
  const Texture t(37, 1030, texels, Texture::Wrap::kClamp);
  ASSERT_TRUE(t.HasLaneSampling());
  ASSERT_EQ(t.num_levels(), 11);  // 1030 rows halve ten times
  EXPECT_FALSE(Texture(37, 1030, texels, Texture::Wrap::kRepeat).HasLaneSampling());
  std::uniform_real_distribution<float> coordinate(-0.2f, 1.2f), level(-1.0f, 12.0f);
  int compared = 0;
  for (int round = 0; round < 4000; ++round) {
    float s[8], u[8], lod[8], lanes[8];
    for (int i = 0; i < 8; ++i) {
      s[i] = coordinate(rng);
      u[i] = coordinate(rng);
      lod[i] = level(rng);
    }
    // Every few rounds: the exact edges of the three cases.
    if (round % 4 == 0) {
      const float edges[8] = {0.0f, -0.0f, 1.0f, 3.0f, 10.0f, 11.0f, 1e-30f, 9.999999f};
      std::memcpy(lod, edges, sizeof(lod));
    }
    t.SampleAvx2(s, u, lod, lanes);
    for (int i = 0; i < 8; ++i) {
      const float scalar = t.Sample(s[i], u[i], lod[i]);
      ASSERT_EQ(std::memcmp(&scalar, &lanes[i], sizeof(float)), 0)
          << "s " << s[i] << " t " << u[i] << " lod " << lod[i] << ": " << scalar << " vs "
          << lanes[i];
      ++compared;
    }
  }
  EXPECT_EQ(compared, 32000);
}

TEST(ProceduralTexture, SeededDeterministicWithCornersAtEveryScale) {
  ProceduralTextureParams params;
  const int w = 800, h = 400;  // 8 m x 4 m at 100 texels/m
  const auto a = MakeProceduralTexture(params, 3, "wall", w, h);
  EXPECT_EQ(a, MakeProceduralTexture(params, 3, "wall", w, h));
  EXPECT_NE(a, MakeProceduralTexture(params, 4, "wall", w, h));
  EXPECT_NE(a, MakeProceduralTexture(params, 3, "floor", w, h));
  // Shi-Tomasi corners on the full texture and on its 1/4 and 1/16 mip levels.
  const Texture texture(w, h, a, Texture::Wrap::kClamp);
  for (int level : {0, 2, 4}) {
    std::vector<uint8_t> texels = texture.LevelImage(level);
    const cv::Mat image(texture.level_height(level), texture.level_width(level), CV_8UC1,
                        texels.data());
    std::vector<cv::Point2f> corners;
    cv::goodFeaturesToTrack(image, corners, 1000, 0.05, 3);
    EXPECT_GE(corners.size(), level == 4 ? 40u : 200u) << "level " << level;
  }
  for (const char* pattern : {"noise", "checker", "blobs"}) {
    params.pattern = pattern;
    const auto t = MakeProceduralTexture(params, 3, "wall", w, h);
    const auto [lo, hi] = std::minmax_element(t.begin(), t.end());
    EXPECT_GT(*hi - *lo, 150) << pattern;
  }
}

TEST(BoxWorlds, FacesAndTexelDensity) {
  struct Case {
    const char* type;
    size_t faces;
  };
  for (const Case c : {Case{"room", 6}, Case{"corridor", 4}, Case{"ground_walls", 5}}) {
    auto world = Registry<World>::Get().Create(
        nlohmann::json{{"type", c.type}, {"texture", {{"texels_per_m", 20}}}});
    ASSERT_TRUE(world.ok()) << world.status().message();
    EXPECT_EQ((*world)->surfaces().size(), c.faces) << c.type;
    EXPECT_EQ((*world)->num_triangles(), 2 * c.faces);
    for (size_t s = 0; s < c.faces; ++s) {
      EXPECT_NEAR((*world)->TexelsPerMetre(s, 0), 20.0, 0.2) << c.type << " face " << s;
    }
  }
  auto bad = Registry<World>::Get().Create(
      nlohmann::json{{"type", "room"}, {"min", {0, 0, 0}}, {"max", {1, -1, 1}}});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(std::string(bad.status().message()).find("max[1]"), std::string::npos)
      << bad.status().message();
}

// A unit quad in OBJ with a 4 x 2 PNG texture.
std::string WriteQuadObj(bool with_image) {
  const std::string dir = TempDir();
  cv::Mat image(2, 4, CV_8UC1);
  for (int i = 0; i < 8; ++i) image.data[i] = static_cast<uint8_t>(30 * i);
  if (with_image) cv::imwrite(dir + "/quad.png", image);
  std::ofstream(dir + "/quad.mtl") << "newmtl tiles\nKd 1 1 1\nmap_Kd quad.png\n"
                                   << "newmtl plain\nKd 0.5 0.5 0.5\n";
  std::ofstream(dir + "/quad.obj") << "mtllib quad.mtl\n"
                                   << "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 0 1 0\nv 0 0 1\n"
                                   << "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                                   << "usemtl tiles\nf 1/1 2/2 3/3 4/4\n"
                                   << "usemtl plain\nf 1 2 5\n";
  return dir + "/quad.obj";
}

TEST(ObjWorld, MaterialsTexturesAndPlacement) {
  const std::string file = WriteQuadObj(true);
  auto world = Registry<World>::Get().Create(
      nlohmann::json{{"type", "obj_mesh"},
                     {"file", file},
                     {"scale", 2.0},
                     {"T_GM", {{1, 0, 0, 10}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}}});
  ASSERT_TRUE(world.ok()) << world.status().message();
  ASSERT_EQ((*world)->surfaces().size(), 2u);
  const Surface& tiles = (*world)->surfaces()[0];
  EXPECT_EQ(tiles.name, "tiles");
  EXPECT_EQ(tiles.triangles.size(), 2u);          // the quad, triangulated
  EXPECT_FLOAT_EQ(tiles.vertices[1].x(), 14.0f);  // 2 * 2 + 10
  const Texture& texture = (*world)->textures()[tiles.texture];
  EXPECT_EQ(texture.width(), 4);
  EXPECT_EQ(texture.height(), 2);
  // OBJ's vt v grows up: vt (0, 0) is the image's bottom-left texel (row 1).
  EXPECT_FLOAT_EQ(tiles.st[0][0].y(), 1.0f);
  EXPECT_EQ(texture.Texel(0, 0, 1), 120);
  const Surface& plain = (*world)->surfaces()[1];
  EXPECT_NEAR((*world)->textures()[plain.texture].Texel(0, 0, 0), 128, 1);  // Kd 0.5
}

TEST(ObjWorld, ErrorsNameTheFile) {
  auto missing = Registry<World>::Get().Create(
      nlohmann::json{{"type", "obj_mesh"}, {"file", TempDir() + "/none.obj"}});
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(std::string(missing.status().message()).find("none.obj"), std::string::npos);
  std::remove((TempDir() + "/quad.png").c_str());
  const std::string file = WriteQuadObj(false);
  auto no_texture =
      Registry<World>::Get().Create(nlohmann::json{{"type", "obj_mesh"}, {"file", file}});
  ASSERT_FALSE(no_texture.ok());
  EXPECT_NE(std::string(no_texture.status().message()).find("quad.png"), std::string::npos)
      << no_texture.status().message();
  // Faces whose indices run past the file's vertex or texture-coordinate lists.
  const std::string far_vertex = TempDir() + "/far_vertex.obj";
  std::ofstream(far_vertex) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 700000\n";
  auto vertex = Registry<World>::Get().Create({{"type", "obj_mesh"}, {"file", far_vertex}});
  ASSERT_FALSE(vertex.ok());
  EXPECT_THAT(std::string(vertex.status().message()),
              ::testing::HasSubstr("far_vertex.obj: shape \"\" face 0 (after triangulation) uses "
                                   "vertex 700000, and the file has 3 vertices (v lines)"));
  const std::string far_texcoord = TempDir() + "/far_texcoord.obj";
  std::ofstream(far_texcoord) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/9\n";
  auto texcoord = Registry<World>::Get().Create({{"type", "obj_mesh"}, {"file", far_texcoord}});
  ASSERT_FALSE(texcoord.ok());
  EXPECT_THAT(std::string(texcoord.status().message()),
              ::testing::HasSubstr("uses texture coordinate 9, and the file has 1 texture "
                                   "coordinates (vt lines)"));
}

TEST(FromWorldMap, PointsOnTheSurfacesAtTextureCorners) {
  auto world = Registry<World>::Get().Create(nlohmann::json{{"type", "room"}});
  ASSERT_TRUE(world.ok());
  auto generator = Registry<FeatureMapGenerator>::Get().Create(
      nlohmann::json{{"type", "from_world"}, {"points_per_m2", 2.0}});
  ASSERT_TRUE(generator.ok()) << generator.status().message();
  MapGenerationContext context;
  context.world = world->get();
  auto map = (*generator)->Generate(context);
  ASSERT_TRUE(map.ok()) << map.status().message();
  // 320 m^2 of room surface at up to 2 points per m^2.
  EXPECT_GT(map->size(), 400u);
  EXPECT_LE(map->size(), 640u);
  for (size_t i = 0; i < map->size(); ++i) {
    const Eigen::Vector3d& p = map->position(i);
    const bool on_face = std::abs(std::abs(p.x()) - 5) < 1e-5 ||
                         std::abs(std::abs(p.y()) - 5) < 1e-5 || std::abs(p.z()) < 1e-5 ||
                         std::abs(p.z() - 3) < 1e-5;
    EXPECT_TRUE(on_face) << p.transpose();
  }
  // Without a world the generator says what it needs.
  context.world = nullptr;
  auto none = (*generator)->Generate(context);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(std::string(none.status().message()).find("world"), std::string::npos);
}

}  // namespace
}  // namespace visim
