// The `simulate` command line: exit codes, error messages, plugin listing and custom plugins.

#include <filesystem>
#include <set>
#include <string>
#include <utility>

#include "absl/strings/match.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/tool_runner.h"

namespace visim::testing {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

constexpr char kSimulate[] = "tools/simulate";
constexpr char kFigureEightSimulate[] = "examples/custom_plugin/simulate_with_figure_eight";
constexpr char kFigureEightLibrary[] = "examples/custom_plugin/figure_eight_plugin.so";

TEST(SimulateToolTest, GoodConfigExitsZeroAndWritesOutputs) {
  const std::string dir = MakeTempDir("good");
  WriteTextFile(dir + "/scene.json", R"({"trajectory": {"type": "figure_eight"}, "imu": {}})");
  const ToolResult r = RunTool(std::string(kFigureEightSimulate) + " --config=" + dir +
                               "/scene.json --out=" + dir + "/out");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/resolved_config.json"));
  EXPECT_THAT(ReadTextFile(dir + "/out/resolved_config.json"), HasSubstr("\"period_s\": 20.0"));
}

TEST(SimulateToolTest, MalformedJsonExitsTwoWithLineAndColumn) {
  const std::string dir = MakeTempDir("malformed");
  WriteTextFile(dir + "/scene.json",
                "{\n  \"trajectory\": {\"type\": \"figure_eight\"},\n  oops\n}");
  const ToolResult r = RunTool(std::string(kSimulate) + " --config=" + dir + "/scene.json");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("scene.json:3:3: malformed JSON"));
}

// --help lists the flags every tool shares (--progress, --huge_page_heap) with the tool's own;
// Abseil's default showed them only under --helpfull.
TEST(SimulateToolTest, HelpListsTheSharedFlags) {
  const ToolResult r = RunTool(std::string(kSimulate) + " --help 2>&1");
  EXPECT_THAT(r.output, ::testing::HasSubstr("--config (scene JSON file"));
  EXPECT_THAT(r.output, ::testing::HasSubstr("--progress (progress on stderr"));
  EXPECT_THAT(r.output, ::testing::HasSubstr("--progress_interval_s"));
  EXPECT_THAT(r.output, ::testing::HasSubstr("--huge_page_heap"));
  EXPECT_THAT(r.output, ::testing::Not(::testing::HasSubstr("Flags from absl")));
}

TEST(SimulateToolTest, MissingFileExitsTwo) {
  const ToolResult r = RunTool(std::string(kSimulate) + " --config=/nonexistent/scene.json");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("/nonexistent/scene.json: cannot open file"));
}

TEST(SimulateToolTest, BadConfigExitsTwoAndListsEveryError) {
  const std::string dir = MakeTempDir("badconfig");
  WriteTextFile(dir + "/scene.json",
                R"({"trajectory": {"type": "figure_eight", "period_s": -1, "colour": 3},
                    "seeds": {"perturb": "x"}})");
  const ToolResult r = RunTool(std::string(kFigureEightSimulate) + " --config=" + dir +
                               "/scene.json --out=" + dir + "/out");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("3 errors"));
  EXPECT_THAT(r.output, HasSubstr("trajectory.period_s: -1 is out of range"));
  EXPECT_THAT(r.output, HasSubstr("trajectory.colour: unknown key"));
  EXPECT_THAT(r.output, HasSubstr("seeds.perturb: expected an integer"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/out"));
  // Each error names the line its value is on.
  for (const auto& [path, line] : {std::pair<std::string, std::string>{"period_s", "(line 1)"},
                                   {"colour", "(line 1)"},
                                   {"seeds.perturb", "(line 2)"}}) {
    const size_t at = r.output.find(path + ": ");
    ASSERT_NE(at, std::string::npos) << r.output;
    const std::string error = r.output.substr(at, r.output.find('\n', at) - at);
    EXPECT_TRUE(absl::EndsWith(error, line)) << error;
  }
}

// 2 s of poses along x at 20 Hz, the trajectory of the scenes below.
std::string Poses() {
  std::string text = "# t x y z qx qy qz qw\n";
  for (int i = 0; i <= 40; ++i)
    text += std::to_string(0.05 * i) + " " + std::to_string(0.05 * i) + " 0 1 0 0 0 1\n";
  return text;
}

std::string PoseScene(const std::string& poses) {
  return R"({"trajectory": {"type": "bspline_se3", "file": ")" + poses +
         R"("}, "imu": {"rate_hz": 200}, "start_distance_m": 0})";
}

