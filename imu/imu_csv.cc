#include "imu/imu_csv.h"

#include <cmath>
#include <memory>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "base/parse_double.h"
#include "io/text_lines.h"

namespace visim {

absl::StatusOr<ImuLog> ReadEurocImuCsv(const std::string& path) {
  // path, or path.gz (a folder written with "compression": "gzip"), plain or gzipped.
  absl::StatusOr<std::unique_ptr<TextLineReader>> in = TextLineReader::Open(path);
  if (!in.ok()) return in.status();
  ImuLog log;
  absl::string_view line;
  int line_number = 0;
  while ((*in)->Next(&line)) {
    ++line_number;
    absl::string_view text = absl::StripAsciiWhitespace(line);
    if (text.empty() || text[0] == '#') continue;
    const std::vector<absl::string_view> cells = absl::StrSplit(text, ',');
    auto where = [&] { return absl::StrCat((*in)->path(), ":", line_number, ": "); };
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
  if (!(*in)->status().ok()) return (*in)->status();
  if (log.t.empty()) {
    return absl::InvalidArgumentError(absl::StrCat((*in)->path(), ": no IMU samples"));
  }
  return log;
}

}  // namespace visim
