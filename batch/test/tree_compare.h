#ifndef VISIM_BATCH_TEST_TREE_COMPARE_H_
#define VISIM_BATCH_TEST_TREE_COMPARE_H_

#include <string>
#include <vector>

namespace visim::batch::testing {

// Differences between two folder trees: files present in one only, and files whose bytes differ.
// Every file is compared byte for byte, summaries included, except the wall-clock stage times
// (a run's timing.json, a batch's batch_timing.json), which only have to exist in both. A linked
// file is compared by what it points to, and must be the same link in both. Top-level
// entries named in `ignore` are skipped. Empty means identical.
std::vector<std::string> CompareTrees(const std::string& a, const std::string& b,
                                      const std::vector<std::string>& ignore = {});

std::string ReadFileOrDie(const std::string& path);
void WriteFileOrDie(const std::string& path, const std::string& content);

}  // namespace visim::batch::testing

#endif  // VISIM_BATCH_TEST_TREE_COMPARE_H_
