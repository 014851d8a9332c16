#ifndef VISIM_BATCH_TEST_REPORT_TEST_UTIL_H_
#define VISIM_BATCH_TEST_REPORT_TEST_UTIL_H_

// Helpers of the report tests: reading the CSV and Markdown tables back, the plot script's
// runfile, PNG checks.

#include <map>
#include <string>
#include <vector>

#include "batch/error_stats.h"

namespace visim::batch {

using CsvRow = std::map<std::string, std::string>;

// A header line, then rows of comma-separated cells (no quoting: the report writes none).
std::vector<CsvRow> ReadCsv(const std::string& path);
double Number(const std::string& text);
// Statistics of one column.
ErrorStats StatsOf(const std::vector<CsvRow>& rows, const std::string& column);
// The trimmed cells of the Markdown table row whose setting cell is `setting` (empty if none).
std::vector<std::string> TableCells(const std::string& markdown, const std::string& setting);
// A fresh folder under TEST_TMPDIR.
std::string TestDir(const std::string& name);
std::string PlotScript();
// A drawn PNG figure (signature, not an empty canvas).
void ExpectPng(const std::string& path);

}  // namespace visim::batch

#endif  // VISIM_BATCH_TEST_REPORT_TEST_UTIL_H_
