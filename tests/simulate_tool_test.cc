// The `simulate` command line: exit codes, error messages, plugin listing and custom plugins.

#include <filesystem>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/tool_runner.h"

namespace visim::testing {
namespace {

using ::testing::HasSubstr;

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
}

TEST(SimulateToolTest, UnknownTypeListsRegisteredNames) {
  const std::string dir = MakeTempDir("unknown");
  WriteTextFile(dir + "/scene.json", R"({"trajectory": {"type": "warp_drive"}})");
  const ToolResult r = RunTool(std::string(kSimulate) + " --config=" + dir + "/scene.json");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("trajectory.type: unknown trajectory \"warp_drive\""));
  EXPECT_THAT(r.output, HasSubstr("registered: "));
}

TEST(SimulateToolTest, BadUsageExitsTwo) {
  EXPECT_EQ(RunTool(std::string(kSimulate) + " --no_such_flag").exit_code, 2);
  EXPECT_EQ(RunTool(std::string(kSimulate) + " --seed=abc").exit_code, 2);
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

}  // namespace
}  // namespace visim::testing
