// The progress reporter's two faces, driven by a fake clock: plain lines at the interval with
// percentage, rate and time left (for logs and CI), and a bar redrawn in place (for a terminal).

#include "io/progress.h"

#include <string>
#include <thread>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace visim {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

// A clock the test moves by hand and a record of everything written.
struct FakeOutput {
  std::chrono::steady_clock::time_point now{};
  std::vector<std::string> writes;

  ProgressOutput Make(bool terminal) {
    ProgressOutput output;
    output.write = [this](const std::string& text) { writes.push_back(text); };
    output.now = [this] { return now; };
    output.is_terminal = terminal;
    return output;
  }
  void Wait(double seconds) {
    now += std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(seconds));
  }
};

ProgressOptions Options(ProgressMode mode, double interval_s = 5.0) {
  ProgressOptions options;
  options.mode = mode;
  options.line_interval_s = interval_s;
  return options;
}

TEST(ProgressModeTest, ParsesTheFourNames) {
  EXPECT_EQ(*ParseProgressMode("auto"), ProgressMode::kAuto);
  EXPECT_EQ(*ParseProgressMode("bar"), ProgressMode::kBar);
  EXPECT_EQ(*ParseProgressMode("lines"), ProgressMode::kLines);
  EXPECT_EQ(*ParseProgressMode("none"), ProgressMode::kNone);
  const auto bad = ParseProgressMode("fancy");
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(bad.status().message(), HasSubstr("auto, bar, lines or none"));
}

TEST(ProgressReporterTest, AutoIsABarOnATerminalAndLinesElsewhere) {
  FakeOutput fake;
  EXPECT_EQ(ProgressReporter("x", 1, "runs", Options(ProgressMode::kAuto), fake.Make(true)).mode(),
            ProgressMode::kBar);
  EXPECT_EQ(ProgressReporter("x", 1, "runs", Options(ProgressMode::kAuto), fake.Make(false)).mode(),
            ProgressMode::kLines);
}

TEST(ProgressReporterTest, LinesComeAtTheIntervalWithPercentRateAndTimeLeft) {
  FakeOutput fake;
  {
    ProgressReporter progress("monte_carlo", 30, "runs", Options(ProgressMode::kLines),
                              fake.Make(false));
    // 2 runs per second; a line only once 5 s have passed since the last one.
    for (int i = 0; i < 12; ++i) {
      fake.Wait(0.5);
      progress.Advance();
    }
    fake.Wait(0.5);
    progress.Advance();  // 13 runs at 6.5 s: 1.5 s after the line at 5 s, no new line
    for (int i = 0; i < 17; ++i) {
      fake.Wait(0.5);
      progress.Advance();
    }
  }  // the destructor finishes
  EXPECT_THAT(fake.writes,
              ElementsAre("monte_carlo:  33% (10/30 runs), 2 runs/s, 10.0 s left, 5.0 s elapsed\n",
                          "monte_carlo:  67% (20/30 runs), 2 runs/s, 5.0 s left, 10.0 s elapsed\n",
                          "monte_carlo: 100% (30/30 runs), 2 runs/s, 0.0 s left, 15.0 s elapsed\n",
                          "monte_carlo: done, 30/30 runs in 15.0 s (2 runs/s)\n"));
}

TEST(ProgressReporterTest, ShortJobsPrintNoLines) {
  FakeOutput fake;
  ProgressReporter progress("simulate", 10, "sim s", Options(ProgressMode::kLines),
                            fake.Make(false));
  fake.Wait(1.0);
  progress.Set(10);
  progress.Finish();
  progress.Finish();
  EXPECT_THAT(fake.writes, IsEmpty());
}

TEST(ProgressReporterTest, SkippedWorkCountsTowardThePercentageButNotTheRate) {
  FakeOutput fake;
  ProgressReporter progress("monte_carlo", 100, "runs", Options(ProgressMode::kLines, 1.0),
                            fake.Make(false));
  progress.Skip(50);  // found complete on disk, took no time now
  EXPECT_THAT(fake.writes, IsEmpty());
  fake.Wait(10.0);
  progress.Advance(10);  // 1 run/s of real work: 40 runs left take 40 s, not 10 s
  ASSERT_EQ(fake.writes.size(), 1u);
  EXPECT_EQ(fake.writes[0],
            "monte_carlo:  60% (60/100 runs), 1 runs/s, 40.0 s left, 10.0 s elapsed\n");
  progress.Finish();
  EXPECT_EQ(fake.writes.back(), "monte_carlo: stopped at 60%, 60/100 runs in 10.0 s (1 runs/s)\n");
}

