#include "trajectory/test/csv.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "absl/strings/str_split.h"

namespace visim::testing {

int NumericCsv::Column(const std::string& name) const {
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  return -1;
}

NumericCsv ReadNumericCsv(const std::string& path) {
  std::ifstream file(path);
  if (!file) {
    std::fprintf(stderr, "cannot open %s\n", path.c_str());
    std::abort();
  }
  NumericCsv csv;
  std::string line;
  std::getline(file, line);
  csv.header = absl::StrSplit(line, ',');
  while (std::getline(file, line)) {
    if (line.empty()) continue;
    std::vector<double> row;
    for (absl::string_view field : absl::StrSplit(line, ',')) {
      row.push_back(std::strtod(std::string(field).c_str(), nullptr));
    }
    csv.rows.push_back(std::move(row));
  }
  return csv;
}

}  // namespace visim::testing
