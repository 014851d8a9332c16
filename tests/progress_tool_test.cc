// Progress of the long-running tools as a log or CI sees it (stderr is not a terminal here):
// --progress=lines gives plain lines with percentage, rate and time left and a closing line,
// --progress=none and the default (auto, a job shorter than the interval) print none, and a
// bad mode is bad usage (exit 2) before any work starts.

#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/tool_runner.h"

namespace visim::testing {
namespace {

using ::testing::ContainsRegex;
using ::testing::HasSubstr;
using ::testing::Not;

// Every update prints a line at interval 0, so even a short job shows its lines.
constexpr char kEveryUpdate[] = " --progress=lines --progress_interval_s=0";

TEST(ProgressToolTest, SimulatePrintsLinesWithPercentRateAndTimeLeft) {
  const std::string dir = MakeTempDir("progress_simulate");
  const ToolResult r = RunTool("tools/simulate --out=" + dir + "/out" + kEveryUpdate);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, ContainsRegex("visim default: +[0-9]+% \\([0-9.]+/59.6 sim s\\), "
                                      "[0-9.e+]+ sim s/s, [0-9.]+ s left, [0-9.]+ s elapsed\n"));
  EXPECT_THAT(r.output, HasSubstr("visim default: done, 59.6/59.6 sim s in "));
  EXPECT_THAT(r.output, Not(HasSubstr("\r")));  // no bar in a log
}

TEST(ProgressToolTest, NoneAndShortAutoJobsAreSilent) {
  const std::string dir = MakeTempDir("progress_quiet");
  for (const char* flags : {" --progress=none --progress_interval_s=0", ""}) {
    const ToolResult r = RunTool("tools/simulate --out=" + dir + "/out" + std::string(flags));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_THAT(r.output, Not(HasSubstr("visim default:"))) << flags;
    EXPECT_THAT(r.output, Not(HasSubstr("\r"))) << flags;
  }
}

TEST(ProgressToolTest, MonteCarloCountsRunsAndResumedRunsAsSkipped) {
  const std::string dir = MakeTempDir("progress_mc");
  ToolResult r = RunTool("tools/monte_carlo --runs=2 --jobs=1 --out=" + dir + "/mc" + kEveryUpdate);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, ContainsRegex("monte_carlo:  50% \\(1/2 runs\\), [0-9.e+]+ runs/s, "
                                      "[0-9.]+ s left"));
  EXPECT_THAT(r.output, HasSubstr("monte_carlo: done, 2/2 runs in "));
  // A third run on top of two complete ones: 3 of 3 done, only one of them by this call.
  r = RunTool("tools/monte_carlo --runs=3 --jobs=1 --out=" + dir + "/mc" + kEveryUpdate);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("monte_carlo: 100% (3/3 runs)"));
  EXPECT_THAT(r.output, HasSubstr("monte_carlo: done, 3/3 runs in "));
}

TEST(ProgressToolTest, AllanReportsTheSimulationAndTheChannels) {
  const std::string dir = MakeTempDir("progress_allan");
  const ToolResult r =
      RunTool("tools/allan --rate_hz=100 --duration_s=200 --plot= --out_csv=" + dir + "/allan.csv" +
              kEveryUpdate);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("allan: simulating: done, 20000/20000 samples in "));
  EXPECT_THAT(r.output, HasSubstr("allan: deviation:  50% (3/6 channels)"));
  EXPECT_THAT(r.output, HasSubstr("allan: deviation: done, 6/6 channels in "));
}

TEST(ProgressToolTest, BadModeIsBadUsage) {
  const std::string dir = MakeTempDir("progress_bad");
  for (const std::string& tool :
       {"tools/simulate --out=" + dir + "/a", "tools/monte_carlo --runs=1 --out=" + dir + "/b",
        "tools/allan --duration_s=10 --plot= --out_csv=" + dir + "/c.csv"}) {
    const ToolResult r = RunTool(tool + " --progress=fancy");
    EXPECT_EQ(r.exit_code, 2) << tool << "\n" << r.output;
    EXPECT_THAT(r.output, HasSubstr("--progress=fancy: expected auto, bar, lines or none")) << tool;
    const ToolResult negative = RunTool(tool + " --progress_interval_s=-1");
    EXPECT_EQ(negative.exit_code, 2) << tool << "\n" << negative.output;
  }
}

}  // namespace
}  // namespace visim::testing
