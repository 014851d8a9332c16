#include "render/row_workers.h"

#include <atomic>
#include <stdexcept>
#include <vector>

#include "gtest/gtest.h"

namespace visim {
namespace {

TEST(RowWorkersTest, EveryRowIsVisitedOnceForAnyThreadCount) {
  for (int threads : {1, 2, 4}) {
    RowWorkers workers(threads);
    std::vector<std::atomic<int>> visits(101);
    workers.Run(101, 8, [&](int worker, int begin, int end) {
      EXPECT_GE(worker, 0);
      EXPECT_LT(worker, threads);
      for (int row = begin; row < end; ++row) ++visits[row];
    });
    for (int row = 0; row < 101; ++row) EXPECT_EQ(visits[row], 1) << threads << " " << row;
  }
}

// A throw on any thread, the calling one or a worker, comes out of Run on the caller instead
// of terminating the process, and the workers run the next call in full.
TEST(RowWorkersTest, AnExceptionOnAnyThreadComesOutOfRunAndTheWorkersStayUsable) {
  for (int threads : {1, 3}) {
    RowWorkers workers(threads);
    for (int throwing_block = 0; throwing_block < 12; ++throwing_block) {
      std::atomic<int> blocks_run{0};
      try {
        workers.Run(96, 8, [&](int, int begin, int) {
          ++blocks_run;
          if (begin / 8 == throwing_block) throw std::runtime_error("texel out of range");
        });
        ADD_FAILURE() << "no exception, block " << throwing_block;
      } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "texel out of range");
      }
      EXPECT_LE(blocks_run, 12);
      std::atomic<int> rows{0};
      workers.Run(96, 8, [&](int, int begin, int end) { rows += end - begin; });
      EXPECT_EQ(rows, 96) << threads << " threads, after block " << throwing_block;
    }
  }
}

}  // namespace
}  // namespace visim
