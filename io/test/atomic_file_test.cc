// ContentsOf: a folder's regular files and links with the files' bytes, links counted and not
// followed, the first dangling link named; a file alone, and nothing at all.

#include "io/atomic_file.h"

#include <filesystem>
#include <fstream>
#include <string>

#include "gtest/gtest.h"

namespace visim {
namespace {

namespace fs = std::filesystem;

TEST(ContentsOf, CountsFilesAndLinksAndNamesADanglingLink) {
  const std::string dir = ::testing::TempDir() + "/contents";
  fs::remove_all(dir);
  fs::create_directories(dir + "/a/b");
  std::ofstream(dir + "/a/one.txt") << "12345";
  std::ofstream(dir + "/a/b/two.txt") << "123";
  std::ofstream(dir + "/outside.txt") << "1234567890";
  fs::create_symlink("../outside.txt", dir + "/a/linked.txt");  // counted, its bytes not
  TreeContents a = ContentsOf(dir + "/a");
  EXPECT_EQ(a.files, 3);
  EXPECT_EQ(a.bytes, 8);
  EXPECT_EQ(a.broken_link, "");
  fs::remove(dir + "/outside.txt");
  a = ContentsOf(dir + "/a");
  EXPECT_EQ(a.files, 3);
  EXPECT_EQ(a.broken_link, dir + "/a/linked.txt");

  const TreeContents file = ContentsOf(dir + "/a/one.txt");
  EXPECT_EQ(file.files, 1);
  EXPECT_EQ(file.bytes, 5);
  const TreeContents none = ContentsOf(dir + "/absent");
  EXPECT_EQ(none.files, 0);
  EXPECT_EQ(none.bytes, 0);
}

}  // namespace
}  // namespace visim