// An --out that is or holds a file the run reads would be replaced after the run, the inputs with
// it, and leave a resolved_config.json naming a deleted file: it is refused before anything runs,
// with --overwrite too, naming the input and where it was given.
TEST(SimulateToolTest, AnOutputFolderHoldingAnInputIsRefused) {
  namespace fs = std::filesystem;
  // Normal, as the resolved input paths the messages name.
  const std::string dir =
      std::filesystem::path(MakeTempDir("out_holds_input")).lexically_normal().string();
  const std::string simulate = std::string(kSimulate) + " --progress=none";
  fs::create_directories(dir + "/inp");
  WriteTextFile(dir + "/inp/good.txt", Poses());
  WriteTextFile(dir + "/inp/s.json", PoseScene("good.txt"));
  for (const char* overwrite : {"", " --overwrite"}) {
    const ToolResult r =
        RunTool(simulate + " --config=" + dir + "/inp/s.json --out=" + dir + "/inp" + overwrite);
    EXPECT_EQ(r.exit_code, 2) << overwrite << "\n" << r.output;
    EXPECT_THAT(r.output, HasSubstr(dir + "/inp: is or holds " + dir +
                                    "/inp/s.json, which this run reads (--config)"));
    EXPECT_THAT(r.output, HasSubstr("choose another --out"));
  }
  EXPECT_EQ(Listing(dir + "/inp"), (std::set<std::string>{"good.txt", "s.json"}));

  // The pose file alone, in a subfolder of --out; the scene file elsewhere.
  fs::create_directories(dir + "/data/poses");
  WriteTextFile(dir + "/data/poses/good.txt", Poses());
  WriteTextFile(dir + "/pose_scene.json", PoseScene("data/poses/good.txt"));
  const ToolResult pose = RunTool(simulate + " --config=" + dir + "/pose_scene.json --out=" + dir +
                                  "/data --overwrite");
  EXPECT_EQ(pose.exit_code, 2) << pose.output;
  EXPECT_THAT(pose.output, HasSubstr(dir + "/data/poses/good.txt, which this run reads "
                                           "(trajectory.file)"));

  // A link to the folder: the folder it leads to would be replaced.
  fs::create_directory_symlink("data", dir + "/data_link");
  const ToolResult linked_out = RunTool(simulate + " --config=" + dir +
                                        "/pose_scene.json --out=" + dir + "/data_link --overwrite");
  EXPECT_EQ(linked_out.exit_code, 2) << linked_out.output;
  EXPECT_THAT(linked_out.output, HasSubstr("(trajectory.file)"));

  // A scene naming its poses through a link to their folder: compared where the file is.
  fs::create_directory_symlink("data/poses", dir + "/poses_link");
  WriteTextFile(dir + "/via_link.json", PoseScene("poses_link/good.txt"));
  const ToolResult through_link =
      RunTool(simulate + " --config=" + dir + "/via_link.json --out=" + dir + "/data --overwrite");
  EXPECT_EQ(through_link.exit_code, 2) << through_link.output;
  EXPECT_THAT(through_link.output,
              HasSubstr(dir + "/poses_link/good.txt, which this run reads (trajectory.file)"));

  // A pose file that is itself a link inside --out: replacing the folder deletes the link.
  fs::create_directories(dir + "/links");
  fs::create_symlink("../data/poses/good.txt", dir + "/links/good.txt");
  WriteTextFile(dir + "/linked_file.json", PoseScene("links/good.txt"));
  const ToolResult linked_file = RunTool(simulate + " --config=" + dir +
                                         "/linked_file.json --out=" + dir + "/links --overwrite");
  EXPECT_EQ(linked_file.exit_code, 2) << linked_file.output;
  EXPECT_THAT(linked_file.output, HasSubstr("(trajectory.file)"));

  // The files an OBJ world names: its material library and the textures it names.
  fs::create_directories(dir + "/world/textures");
  WriteTextFile(dir + "/world/room.obj", "mtllib room.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  WriteTextFile(dir + "/world/room.mtl", "newmtl wall\nKd 1 1 1\nmap_Kd textures/wall.png\n");
  WriteTextFile(dir + "/world/textures/wall.png", "not read: the run is refused first");
  WriteTextFile(dir + "/world_scene.json",
                R"({"trajectory": {"type": "circle"}, "imu": {}, "duration_s": 1,
                    "world": {"type": "obj_mesh", "file": "world/room.obj"}})");
  const ToolResult texture =
      RunTool(simulate + " --config=" + dir + "/world_scene.json --out=" + dir +
              "/world/textures --overwrite");
  EXPECT_EQ(texture.exit_code, 2) << texture.output;
  EXPECT_THAT(texture.output, HasSubstr(dir + "/world/textures: is or holds " + dir +
                                        "/world/textures/wall.png, which this run reads (named "
                                        "by world.file)"));
  EXPECT_TRUE(fs::exists(dir + "/world/textures/wall.png"));

  // Beside its inputs the run writes as before, and they stay.
  const ToolResult beside =
      RunTool(simulate + " --config=" + dir + "/inp/s.json --out=" + dir + "/inp_out");
  EXPECT_EQ(beside.exit_code, 0) << beside.output;
  EXPECT_TRUE(fs::exists(dir + "/inp/good.txt"));
  EXPECT_THAT(ReadTextFile(dir + "/inp_out/resolved_config.json"),
              HasSubstr(dir + "/inp/good.txt"));
}

