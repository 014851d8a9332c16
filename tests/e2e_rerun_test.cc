// resolved_config.json reproduces its folder: for every example scene of configs/ (and the
// embedded default), a run from one working folder, then a run of its resolved_config.json from
// another, give byte-identical folders (timing.json aside). Input paths follow one rule: relative
// to the scene file's folder, with a relative --config taken from the caller's folder; output
// names stay as given.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "base/json_file.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/e2e_util.h"
#include "tests/tool_runner.h"

namespace visim::e2e {
namespace {

using ::testing::HasSubstr;
using ::visim::testing::MakeTempDir;
using ::visim::testing::ReadTextFile;
using ::visim::testing::RunTool;
using ::visim::testing::ToolResult;
using ::visim::testing::WriteTextFile;

namespace fs = std::filesystem;

std::string Simulate() { return fs::absolute("tools/simulate").string(); }

// Runs the tool in `cwd` with `args`; expects success.
void SimulateIn(const std::string& cwd, const std::string& args) {
  const ToolResult r = RunTool("cd " + cwd + " && " + Simulate() + " " + args);
  ASSERT_EQ(r.exit_code, 0) << args << "\n" << r.output;
}

void ExpectSameFolders(const std::string& a, const std::string& b) {
  std::map<std::string, std::string> fa = ReadFolder(a), fb = ReadFolder(b);
  ASSERT_TRUE(fa.count("resolved_config.json")) << a;
  fa.erase("timing.json");
  fb.erase("timing.json");
  ASSERT_EQ(fa.size(), fb.size());
  for (const auto& [name, bytes] : fa) {
    ASSERT_TRUE(fb.count(name)) << name;
    EXPECT_TRUE(bytes == fb.at(name)) << name << " differs between " << a << " and " << b;
  }
}

class RerunTest : public ::testing::TestWithParam<const char*> {};

TEST_P(RerunTest, ResolvedConfigReproducesTheFolderFromAnotherFolder) {
  const std::string name = GetParam();
  const std::string dir = MakeTempDir("rerun_" + name);
  // The example scene, shortened, in a configs/ folder of its own beside a trajectory/ folder, so
  // its relative trajectory file ("../trajectory/...") resolves from the scene's folder only.
  absl::StatusOr<nlohmann::json> scene = ExampleSceneJson(name);
  ASSERT_TRUE(scene.ok()) << scene.status();
  const bool images = scene->contains("render");
  (*scene)["duration_s"] = images ? 0.5 : 5.0;
  fs::create_directories(dir + "/configs");
  fs::create_directories(dir + "/first");
  fs::create_directories(dir + "/second");
  fs::create_directory_symlink(fs::absolute("trajectory"), dir + "/trajectory");
  WriteTextFile(dir + "/configs/" + name + ".json", scene->dump(2));
  // A relative --config, relative to the caller's folder (not the scene's).
  SimulateIn(dir + "/first", "--config=../configs/" + name + ".json --out=out");
  const std::string first = dir + "/first/out";
  absl::StatusOr<nlohmann::json> resolved = ReadJsonFile(first + "/resolved_config.json");
  ASSERT_TRUE(resolved.ok()) << resolved.status();
  if (resolved->contains("trajectory") && (*resolved)["trajectory"].contains("file")) {
    const std::string file = (*resolved)["trajectory"]["file"];
    EXPECT_TRUE(fs::path(file).is_absolute()) << file;
    EXPECT_TRUE(fs::exists(file)) << file;
  }
  for (const auto& output : (*resolved)["outputs"]) {
    if (output.contains("file")) {
      EXPECT_FALSE(fs::path(output["file"].get<std::string>()).is_absolute()) << output;
    }
  }
  SimulateIn(dir + "/second", "--config=" + first + "/resolved_config.json --out=out");
  ExpectSameFolders(first, dir + "/second/out");
}

INSTANTIATE_TEST_SUITE_P(ExampleScenes, RerunTest,
                         ::testing::Values("camera_only", "default", "imu_only",
                                           "tum_corridor_4cams", "tum_corridor_images",
                                           "tum_corridor_mono", "tum_corridor_stereo",
                                           "tum_corridor_stereo_fisheye_images"));

TEST(RerunDefaultTest, EmbeddedDefaultSceneReruns) {
  const std::string dir = MakeTempDir("rerun_default");
  fs::create_directories(dir + "/second");
  SimulateIn(dir, "--out=first");
  SimulateIn(dir + "/second", "--config=" + dir + "/first/resolved_config.json --out=out");
  ExpectSameFolders(dir + "/first", dir + "/second/out");
}

// A camera without a name runs as cam<index>; the resolved config says so instead of "", and
// still reproduces the folder.
TEST(RerunDefaultTest, UnnamedCamerasAreNamedInTheResolvedConfig) {
  const std::string dir = MakeTempDir("rerun_unnamed");
  fs::create_directories(dir + "/second");
  WriteTextFile(dir + "/scene.json", R"({"trajectory": {"type": "circle"}, "imu": {},
      "duration_s": 2, "cameras": {"use_stereo": false, "cameras": [{}, {"name": "left"}, {}]}})");
  SimulateIn(dir, "--config=scene.json --out=first");
  absl::StatusOr<nlohmann::json> resolved = ReadJsonFile(dir + "/first/resolved_config.json");
  ASSERT_TRUE(resolved.ok()) << resolved.status();
  std::vector<std::string> names;
  for (const auto& camera : (*resolved)["cameras"]["cameras"]) names.push_back(camera["name"]);
  EXPECT_EQ(names, (std::vector<std::string>{"cam0", "left", "cam2"}));
  SimulateIn(dir + "/second", "--config=" + dir + "/first/resolved_config.json --out=out");
  ExpectSameFolders(dir + "/first", dir + "/second/out");
}

// feature_map.from_file's path was read relative to the working folder; it is relative to the
// scene file's folder like every other input path.
TEST(RerunDefaultTest, MapFilePathIsRelativeToTheScene) {
  const std::string dir = MakeTempDir("map_file_relative");
  fs::create_directories(dir + "/scene");
  std::string points;
  for (int i = 0; i < 200; ++i) {
    points += std::to_string(-20 + (i % 20) * 2) + " " + std::to_string(-20 + (i / 20) * 4) + " " +
              std::to_string(i % 3) + "\n";
  }
  WriteTextFile(dir + "/scene/points.txt", points);
  absl::StatusOr<nlohmann::json> scene = ExampleSceneJson("default");
  ASSERT_TRUE(scene.ok()) << scene.status();
  (*scene)["duration_s"] = 2.0;
  (*scene)["feature_map"] = {{"type", "from_file"}, {"path", "points.txt"}};
  WriteTextFile(dir + "/scene/scene.json", scene->dump(2));
  SimulateIn(dir, "--config=scene/scene.json --out=out");
  absl::StatusOr<nlohmann::json> resolved = ReadJsonFile(dir + "/out/resolved_config.json");
  ASSERT_TRUE(resolved.ok()) << resolved.status();
  EXPECT_EQ((*resolved)["feature_map"]["path"].get<std::string>(),
            fs::path(dir + "/scene/points.txt").lexically_normal().string());
  EXPECT_THAT(ReadTextFile(dir + "/out/mav0/pointcloud0/data.csv"), HasSubstr("\n"));
}

}  // namespace
}  // namespace visim::e2e
