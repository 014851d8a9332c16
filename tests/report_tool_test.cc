// The report tool end to end: `report --suite=reference` runs the chosen cases (figure_eight
// from the example plugin linked into the tool), writes the tables and plots per case, keeps
// going past a failing setting and says so in its exit code; bad usage exits 2.

#include <filesystem>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/tool_runner.h"

namespace visim::testing {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

TEST(ReportToolTest, ReferenceSuiteWithAFailingSettingWritesTheReportAndExits1) {
  const std::string dir = MakeTempDir("report_tool");
  WriteTextFile(dir + "/sweep.json", R"([
    {"name": "se3_0.05", "patch": {"trajectory": {"knot_spacing_s": 0.05}}},
    {"name": "bad_order", "patch": {"trajectory": {"type": "bspline_split", "order": 9}}},
    {"name": "split_k6_0.05", "patch": {"trajectory": {"type": "bspline_split", "order": 6,
                                                       "knot_spacing_s": 0.05}}}
  ])");
  const ToolResult result = RunTool(
      "tools/report --suite=reference --cases=fast_spin,figure_eight --duration_s=4 --repeat=1 "
      "--sweep=" +
      dir + "/sweep.json --out=" + dir + "/rep");
  EXPECT_EQ(result.exit_code, 1) << result.output;
  EXPECT_THAT(result.output, HasSubstr("2 failed: figure_eight/bad_order, fast_spin/bad_order"));
  const std::string md = ReadTextFile(dir + "/rep/report.md");
  EXPECT_THAT(md, HasSubstr("## fast_spin"));
  EXPECT_THAT(md, HasSubstr("## figure_eight"));
  EXPECT_THAT(md, HasSubstr("**bad_order** failed: "));
  EXPECT_THAT(md, HasSubstr("| 3 | split_k6_0.05 | 0.05 | 400 |"));
  for (const char* c : {"fast_spin", "figure_eight"}) {
    for (const char* png : {"error_vs_runtime.png", "error_over_time.png"}) {
      EXPECT_TRUE(std::filesystem::exists(dir + "/rep/" + c + "/" + png)) << c << " " << png;
    }
  }
}

// A sweep of one setting (se3 with 0.1 s knots) in `dir`; its path.
std::string OneSettingSweep(const std::string& dir) {
  WriteTextFile(dir + "/sweep.json",
                R"([{"name": "se3", "patch": {"trajectory": {"knot_spacing_s": 0.1}}}])");
  return dir + "/sweep.json";
}

TEST(ReportToolTest, AllSettingsOkExits0) {
  const std::string dir = MakeTempDir("report_tool_ok");
  const std::string sweep = OneSettingSweep(dir);
  const ToolResult result = RunTool(
      "tools/report --suite=reference --cases=handheld_walk --duration_s=3 --repeat=1 "
      "--noplots --progress=lines --progress_interval_s=0 --sweep=" +
      sweep + " --out=" + dir + "/rep");
  EXPECT_EQ(result.exit_code, 0) << result.output;
  // Progress in a log: a line per setting and a closing one.
  EXPECT_THAT(result.output, HasSubstr("report: 100% (1/1 settings)"));
  EXPECT_THAT(result.output, HasSubstr("report: done, 1/1 settings in "));
  EXPECT_THAT(ReadTextFile(dir + "/rep/report.csv"), HasSubstr("handheld_walk,se3,ok,"));
}

// Without plots report.md links none; with a plot script that fails it says why instead, the
// tables kept and the exit status theirs.
TEST(ReportToolTest, ReportMarkdownLinksOnlyPlotsThatWereDrawn) {
  const std::string dir = MakeTempDir("report_tool_plots");
  const std::string sweep = OneSettingSweep(dir);
  WriteTextFile(dir + "/broken_plot.py", "import sys\nsys.exit(3)\n");
  const std::string command =
      "tools/report --suite=reference --cases=handheld_walk --duration_s=3 --repeat=1 "
      "--progress=none --sweep=" +
      sweep;
  const ToolResult none = RunTool(command + " --noplots --out=" + dir + "/none");
  EXPECT_EQ(none.exit_code, 0) << none.output;
  EXPECT_THAT(ReadTextFile(dir + "/none/handheld_walk/report.md"), Not(HasSubstr(".png")));
  const ToolResult broken =
      RunTool(command + " --plot_script=" + dir + "/broken_plot.py --out=" + dir + "/broken");
  EXPECT_EQ(broken.exit_code, 0) << broken.output;
  EXPECT_THAT(broken.output, HasSubstr("warning: "));
  const std::string md = ReadTextFile(dir + "/broken/handheld_walk/report.md");
  EXPECT_THAT(md, Not(HasSubstr(".png")));
  EXPECT_THAT(md, HasSubstr("No plots: "));
  EXPECT_THAT(md, HasSubstr("plot script exited with 3"));
  EXPECT_THAT(ReadTextFile(dir + "/broken/report.csv"), HasSubstr("handheld_walk,se3,ok,"));
}

// A setting without the ranking error (here a 4 s run and 10 s dead-reckoning windows) is in
// the tables but unranked: said on stderr and in report.md, not left as an empty column.
TEST(ReportToolTest, SettingsWithoutTheRankingErrorAreSaidToBeUnranked) {
  const std::string dir = MakeTempDir("report_tool_unranked");
  const std::string sweep = OneSettingSweep(dir);
  const ToolResult r = RunTool(
      "tools/report --suite=reference --cases=helix --duration_s=4 --repeat=1 --noplots "
      "--progress=none --rank_by=dead_reckoning_position --windows_s=10 --sweep=" +
      sweep + " --out=" + dir + "/rep");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("warning: not ranked, for want of the ranking error "
                                  "(--rank_by=dead_reckoning_position): se3 (a run shorter than"));
  EXPECT_THAT(ReadTextFile(dir + "/rep/helix/report.md"), HasSubstr("Settings not ranked"));
}

TEST(ReportToolTest, BadUsageExits2) {
  const ToolResult progress =
      RunTool("tools/report --suite=reference --progress=fancy --out=" + MakeTempDir("rep_p"));
  EXPECT_EQ(progress.exit_code, 2) << progress.output;
  EXPECT_THAT(progress.output, HasSubstr("--progress=fancy: expected auto, bar, lines or none"));
  EXPECT_EQ(RunTool("tools/report --suite=moon --out=/tmp/x").exit_code, 2);
  EXPECT_EQ(RunTool("tools/report --out=/tmp/x").exit_code, 2);  // no --config / --sweep
  const ToolResult unknown =
      RunTool("tools/report --suite=reference --cases=moon_landing --noplots --out=" +
              MakeTempDir("report_tool_bad"));
  EXPECT_EQ(unknown.exit_code, 2) << unknown.output;
  EXPECT_THAT(unknown.output, HasSubstr("fast_spin"));
  EXPECT_EQ(RunTool("tools/report --suite=reference --rank_by=speed --out=/tmp/x").exit_code, 2);
}

}  // namespace
}  // namespace visim::testing