TEST(SimulateToolTest, AMissingValueIsPlacedInTheValueThatShouldHoldIt) {
  const std::string dir = MakeTempDir("missing_value");
  WriteTextFile(dir + "/scene.json",
                "{\n  \"trajectory\": {\n    \"type\": \"bspline_se3\"\n  }\n}\n");
  const ToolResult r = RunTool(std::string(kSimulate) + " --config=" + dir + "/scene.json");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output,
              HasSubstr("trajectory.file: required value is missing (trajectory at line 2)"));
}

TEST(SimulateToolTest, UnknownTypeListsRegisteredNames) {
  const std::string dir = MakeTempDir("unknown");
  WriteTextFile(dir + "/scene.json", R"({"trajectory": {"type": "warp_drive"}})");
  const ToolResult r = RunTool(std::string(kSimulate) + " --config=" + dir + "/scene.json");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("trajectory.type: unknown trajectory \"warp_drive\""));
  EXPECT_THAT(r.output, HasSubstr("registered: "));
  // A long name is cut in the message, as every echoed value is (base/echo.h).
  WriteTextFile(dir + "/long.json",
                "{\"trajectory\": {\"type\": \"" + std::string(300, 'x') + "\"}}");
  const ToolResult long_name = RunTool(std::string(kSimulate) + " --config=" + dir + "/long.json");
  EXPECT_EQ(long_name.exit_code, 2) << long_name.output;
  EXPECT_THAT(long_name.output, HasSubstr("... (300 bytes)"));
  EXPECT_EQ(long_name.output.find(std::string(100, 'x')), std::string::npos);
}

