#include "imu/imu_csv.h"

#include <cmath>
#include <fstream>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "base/parse_double.h"

namespace visim {

absl::StatusOr<ImuLog> ReadEurocImuCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot open IMU file ", path));
  ImuLog log;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    absl::string_view text = absl::StripAsciiWhitespace(line);
    if (text.empty() || text[0] == '#') continue;
    const std::vector<absl::string_view> cells = absl::StrSplit(text, ',');
    auto where = [&] { return absl::StrCat(path, ":", line_number, ": "); };
    if (cells.size() != 7) {
      return absl::InvalidArgumentError(
          absl::StrCat(where(), "expected 7 comma-separated values, got ", cells.size()));
    }
    int64_t t = 0;
    if (!absl::SimpleAtoi(absl::StripAsciiWhitespace(cells[0]), &t)) {
      return absl::InvalidArgumentError(
          absl::StrCat(where(), "timestamp \"", cells[0], "\" is not an integer [ns]"));
    }
    double v[6];
    for (int i = 0; i < 6; ++i) {
      if (!ParseDouble(absl::StripAsciiWhitespace(cells[i + 1]), &v[i]) || !std::isfinite(v[i])) {
        return absl::InvalidArgumentError(absl::StrCat(where(), "value ", i + 2, " \"",
                                                       cells[i + 1], "\" is not a finite number"));
      }
    }
    if (!log.t.empty() && t <= log.t.back()) {
      return absl::InvalidArgumentError(absl::StrCat(
          where(), "timestamp ", t, " does not increase (previous ", log.t.back(), ")"));
    }
    log.t.push_back(t);
    log.w.emplace_back(v[0], v[1], v[2]);
    log.a.emplace_back(v[3], v[4], v[5]);
  }
  if (log.t.empty()) return absl::InvalidArgumentError(absl::StrCat(path, ": no IMU samples"));
  return log;
}

}  // namespace visim