TEST(ProgressReporterTest, BarRedrawsInPlaceAtMostEveryTenthOfASecond) {
  FakeOutput fake;
  {
    ProgressReporter progress("visim", 4, "sim s", Options(ProgressMode::kBar), fake.Make(true));
    ASSERT_EQ(fake.writes.size(), 1u);  // drawn at once, empty
    EXPECT_EQ(fake.writes[0],
              "\rvisim [                              ]   0% (0/4 sim s), 0.0 s "
              "elapsed\033[K");
    fake.Wait(0.01);
    progress.Set(0.5);  // too soon after the first draw
    EXPECT_EQ(fake.writes.size(), 1u);
    fake.Wait(0.99);
    progress.Set(2);
    ASSERT_EQ(fake.writes.size(), 2u);
    EXPECT_EQ(fake.writes[1],
              "\rvisim [===============               ]  50% (2/4 sim s), 2 sim s/s, 1.0 s left, "
              "1.0 s elapsed\033[K");
    // No newline until the end: a bar never scrolls.
    for (const std::string& w : fake.writes) EXPECT_EQ(w.find('\n'), std::string::npos);
    fake.Wait(0.04);
    progress.Set(4);  // within the redraw interval: drawn only by Finish
    EXPECT_EQ(fake.writes.size(), 2u);
  }
  ASSERT_EQ(fake.writes.size(), 4u);
  EXPECT_EQ(fake.writes[2],
            "\rvisim [==============================] 100% (4/4 sim s), 3.85 sim s/s, 0.0 s left, "
            "1.0 s elapsed\033[K");
  EXPECT_EQ(fake.writes.back(), "\n");
}

TEST(ProgressReporterTest, NotesGoAboveTheBarAndAsPlainLinesElsewhere) {
  FakeOutput fake;
  {
    ProgressReporter bar("report", 2, "settings", Options(ProgressMode::kBar), fake.Make(true));
    bar.Note("report: reference case fast_spin");
  }
  ASSERT_EQ(fake.writes.size(), 5u);
  EXPECT_EQ(fake.writes[1], "\r\033[Kreport: reference case fast_spin\n");  // bar cleared first
  EXPECT_EQ(fake.writes[2].substr(0, 8), "\rreport ");                      // and drawn again
  fake.writes.clear();
  for (ProgressMode mode : {ProgressMode::kLines, ProgressMode::kNone}) {
    ProgressReporter plain("report", 2, "settings", Options(mode), fake.Make(false));
    plain.Note("report: setting x failed");
  }
  EXPECT_THAT(fake.writes, ElementsAre("report: setting x failed\n", "report: setting x failed\n"));
}

TEST(ProgressReporterTest, NoneIsSilent) {
  FakeOutput fake;
  {
    ProgressReporter progress("x", 3, "runs", Options(ProgressMode::kNone, 0.0), fake.Make(true));
    for (int i = 0; i < 3; ++i) {
      fake.Wait(10);
      progress.Advance();
    }
  }
  EXPECT_THAT(fake.writes, IsEmpty());
}

TEST(ProgressReporterTest, CountsEveryAdvanceFromManyThreads) {
  FakeOutput fake;
  {
    ProgressReporter progress("x", 4000, "runs", Options(ProgressMode::kLines, 0.0),
                              fake.Make(false));
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t) {
      threads.emplace_back([&] {
        for (int i = 0; i < 1000; ++i) progress.Advance();
      });
    }
    for (std::thread& t : threads) t.join();
  }
  // The fake clock never moves, so there is no rate; the last lines say 4000 of 4000.
  ASSERT_GE(fake.writes.size(), 2u);
  EXPECT_THAT(fake.writes[fake.writes.size() - 2], HasSubstr("100% (4000/4000 runs)"));
  EXPECT_EQ(fake.writes.back(), "x: done, 4000/4000 runs in 0.0 s\n");
}

TEST(FormatDurationTest, ReadsLikeAPersonWouldSayIt) {
  EXPECT_EQ(FormatDuration(8.64), "8.6 s");
  EXPECT_EQ(FormatDuration(200), "3 min 20 s");
  EXPECT_EQ(FormatDuration(7500), "2 h 05 min");
  EXPECT_EQ(FormatDuration(-1), "?");
}

}  // namespace
}  // namespace visim