TEST(SimulateToolTest, BadUsageExitsTwo) {
  EXPECT_EQ(RunTool(std::string(kSimulate) + " --no_such_flag").exit_code, 2);
  EXPECT_EQ(RunTool(std::string(kSimulate) + " --seed=abc").exit_code, 2);
  // A negative seed was ignored without a word; so were limits of 0 or less.
  const ToolResult negative = RunTool(std::string(kSimulate) + " --seed=-3");
  EXPECT_EQ(negative.exit_code, 2);
  EXPECT_THAT(negative.output,
              HasSubstr("--seed=-3: expected a whole number from 0 to 18446744073709551615"));
  const ToolResult limit = RunTool(std::string(kSimulate) + " --max_memory_gb=-1");
  EXPECT_EQ(limit.exit_code, 2);
  EXPECT_THAT(limit.output, HasSubstr("--max_memory_gb=-1: expected a number of GB above 0"));
  EXPECT_EQ(RunTool(std::string(kSimulate) + " stray_argument").exit_code, 2);
}

TEST(SimulateToolTest, ListPluginsShowsCategoriesNamesAndDefaults) {
  const ToolResult r = RunTool(std::string(kFigureEightSimulate) + " --list_plugins");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("trajectory -- "));
  EXPECT_THAT(r.output, HasSubstr("figure_eight: example user plugin"));
  EXPECT_THAT(r.output, HasSubstr("\"type\":\"figure_eight\""));
}

TEST(SimulateToolTest, PrintConfigShowsResolvedDefaults) {
  const std::string dir = MakeTempDir("print");
  WriteTextFile(dir + "/scene.json", R"({"trajectory": {"type": "figure_eight"}, "imu": {}})");
  const ToolResult r = RunTool(std::string(kFigureEightSimulate) +
                               " --print_config --config=" + dir + "/scene.json");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("\"half_width_m\": 3.0"));
  EXPECT_THAT(r.output, HasSubstr("\"measurements\": 0"));
}

TEST(SimulateToolTest, CustomPluginLoadsFromSharedLibrary) {
  const std::string dir = MakeTempDir("shared");
  WriteTextFile(dir + "/scene.json", R"({"trajectory": {"type": "figure_eight"}, "imu": {}})");
  // The default binary does not know the plugin...
  EXPECT_EQ(RunTool(std::string(kSimulate) + " --config=" + dir + "/scene.json").exit_code, 2);
  // ...until its shared object is loaded.
  const ToolResult r = RunTool(std::string(kSimulate) + " --plugin=" + kFigureEightLibrary +
                               " --config=" + dir + "/scene.json --out=" + dir + "/out");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/summary.json"));
}

TEST(SimulateToolTest, MissingPluginLibraryExitsTwo) {
  const ToolResult r = RunTool(std::string(kSimulate) + " --plugin=/nonexistent/lib.so");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("cannot load plugin library"));
}

// The default binary keeps the plugins that bring large libraries in optional_plugins.so and
// loads it only when a config names one of them, or to list every plugin. The dynamic loader's
// own log (LD_DEBUG=files) shows which libraries a run opened.
TEST(SimulateToolTest, LargeLibrariesLoadOnlyWhenASceneNamesTheirPlugins) {
  const ToolResult plain = RunTool("LD_DEBUG=files " + std::string(kSimulate) + " --print_config");
  EXPECT_EQ(plain.exit_code, 0) << plain.output;
  EXPECT_THAT(plain.output, HasSubstr("file=libstdc++"));  // the log is there
  EXPECT_THAT(plain.output, Not(HasSubstr("optional_plugins.so")));
  EXPECT_THAT(plain.output, Not(HasSubstr("libembree3")));
  EXPECT_THAT(plain.output, Not(HasSubstr("libopencv")));

  const ToolResult listed = RunTool("LD_DEBUG=files " + std::string(kSimulate) + " --list_plugins");
  EXPECT_EQ(listed.exit_code, 0) << listed.output;
  EXPECT_THAT(listed.output, HasSubstr("file=libembree3"));
  EXPECT_THAT(listed.output, HasSubstr("embree: ray casting"));
  EXPECT_THAT(listed.output, HasSubstr("euroc_images: "));
  EXPECT_THAT(listed.output, HasSubstr("from_world: "));
  // Each plugin's documented parameters, e.g. the pose file of the spline.
  EXPECT_THAT(listed.output,
              HasSubstr("    file: pose file (relative: to the scene file's folder)"));
  EXPECT_THAT(listed.output, Not(HasSubstr("not listed")));

  // A name the binary lacks loads the library before the error lists what there is.
  const std::string dir = MakeTempDir("on_demand");
  WriteTextFile(dir + "/scene.json",
                R"({"trajectory": {"type": "circle"}, "imu": {}, "outputs": ["eurocc"]})");
  const ToolResult typo =
      RunTool(std::string(kSimulate) + " --print_config --config=" + dir + "/scene.json");
  EXPECT_EQ(typo.exit_code, 2) << typo.output;
  EXPECT_THAT(typo.output, HasSubstr("unknown output \"eurocc\" (registered: calibration, euroc, "
                                     "euroc_images"));
}

