// euroc.groundtruth_rate_hz: the ground truth at a chosen rate is a subset of the IMU stamps, and
// each of its rows is byte for byte the full-rate file's row at that stamp. At 200 Hz from the
// 400 Hz IMU (EuRoC's rates) it is every second sample, with a row at each 10 Hz frame; at 150 Hz
// (no whole ratio) the first sample at or after each 1/150 s tick. The ticks start where the
// frames start. The IMU file itself does not change.

#include <cmath>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "absl/strings/str_split.h"
#include "gtest/gtest.h"
#include "tests/e2e_util.h"
#include "tests/tool_runner.h"

namespace visim::e2e {
namespace {

constexpr char kImu[] = "mav0/imu0/data.csv";
constexpr char kGroundTruth[] = "mav0/state_groundtruth_estimate0/data.csv";

std::map<std::string, std::string> RunWithRate(const std::string& name, double rate_hz) {
  const nlohmann::json patch = {
      {"duration_s", 5.0}, {"outputs", {{{"type", "euroc"}, {"groundtruth_rate_hz", rate_hz}}}}};
  absl::StatusOr<SceneParams> scene = ExampleScene("tum_corridor_mono", patch);
  EXPECT_TRUE(scene.ok()) << scene.status();
  if (!scene.ok()) return {};
  const std::string dir = ::visim::testing::MakeTempDir(name) + "/out";
  absl::StatusOr<RunSummary> run = RunInto(*scene, dir);
  EXPECT_TRUE(run.ok()) << run.status();
  return ReadFolder(dir);
}

// Data rows (header left out), keyed by their stamp, in file order.
std::vector<std::pair<int64_t, std::string>> Rows(const std::string& csv) {
  std::vector<std::pair<int64_t, std::string>> rows;
  for (absl::string_view line : absl::StrSplit(csv, '\n', absl::SkipEmpty())) {
    if (line[0] == '#') continue;
    const std::string stamp(line.substr(0, line.find(',')));
    rows.emplace_back(std::stoll(stamp), std::string(line));
  }
  return rows;
}

TEST(GroundTruthRateTest, RowsAreTheFullRateRowsAtASubsetOfTheImuStamps) {
  const auto full = RunWithRate("rate_full", 0.0);
  ASSERT_TRUE(full.count(kGroundTruth) && full.count(kImu));
  const auto full_rows = Rows(full.at(kGroundTruth));
  const auto imu_rows = Rows(full.at(kImu));
  ASSERT_EQ(full_rows.size(), imu_rows.size());  // the default: every IMU sample
  ASSERT_GT(full_rows.size(), 1900u);
  std::map<int64_t, std::string> by_stamp;
  for (size_t i = 0; i < full_rows.size(); ++i) {
    ASSERT_EQ(full_rows[i].first, imu_rows[i].first);
    by_stamp[full_rows[i].first] = full_rows[i].second;
  }
  const int64_t first = full_rows.front().first;
  // The clock ticks from the simulated span's start, as the frame clock does: a frame is a tick
  // (the scene's camera has no time offset), and the ticks are counted from it.
  const auto frames = Rows(full.at("mav0/cam0/data.csv"));
  ASSERT_GT(frames.size(), 10u);
  const int64_t origin = frames.front().first;

  for (double rate_hz : {200.0, 150.0}) {
    SCOPED_TRACE(rate_hz);
    const auto decimated = RunWithRate(rate_hz == 200.0 ? "rate_200" : "rate_150", rate_hz);
    ASSERT_TRUE(decimated.count(kGroundTruth));
    EXPECT_TRUE(decimated.at(kImu) == full.at(kImu)) << "the IMU file changed";
    const auto rows = Rows(decimated.at(kGroundTruth));
    const double period_ns = 1e9 / rate_hz;
    // One row per tick of the chosen clock over the span the IMU covers.
    const double span_ns = static_cast<double>(full_rows.back().first - first);
    EXPECT_NEAR(static_cast<double>(rows.size()), std::floor(span_ns / period_ns) + 1, 1.0);
    // The first sample (the initial state the readers need), then from the first tick after it.
    ASSERT_FALSE(rows.empty());
    EXPECT_EQ(rows[0].second, full_rows[0].second);
    int64_t tick = static_cast<int64_t>(std::floor((first - origin) / period_ns)) - 1;
    while (origin + std::llround(static_cast<double>(tick) * period_ns) <= first) ++tick;
    for (size_t i = 1; i < rows.size(); ++i) {
      auto it = by_stamp.find(rows[i].first);
      ASSERT_NE(it, by_stamp.end()) << rows[i].first << " is not an IMU stamp";
      ASSERT_EQ(rows[i].second, it->second) << "row " << i;
      // The first IMU stamp at or after tick k = first + round(k / rate).
      const int64_t due = origin + std::llround(static_cast<double>(tick) * period_ns);
      ASSERT_GE(rows[i].first, due) << "row " << i;
      if (it != by_stamp.begin()) {
        ASSERT_LT(std::prev(it)->first, due) << "row " << i;
      }
      while (origin + std::llround(static_cast<double>(tick) * period_ns) <= rows[i].first) ++tick;
    }
    if (rate_hz == 200.0) {
      // The first sample (it falls between ticks), then every second one from the second, and so
      // a row at every 10 Hz frame after the first sample.
      for (size_t i = 1; i < rows.size(); ++i) {
        ASSERT_EQ(rows[i].second, full_rows[2 * i - 1].second);
      }
      std::set<int64_t> stamps;
      for (const auto& row : rows) stamps.insert(row.first);
      for (const auto& frame : frames) {
        if (frame.first >= first) {
          EXPECT_EQ(stamps.count(frame.first), 1u) << frame.first;
        }
      }
    }
  }
}

}  // namespace
}  // namespace visim::e2e
