#include "batch/test/report_test_util.h"

#include <cstdlib>
#include <filesystem>

#include "absl/strings/numbers.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "batch/test/tree_compare.h"
#include "gtest/gtest.h"

namespace visim::batch {

std::vector<CsvRow> ReadCsv(const std::string& path) {
  const std::vector<std::string> lines =
      absl::StrSplit(testing::ReadFileOrDie(path), '\n', absl::SkipEmpty());
  std::vector<CsvRow> rows;
  if (lines.empty()) return rows;
  const std::vector<std::string> header = absl::StrSplit(lines.at(0), ',');
  for (size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> cells = absl::StrSplit(lines[i], ',');
    EXPECT_EQ(cells.size(), header.size()) << path << " line " << i + 1;
    CsvRow row;
    for (size_t c = 0; c < header.size() && c < cells.size(); ++c) row[header[c]] = cells[c];
    rows.push_back(row);
  }
  return rows;
}

double Number(const std::string& text) {
  double v = 0.0;
  EXPECT_TRUE(absl::SimpleAtod(text, &v)) << "not a number: \"" << text << "\"";
  return v;
}

ErrorStats StatsOf(const std::vector<CsvRow>& rows, const std::string& column) {
  std::vector<double> values;
  for (const CsvRow& r : rows) values.push_back(Number(r.at(column)));
  return ComputeErrorStats(values);
}

std::vector<std::string> TableCells(const std::string& markdown, const std::string& setting) {
  for (absl::string_view line : absl::StrSplit(markdown, '\n')) {
    std::vector<std::string> cells = absl::StrSplit(line, '|');
    if (cells.size() < 3) continue;
    cells.erase(cells.begin());  // before the first '|'
    for (std::string& c : cells) c = std::string(absl::StripAsciiWhitespace(c));
    if (cells[1] == setting) return cells;
  }
  return {};
}

std::string TestDir(const std::string& name) {
  const char* tmp = std::getenv("TEST_TMPDIR");
  const std::string dir = std::string(tmp != nullptr ? tmp : "/tmp") + "/" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string PlotScript() {
  return std::string(std::getenv("TEST_SRCDIR")) + "/visim/tools/plot_report.py";
}

void ExpectPng(const std::string& path) {
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  const std::string bytes = testing::ReadFileOrDie(path);
  EXPECT_GT(bytes.size(), 10000u) << path;  // a drawn figure, not an empty canvas
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << path;
}

}  // namespace visim::batch