int CountOf(const std::string& text, const std::string& part) {
  int n = 0;
  for (size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
  return n;
}

// Without the library beside it (a copy of the binary alone), a scene that needs it fails with a
// message that names the library and says what to do.
TEST(SimulateToolTest, MissingOptionalPluginsLibraryIsNamed) {
  const std::string dir = MakeTempDir("alone");
  std::filesystem::copy_file(kSimulate, dir + "/simulate");
  std::filesystem::permissions(dir + "/simulate", std::filesystem::perms::owner_all);
  WriteTextFile(
      dir + "/scene.json",
      R"({"trajectory": {"type": "circle"}, "imu": {}, "outputs": ["euroc_images", "rosbag"]})");
  const ToolResult r =
      RunTool("env -u RUNFILES_DIR -u RUNFILES_MANIFEST_FILE -u TEST_SRCDIR " + dir +
              "/simulate --config=" + dir + "/scene.json --out=" + dir + "/out");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("unknown output \"euroc_images\""));
  EXPECT_THAT(r.output, HasSubstr("optional_plugins.so is neither beside"));
  // The reason is given once; the second unknown plugin refers to it.
  EXPECT_THAT(r.output, HasSubstr("unknown output \"rosbag\""));
  EXPECT_EQ(CountOf(r.output, "is neither beside"), 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("the plugin library did not load (why: above)"));
  // A listing says what it leaves out.
  const ToolResult listed =
      RunTool("env -u RUNFILES_DIR -u RUNFILES_MANIFEST_FILE -u TEST_SRCDIR " + dir +
              "/simulate --list_plugins");
  EXPECT_EQ(listed.exit_code, 0) << listed.output;
  EXPECT_THAT(listed.output,
              HasSubstr("(not listed: plugin library optional_plugins.so did not load"));
}

// ---- user plugins that fail (tests/plugins/faulty_plugins.h) ----

constexpr char kFaultyLibrary[] = "tests/faulty_plugins.so";

// A scene with the faulty noise process as the second of the gyro chain, the faulty output as
// the second output (`noise_fault`, `output_fault`: its `fault`s).
std::string FaultyScene(const std::string& noise_fault, const std::string& output_fault) {
  return R"({"trajectory": {"type": "circle"}, "duration_s": 2,
             "imu": {"gyro_noise": ["white", {"type": "faulty", "fault": ")" +
         noise_fault + R"("}]},
             "outputs": ["euroc", {"type": "faulty", "fault": ")" +
         output_fault + R"("}]})";
}

// Runs simulate with faulty_plugins.so on FaultyScene(...) into <dir>/out; the folder must hold
// nothing afterwards but the scene (no out, no out.partial-NNN).
ToolResult RunFaulty(const std::string& name, const std::string& noise_fault,
                     const std::string& output_fault, const std::string& flags = "") {
  const std::string dir = MakeTempDir(name);
  WriteTextFile(dir + "/scene.json", FaultyScene(noise_fault, output_fault));
  ToolResult r = RunTool(std::string(kSimulate) + " --plugin=" + kFaultyLibrary +
                         " --config=" + dir + "/scene.json --out=" + dir + "/out " + flags);
  EXPECT_EQ(Listing(dir), std::set<std::string>{"scene.json"}) << name << "\n" << r.output;
  return r;
}

