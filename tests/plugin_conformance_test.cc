// Walks every plugin registered in the default simulator and checks that it builds from its
// default config (plus a test file where the plugin needs one), that its default config resolves
// to itself, and that it passes the generic checks of its category. A new category or plugin is
// covered automatically; a category without checks here fails the test, so none slips through.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "camera/camera_model.h"
#include "features/feature_map_generator.h"
#include "features/test/test_scene.h"
#include "gtest/gtest.h"
#include "noise/noise_process.h"
#include "noise/random_stream.h"
#include "plugins/catalog.h"
#include "plugins/registry.h"
#include "render/image_renderer.h"
#include "sim/output_sink.h"
#include "trajectory/trajectory.h"
#include "world/world.h"

namespace visim {
namespace {

constexpr char kPoseFile[] = "trajectory/testdata/tum_corridor1_t0ns_qnorm.txt";

// A small point file for the map loader.
std::string PointFile() {
  const std::string path = ::testing::TempDir() + "/conformance_points.txt";
  std::ofstream out(path);
  for (int i = 0; i < 50; ++i) out << i * 0.1 << " " << -0.05 * i << " " << 5.0 + 0.01 * i << "\n";
  return path;
}

// A textured-less quad mesh for the OBJ world.
std::string ObjFile() {
  const std::string path = ::testing::TempDir() + "/conformance_quad.obj";
  std::ofstream(path) << "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3 4\n";
  return path;
}

// The default config, with the inputs some plugins cannot do without.
nlohmann::json ConfigFor(const PluginInfo& plugin) {
  nlohmann::json config = plugin.default_config;
  for (const char* key : {"file", "path"}) {
    if (config.contains(key) && config[key].is_string() && config[key].get<std::string>().empty()) {
      config[key] = plugin.name == "from_file"  ? PointFile()
                    : plugin.name == "obj_mesh" ? ObjFile()
                                                : kPoseFile;
    }
  }
  return config;
}

void CheckTrajectoryConcurrently(const Trajectory& trajectory);

// The default room, for the plugins that read a world.
const World& TestWorld() {
  static const World* world = [] {
    auto made =
        Registry<World>::Get().Create({{"type", "room"}, {"texture", {{"texels_per_m", 20}}}});
    EXPECT_TRUE(made.ok()) << made.status();
    return made->release();
  }();
  return *world;
}

bool Finite(const Eigen::MatrixXd& m) { return m.allFinite(); }

// Runs `work(thread)` on two threads at once and on this thread alone; each returns what it
// computed, which must not depend on the other thread (the plugin interfaces promise that const
// methods may run concurrently). Under ThreadSanitizer a data race in the plugin fails the test.
template <typename Result>
void ExpectSameFromTwoThreads(const std::function<Result()>& work) {
  const Result alone = work();
  Result first, second;
  std::thread a([&] { first = work(); });
  std::thread b([&] { second = work(); });
  a.join();
  b.join();
  EXPECT_TRUE(first == alone);
  EXPECT_TRUE(second == alone);
}

void CheckTrajectoryConcurrently(const Trajectory& trajectory) {
  const TimeRange range = trajectory.valid_range();
  ExpectSameFromTwoThreads<std::vector<double>>([&] {
    std::vector<double> values;
    std::vector<TimeNs> times;
    for (int i = 0; i <= 400; ++i) times.push_back(range.begin + range.duration() / 400 * i);
    std::vector<Kinematics> sorted(times.size());
    const bool ok = trajectory.EvaluateSorted(times, Derivatives::kAcceleration, sorted.data());
    values.push_back(ok ? 1.0 : 0.0);
    for (size_t i = 0; i < times.size(); ++i) {
      Kinematics k;
      if (!trajectory.Evaluate(times[i], Derivatives::kAcceleration, &k)) continue;
      for (const Kinematics* x : {&k, &sorted[i]}) {
        values.insert(values.end(), x->p_GI.data(), x->p_GI.data() + 3);
        values.insert(values.end(), x->R_GI.data(), x->R_GI.data() + 9);
        values.insert(values.end(), x->a_G.data(), x->a_G.data() + 3);
        values.insert(values.end(), x->w_I.data(), x->w_I.data() + 3);
      }
    }
    return values;
  });
}

void CheckCameraModelConcurrently(const CameraModel& camera) {
  ExpectSameFromTwoThreads<std::vector<double>>([&] {
    std::vector<double> values;
    std::vector<Eigen::Vector3d> points;
    for (int i = 0; i < 200; ++i) {
      Eigen::Vector3d bearing;
      const Eigen::Vector2d pixel((i % 20 + 0.5) * camera.width() / 20.0,
                                  (i / 20 + 0.5) * camera.height() / 10.0);
      if (camera.Unproject(pixel, &bearing)) points.push_back((2.0 + 0.01 * i) * bearing);
    }
    std::vector<Eigen::Vector2d> uv(points.size());
    std::vector<uint8_t> valid(points.size());
    camera.ProjectBatch(points, uv.data(), valid.data());
    for (size_t i = 0; i < points.size(); ++i) {
      Eigen::Vector2d single;
      Eigen::Matrix<double, 2, 3> J;
      const bool projected = camera.Project(points[i], &single, &J);
      values.push_back(projected);
      if (projected) values.insert(values.end(), {single.x(), single.y(), J(0, 0), J(1, 2)});
      values.push_back(valid[i]);
      if (valid[i]) values.insert(values.end(), {uv[i].x(), uv[i].y()});
    }
    return values;
  });
}

void CheckTrajectory(const nlohmann::json& config) {
  auto made = Registry<Trajectory>::Get().Create(config, "trajectory");
  ASSERT_TRUE(made.ok()) << made.status();
  const Trajectory& trajectory = **made;
  const TimeRange range = trajectory.valid_range();
  ASSERT_GT(range.end, range.begin);
  for (TimeNs t : {range.begin, range.begin + range.duration() / 3, range.end}) {
    Kinematics k;
    ASSERT_TRUE(trajectory.Evaluate(t, Derivatives::kAcceleration, &k)) << t;
    EXPECT_TRUE(Finite(k.R_GI) && Finite(k.p_GI) && Finite(k.w_I) && Finite(k.v_G) &&
                Finite(k.alpha_I) && Finite(k.a_G));
    EXPECT_LT((k.R_GI.transpose() * k.R_GI - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(),
              1e-12);
  }
  Kinematics outside;
  EXPECT_FALSE(trajectory.Evaluate(range.end + 1, Derivatives::kPose, &outside));
  EXPECT_FALSE(trajectory.KinematicsAt(range.begin - 1).ok());
  CheckTrajectoryConcurrently(trajectory);
}

void CheckCameraModel(const nlohmann::json& config) {
  auto made = Registry<CameraModel>::Get().Create(config, "model");
  ASSERT_TRUE(made.ok()) << made.status();
  const CameraModel& camera = **made;
  // A pixel off the centre: unproject, project back, and compare the Jacobian with central
  // differences at that point.
  const Eigen::Vector2d pixel(0.4 * camera.width(), 0.6 * camera.height());
  Eigen::Vector3d bearing;
  ASSERT_TRUE(camera.Unproject(pixel, &bearing));
  const Eigen::Vector3d p = 3.0 * bearing;
  Eigen::Vector2d uv;
  Eigen::Matrix<double, 2, 3> J;
  ASSERT_TRUE(camera.Project(p, &uv, &J));
  EXPECT_LT((uv - pixel).norm(), 1e-9);
  const double h = 1e-6;
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector2d plus, minus;
    ASSERT_TRUE(camera.Project(p + h * Eigen::Vector3d::Unit(i), &plus));
    ASSERT_TRUE(camera.Project(p - h * Eigen::Vector3d::Unit(i), &minus));
    EXPECT_LT(((plus - minus) / (2 * h) - J.col(i)).norm(), 1e-5 * (1.0 + J.col(i).norm()));
  }
  CheckCameraModelConcurrently(camera);
}

void CheckNoiseProcess(const nlohmann::json& config) {
  auto made = Registry<NoiseProcess>::Get().Create(config, "noise");
  ASSERT_TRUE(made.ok()) << made.status();
  NoiseProcess& process = **made;
  RandomStream stream(1, "conformance");
  process.Start(0.0025, &stream);
  for (int i = 0; i < 100; ++i) {
    Eigen::Vector3d value(0.1, -0.2, 9.81), bias = Eigen::Vector3d::Zero();
    process.AddToSample(&stream, &value, &bias);
    EXPECT_TRUE(value.allFinite() && bias.allFinite());
    process.Propagate(&stream);
  }
}

void CheckFeatureMap(const nlohmann::json& config) {
  auto made = Registry<FeatureMapGenerator>::Get().Create(config, "feature_map");
  ASSERT_TRUE(made.ok()) << made.status();
  auto trajectory = Registry<Trajectory>::Get().Create({{"type", "lissajous"}, {"duration_s", 5}});
  ASSERT_TRUE(trajectory.ok()) << trajectory.status();
  testing::TestPinhole camera;  // a forward-looking pinhole for the map generators
  MapGenerationContext context;
  context.trajectory = trajectory->get();
  MapGenerationCamera view;
  view.camera = &camera;
  view.R_IC << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // optical axis along the body's forward x
  context.cameras.push_back(view);
  context.world = &TestWorld();
  auto map = (*made)->Generate(context);
  ASSERT_TRUE(map.ok()) << map.status();
  EXPECT_GT(map->size(), 0u);
  for (size_t i = 0; i < map->size(); ++i) EXPECT_TRUE(map->position(i).allFinite());
}

void CheckOutput(const nlohmann::json& config) {
  auto made = Registry<OutputSink>::Get().Create(config, "output");
  ASSERT_TRUE(made.ok()) << made.status();
  auto trajectory = Registry<Trajectory>::Get().Create({{"type", "static"}, {"duration_s", 1}});
  ASSERT_TRUE(trajectory.ok());
  const std::string dir =
      ::testing::TempDir() + "/conformance_out_" + config["type"].get<std::string>();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  OutputContext context;
  context.dir = dir;
  context.trajectory = trajectory->get();
  context.simulated = (*trajectory)->valid_range();
  context.calibration_true = nlohmann::json::object();
  context.calibration_perturbed = nlohmann::json::object();
  ASSERT_TRUE((*made)->Open(context).ok());
  // The parts the output threads feed: real and distinct (two threads on one would race).
  std::vector<EventSink*> parts = (*made)->Parts();
  for (EventSink* part : parts) EXPECT_NE(part, nullptr);
  std::sort(parts.begin(), parts.end());
  EXPECT_EQ(std::adjacent_find(parts.begin(), parts.end()), parts.end());
  nlohmann::json summary;
  const absl::Status closed = (*made)->Close(&summary);
  EXPECT_TRUE(closed.ok()) << closed;
}

// A world is valid geometry, and its const methods give the same answers from several threads.
void CheckWorld(const nlohmann::json& config) {
  auto made = Registry<World>::Get().Create(config, "world");
  ASSERT_TRUE(made.ok()) << made.status();
  const World& world = **made;
  ASSERT_FALSE(world.surfaces().empty());
  ASSERT_FALSE(world.textures().empty());
  for (size_t s = 0; s < world.surfaces().size(); ++s) {
    const Surface& surface = world.surfaces()[s];
    for (const Eigen::Vector3f& v : surface.vertices) EXPECT_TRUE(v.allFinite());
    // 0 where a mesh has no texture coordinates.
    for (size_t t = 0; t < surface.triangles.size(); ++t) EXPECT_GE(world.TexelsPerMetre(s, t), 0);
  }
  auto samples = [&world] {
    std::vector<float> out;
    for (const Texture& texture : world.textures()) {
      for (int i = 0; i < 2000; ++i) out.push_back(texture.Sample(i * 7e-4f, i * 3e-4f, i * 1e-3f));
    }
    return out;
  };
  ExpectSameFromTwoThreads<std::vector<float>>(samples);
}

// A renderer draws the default room through a pinhole from inside it.
void CheckRenderer(const nlohmann::json& config) {
  auto made = Registry<ImageRenderer>::Get().Create(config, "render");
  ASSERT_TRUE(made.ok()) << made.status();
  auto trajectory = Registry<Trajectory>::Get().Create(
      {{"type", "static"}, {"duration_s", 1}, {"position", {0, 0, 1.5}}});
  ASSERT_TRUE(trajectory.ok()) << trajectory.status();
  auto lens = Registry<CameraModel>::Get().Create({{"type", "pinhole"},
                                                   {"width", 64},
                                                   {"height", 48},
                                                   {"fx", 50},
                                                   {"fy", 50},
                                                   {"cx", 31.5},
                                                   {"cy", 23.5}});
  ASSERT_TRUE(lens.ok()) << lens.status();
  RenderSetup setup;
  setup.world = &TestWorld();
  setup.trajectory = trajectory->get();
  setup.cameras = {RenderCamera{"cam0", lens->get()}};
  ASSERT_TRUE((*made)->Prepare(setup).ok());
  ASSERT_TRUE((*made)->Renders(0));
  RenderedImage image;
  ASSERT_TRUE((*made)->Render(0, (*trajectory)->valid_range().begin, &image));
  EXPECT_EQ(image.width, 64);
  EXPECT_EQ(image.height, 48);
  EXPECT_EQ(image.pixels.size(), image.stride_bytes() * 48);
  int lit = 0;
  for (float v : image.linear) lit += v > 0.0f;
  EXPECT_EQ(lit, 64 * 48) << "every ray from inside the room hits a textured face";
}

struct CategoryChecks {
  std::function<void(const nlohmann::json&)> check;
  std::function<nlohmann::json(const nlohmann::json&, ConfigErrors*)> resolve;
};

template <typename Interface>
CategoryChecks ChecksOf(void (*check)(const nlohmann::json&)) {
  return {check, [](const nlohmann::json& config, ConfigErrors* errors) {
            return Registry<Interface>::Get().Resolve(config, "", errors);
          }};
}

const std::map<std::string, CategoryChecks>& Checks() {
  static const auto* checks = new std::map<std::string, CategoryChecks>{
      {Trajectory::kCategory, ChecksOf<Trajectory>(CheckTrajectory)},
      {CameraModel::kCategory, ChecksOf<CameraModel>(CheckCameraModel)},
      {NoiseProcess::kCategory, ChecksOf<NoiseProcess>(CheckNoiseProcess)},
      {FeatureMapGenerator::kCategory, ChecksOf<FeatureMapGenerator>(CheckFeatureMap)},
      {OutputSink::kCategory, ChecksOf<OutputSink>(CheckOutput)},
      {World::kCategory, ChecksOf<World>(CheckWorld)},
      {ImageRenderer::kCategory, ChecksOf<ImageRenderer>(CheckRenderer)},
  };
  return *checks;
}

TEST(PluginConformanceTest, EveryCategoryHasChecksAndPlugins) {
  const auto categories = AllCategories();
  EXPECT_GE(categories.size(), Checks().size());
  for (const CategoryInfo& category : categories) {
    EXPECT_TRUE(Checks().count(category.name)) << "no conformance checks for " << category.name;
    EXPECT_FALSE(category.list().empty()) << category.name;
  }
}

TEST(PluginConformanceTest, EveryPluginBuildsFromItsDefaultsAndPassesItsCategoryChecks) {
  int checked = 0;
  for (const CategoryInfo& category : AllCategories()) {
    auto check = Checks().find(category.name);
    if (check == Checks().end()) continue;
    for (const PluginInfo& plugin : category.list()) {
      SCOPED_TRACE(category.name + "/" + plugin.name);
      check->second.check(ConfigFor(plugin));
      ++checked;
    }
  }
  // 5 trajectories, 5 lenses, 7 noise processes, 3 maps, 4 outputs, 4 worlds, 1 renderer
  EXPECT_GE(checked, 29);
}

// Resolving a default config must give it back unchanged: what --list_plugins prints is what a
// scene that names only the type (and the files it needs) gets.
TEST(PluginConformanceTest, DefaultConfigsAreFixedPointsOfResolution) {
  for (const CategoryInfo& category : AllCategories()) {
    auto checks = Checks().find(category.name);
    if (checks == Checks().end()) continue;
    for (const PluginInfo& plugin : category.list()) {
      SCOPED_TRACE(category.name + "/" + plugin.name);
      const nlohmann::json config = ConfigFor(plugin);
      ConfigErrors errors;
      const nlohmann::json resolved = checks->second.resolve(config, &errors);
      ASSERT_TRUE(errors.empty()) << errors.ToStatus("resolve");
      EXPECT_EQ(resolved, config);
    }
  }
}

}  // namespace
}  // namespace visim
