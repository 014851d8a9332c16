#include "batch/test/tree_compare.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "batch/monte_carlo.h"
#include "nlohmann/json.hpp"

namespace visim::batch::testing {
namespace fs = std::filesystem;

std::string ReadFileOrDie(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "cannot read %s\n", path.c_str());
    std::abort();
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void WriteFileOrDie(const std::string& path, const std::string& content) {
  std::ofstream out(path, std::ios::binary);
  out << content;
  if (!out) {
    std::fprintf(stderr, "cannot write %s\n", path.c_str());
    std::abort();
  }
}

namespace {

std::set<std::string> Files(const std::string& root, const std::vector<std::string>& ignore) {
  std::set<std::string> out;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator();
       ++it) {
    // Lexically: fs::relative resolves links, which would name a linked file by its target.
    const std::string rel = it->path().lexically_relative(root).string();
    const std::string top = rel.substr(0, rel.find('/'));
    if (std::find(ignore.begin(), ignore.end(), top) != ignore.end()) {
      if (it->is_directory()) it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file()) out.insert(rel);
  }
  return out;
}

}  // namespace

std::vector<std::string> CompareTrees(const std::string& a, const std::string& b,
                                      const std::vector<std::string>& ignore) {
  std::vector<std::string> diffs;
  const std::set<std::string> fa = Files(a, ignore), fb = Files(b, ignore);
  for (const std::string& f : fa) {
    if (!fb.count(f)) diffs.push_back("only in first: " + f);
  }
  for (const std::string& f : fb) {
    if (!fa.count(f)) diffs.push_back("only in second: " + f);
  }
  for (const std::string& f : fa) {
    if (!fb.count(f)) continue;
    std::string ca = ReadFileOrDie(a + "/" + f), cb = ReadFileOrDie(b + "/" + f);
    const std::string name = fs::path(f).filename().string();
    // Wall-clock stage times only; every other file, summaries included, byte for byte.
    if (name == "timing.json" || name == "batch_timing.json") continue;
    if (ca != cb) diffs.push_back("differs: " + f);
    // A link (the shared run layout) must be the same link in both.
    const bool la = fs::is_symlink(a + "/" + f), lb = fs::is_symlink(b + "/" + f);
    if (la != lb || (la && fs::read_symlink(a + "/" + f) != fs::read_symlink(b + "/" + f))) {
      diffs.push_back("differs as a link: " + f);
    }
  }
  return diffs;
}

}  // namespace visim::batch::testing