TEST(SimulateToolTest, FaultyPluginsRunWhenTheyDoNotFail) {
  const std::string dir = MakeTempDir("faulty_none");
  WriteTextFile(dir + "/scene.json", FaultyScene("none", "none"));
  const ToolResult r = RunTool(std::string(kSimulate) + " --plugin=" + kFaultyLibrary +
                               " --config=" + dir + "/scene.json --out=" + dir + "/out");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/summary.json"));
}

TEST(SimulateToolTest, PluginCreateErrorIsPrefixedWithItsJsonPath) {
  const ToolResult noise = RunFaulty("create_error", "create_error", "none");
  EXPECT_EQ(noise.exit_code, 2) << noise.output;
  EXPECT_THAT(noise.output, HasSubstr("simulate: imu.gyro_noise[1]: amplitude too big"));
  const ToolResult output = RunFaulty("output_create_error", "none", "create_error");
  EXPECT_EQ(output.exit_code, 2) << output.output;
  EXPECT_THAT(output.output, HasSubstr("simulate: outputs[1]: amplitude too big"));
}

TEST(SimulateToolTest, PluginFactoryThatThrowsIsAnErrorNamingItAndItsPath) {
  const ToolResult r = RunFaulty("create_throws", "create_throws", "none");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("simulate: imu.gyro_noise[1]: imu_noise \"faulty\" threw from "
                                  "its factory: bad_alloc of the user's own"));
  EXPECT_THAT(r.output, Not(HasSubstr("terminate called")));
}

TEST(SimulateToolTest, PluginFactoryThatReturnsNullIsAnErrorNamingItAndItsPath) {
  const ToolResult r = RunFaulty("create_null", "none", "create_null");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output,
              HasSubstr("simulate: outputs[1]: output \"faulty\" was created as a null pointer"));
}

// Thrown mid-run: on the main thread (a noise process) and on an output thread (an output's
// OnImu), or on the main thread with --output_threads=0. The half-written folder goes.
TEST(SimulateToolTest, PluginExceptionDuringTheRunRemovesThePartialOutput) {
  const ToolResult noise = RunFaulty("noise_throws", "run_throws", "none");
  EXPECT_EQ(noise.exit_code, 1) << noise.output;
  EXPECT_THAT(noise.output, HasSubstr("simulate: a plugin threw an exception during the run: "
                                      "noise table index 100; no output written"));
  for (const char* threads : {"--output_threads=1", "--output_threads=0"}) {
    const ToolResult output = RunFaulty("output_throws", "none", "run_throws", threads);
    EXPECT_EQ(output.exit_code, 1) << threads << "\n" << output.output;
    EXPECT_THAT(output.output, HasSubstr("simulate: a plugin threw an exception during the run: "
                                         "output buffer overrun; no output written"))
        << threads;
  }
}

TEST(SimulateToolTest, OutputCloseErrorNamesTheOutput) {
  const ToolResult r = RunFaulty("close_error", "none", "close_error");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("simulate: outputs[1] (faulty): disk on fire"));
}

TEST(SimulateToolTest, PluginLibraryRegisteringABuiltInNameIsRefusedNamingIt) {
  const ToolResult r =
      RunTool(std::string(kSimulate) + " --plugin=tests/duplicate_white_noise.so --list_plugins");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("tests/duplicate_white_noise.so registers imu_noise \"white\", "
                                  "which visim already has"));
  EXPECT_THAT(r.output, Not(HasSubstr("check failed")));
}

