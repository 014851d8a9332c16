// Killing a monte_carlo batch (SIGKILL, no chance to clean up) and running it again finishes
// with the same run folders and summary as a batch that was never interrupted, in either run
// layout (the shared one also links every run into shared/).

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "batch/test/tree_compare.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

extern char** environ;

namespace visim::batch {
namespace {

namespace fs = std::filesystem;
using testing::CompareTrees;
using testing::WriteFileOrDie;

pid_t Start(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  EXPECT_EQ(posix_spawn(&pid, args[0], nullptr, nullptr, args.data(), environ), 0);
  return pid;
}

int Wait(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

class MonteCarloKillTest : public ::testing::TestWithParam<std::string> {};

TEST_P(MonteCarloKillTest, AKilledBatchResumesToTheSameResult) {
  const std::string layout = GetParam();
  const std::string work = std::string(std::getenv("TEST_TMPDIR")) + "/kill_" + layout;
  fs::remove_all(work);
  fs::create_directories(work);
  // Each run writes a small EuRoC folder.
  WriteFileOrDie(work + "/scene.json", R"({
    "name": "kill_test",
    "trajectory": {"type": "lissajous", "duration_s": 6},
    "imu": {"rate_hz": 400},
    "cameras": {"cameras": [{}]},
    "seeds": {"measurements": 11}
  })");
  const std::string tool =
      absl::StrCat(std::getenv("TEST_SRCDIR"), "/visim/batch/monte_carlo_for_tests");
  auto args = [&](const std::string& out) {
    return std::vector<std::string>{tool,
                                    "--config=" + work + "/scene.json",
                                    "--runs=24",
                                    "--jobs=2",
                                    "--layout=" + layout,
                                    "--out=" + out};
  };

  ASSERT_EQ(Wait(Start(args(work + "/reference"))), 0);

  // Kill the second batch as soon as its third run is complete (polling the folder, not a
  // timing assumption: wherever the kill lands, the resumed result must be the same).
  const pid_t pid = Start(args(work + "/killed"));
  while (!fs::exists(work + "/killed/run_0002/summary.json")) {
    if (waitpid(pid, nullptr, WNOHANG) == pid) FAIL() << "the batch ended before the kill";
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(pid, SIGKILL);
  EXPECT_EQ(Wait(pid), 128 + SIGKILL);
  const bool interrupted = !fs::exists(work + "/killed/batch_summary.json");
  std::printf("killed with the batch %s\n", interrupted ? "unfinished" : "already finished");
  EXPECT_TRUE(interrupted);

  ASSERT_EQ(Wait(Start(args(work + "/killed"))), 0);
  EXPECT_THAT(CompareTrees(work + "/reference", work + "/killed"), ::testing::IsEmpty());
  if (layout == "shared") {
    for (int k : {0, 23}) {
      const std::string link =
          absl::StrFormat("%s/killed/run_%04d/mav0/state_groundtruth_estimate0/data.csv", work, k);
      EXPECT_TRUE(fs::is_symlink(link)) << link;
    }
  }
  for (const auto& entry : fs::directory_iterator(work + "/killed")) {
    EXPECT_EQ(entry.path().filename().string().find(".partial-"), std::string::npos)
        << "leftover " << entry.path();
  }
}

INSTANTIATE_TEST_SUITE_P(Layouts, MonteCarloKillTest, ::testing::Values("full", "shared"));

}  // namespace
}  // namespace visim::batch
