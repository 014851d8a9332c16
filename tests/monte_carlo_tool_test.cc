// The `monte_carlo` command line: --csv_compression reaches every euroc output of the scene,
// whether the scene names it as an object or as a bare "euroc".

#include <filesystem>
#include <string>

#include "gtest/gtest.h"
#include "tests/tool_runner.h"

namespace visim::testing {
namespace {

// The folder of the batch's one run.
std::string OnlyRun(const std::string& batch) {
  for (const auto& entry : std::filesystem::directory_iterator(batch)) {
    if (entry.path().filename().string().rfind("run_", 0) == 0) return entry.path().string();
  }
  return "";
}

TEST(MonteCarloToolTest, CsvCompressionReachesBareAndObjectEurocOutputs) {
  for (const char* euroc : {R"("euroc")", R"({"type": "euroc"})"}) {
    const std::string dir = MakeTempDir("mc_gzip");
    WriteTextFile(dir + "/scene.json",
                  std::string(R"({"trajectory": {"type": "circle"}, "imu": {}, "duration_s": 2,
                                  "outputs": [)") +
                      euroc + "]}");
    const ToolResult r = RunTool("tools/monte_carlo --config=" + dir +
                                 "/scene.json --runs=1 --jobs=1 --layout=full "
                                 "--csv_compression=gzip --progress=none --out=" +
                                 dir + "/mc");
    ASSERT_EQ(r.exit_code, 0) << euroc << "\n" << r.output;
    const std::string run = OnlyRun(dir + "/mc");
    ASSERT_FALSE(run.empty()) << r.output;
    EXPECT_TRUE(std::filesystem::exists(run + "/mav0/imu0/data.csv.gz")) << euroc;
    EXPECT_FALSE(std::filesystem::exists(run + "/mav0/imu0/data.csv")) << euroc;
  }
}

}  // namespace
}  // namespace visim::testing