// A name optional_plugins.so holds is refused when the user's library loads, not when a listing
// or a scene with a world loads optional_plugins.so later.
TEST(SimulateToolTest, PluginLibraryRegisteringAnOnDemandNameIsRefusedAtLoad) {
  const std::string dir = MakeTempDir("on_demand_name");
  WriteTextFile(dir + "/scene.json", R"({"trajectory": {"type": "circle"}, "imu": {},
                                         "duration_s": 1, "outputs": ["euroc"]})");
  const ToolResult r = RunTool(std::string(kSimulate) +
                               " --plugin=tests/euroc_images_named_output.so --config=" + dir +
                               "/scene.json --out=" + dir + "/out");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("tests/euroc_images_named_output.so registers output "
                                  "\"euroc_images\", which "));
  EXPECT_THAT(r.output, HasSubstr("optional_plugins.so registered first"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/out"));
}

// Ids above 2^63 - 1 would come out negative in the int64 files: refused before the run, with
// the largest id_offset the map allows.
TEST(SimulateToolTest, FeatureIdsAboveInt64AreRefusedBeforeTheRun) {
  const std::string dir = MakeTempDir("ids");
  std::string map;
  for (int i = 0; i < 200; ++i) {
    map += std::to_string(i % 10 - 5) + " " + std::to_string(i / 10 % 10 - 5) + " " +
           std::to_string(i / 100 + 3) + " " + std::to_string(9000000000000000000 + i) + "\n";
  }
  WriteTextFile(dir + "/map.txt", map);
  const std::string scene = R"({"trajectory": {"type": "circle"}, "imu": {}, "duration_s": 1,
                                "feature_map": {"type": "from_file", "path": "map.txt"},
                                "cameras": {)";
  const auto run = [&](const std::string& cameras) {
    WriteTextFile(dir + "/scene.json", scene + cameras + "}}");
    return RunTool(std::string(kSimulate) + " --config=" + dir + "/scene.json --out=" + dir +
                   "/out");
  };
  const ToolResult two_cameras = run(R"("use_stereo": false, "cameras": [{}, {"name": "cam1"}])");
  EXPECT_EQ(two_cameras.exit_code, 2) << two_cameras.output;
  EXPECT_THAT(two_cameras.output, HasSubstr("cameras.use_stereo: the 2 cameras' ids without "
                                            "use_stereo"));
  EXPECT_THAT(two_cameras.output, HasSubstr("up to 18000000000000000399, are above "
                                            "9223372036854775807 (2^63 - 1)"));
  const ToolResult offset = run(R"("id_offset": 223372036854775800)");
  EXPECT_EQ(offset.exit_code, 2) << offset.output;
  EXPECT_THAT(offset.output,
              HasSubstr("cameras.id_offset: 223372036854775800 added to the map's ids, up to "
                        "9000000000000000199, makes ids up to 9223372036854775999"));
  EXPECT_THAT(offset.output, HasSubstr("at most 223372036854775608 with this map"));
  // The largest allowed runs, and its largest id is written as it is.
  const ToolResult largest = run(R"("id_offset": 223372036854775608)");
  EXPECT_EQ(largest.exit_code, 0) << largest.output;
  const std::string pointcloud = ReadTextFile(dir + "/out/mav0/pointcloud0/data.csv");
  EXPECT_THAT(pointcloud, HasSubstr("\n9223372036854775807,"));
  EXPECT_THAT(pointcloud, Not(HasSubstr("\n-")));
  // Larger than 2^64 - 1 would be: a config error naming the key, before the map is built.
  const ToolResult huge = run(R"("id_offset": 18446744073709551000)");
  EXPECT_EQ(huge.exit_code, 2) << huge.output;
  EXPECT_THAT(huge.output, HasSubstr("cameras.id_offset: 18446744073709551000 is above "
                                     "9223372036854775807 (2^63 - 1)"));
  EXPECT_THAT(huge.output, Not(HasSubstr("check failed")));
  EXPECT_EQ(Listing(dir), (std::set<std::string>{"map.txt", "out", "scene.json"}));
  // A map file's id above it names the file and line.
  WriteTextFile(dir + "/map.txt", "1 2 3 9223372036854775807\n1 2 4 9223372036854775808\n");
  const ToolResult file = run("");
  EXPECT_EQ(file.exit_code, 2) << file.output;
  EXPECT_THAT(file.output, HasSubstr("map.txt:2: map point id 9223372036854775808 is above "
                                     "9223372036854775807"));
}

}  // namespace
}  // namespace visim::testing
