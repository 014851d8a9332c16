// euroc.compression = "gzip": the same run written plainly and gzipped gives the same folder
// except that every .csv is a .csv.gz, which pandas and numpy (Debian's python3-pandas,
// python3-numpy) open directly with the plain file's values (tests/check_gzip_csv.py), and which
// is the same bytes from run to run.

#include <map>
#include <string>

#include "gtest/gtest.h"
#include "tests/e2e_util.h"
#include "tests/tool_runner.h"

namespace visim::e2e {
namespace {

using ::visim::testing::RunTool;

std::string RunWith(const std::string& name, const std::string& compression) {
  const nlohmann::json patch = {
      {"duration_s", 10.0},
      {"outputs", {{{"type", "euroc"}, {"compression", compression}}, "calibration"}}};
  absl::StatusOr<SceneParams> scene = ExampleScene("tum_corridor_stereo", patch);
  EXPECT_TRUE(scene.ok()) << scene.status();
  if (!scene.ok()) return "";
  const std::string dir = ::visim::testing::MakeTempDir(name) + "/out";
  absl::StatusOr<RunSummary> run = RunInto(*scene, dir);
  EXPECT_TRUE(run.ok()) << run.status();
  return dir;
}

TEST(GzipCsvTest, PandasAndNumpyReadTheSameValues) {
  const std::string plain = RunWith("plain", "none");
  const std::string packed = RunWith("gzip", "gzip");
  // Debian's python3 has pandas and numpy (scripts/setup.sh installs them).
  const auto check =
      RunTool("/usr/bin/python3 tests/check_gzip_csv.py " + plain + " " + packed + " 2>&1");
  EXPECT_EQ(check.exit_code, 0) << check.output;
  EXPECT_NE(check.output.find("OK "), std::string::npos) << check.output;

  // Everything but the CSV files is the same, and a second gzip run gives the same bytes.
  std::map<std::string, std::string> a = ReadFolder(plain), b = ReadFolder(packed);
  const std::map<std::string, std::string> c = ReadFolder(RunWith("gzip_again", "gzip"));
  for (auto* folder : {&a, &b}) folder->erase("timing.json");
  int csv = 0;
  for (const auto& [path, bytes] : a) {
    if (path.size() > 4 && path.compare(path.size() - 4, 4, ".csv") == 0) {
      ++csv;
      ASSERT_TRUE(b.count(path + ".gz")) << path;
      EXPECT_TRUE(b.at(path + ".gz") == c.at(path + ".gz")) << path << ".gz differs between runs";
      EXPECT_LT(b.at(path + ".gz").size(), bytes.size()) << path;
    } else if (path != "resolved_config.json" && path != "summary.json") {
      ASSERT_TRUE(b.count(path)) << path;
      EXPECT_TRUE(b.at(path) == bytes) << path;
    }
  }
  EXPECT_GE(csv, 6);  // imu0, ground truth, map, two cameras' features and frame lists
}

}  // namespace
}  // namespace visim::e2e
