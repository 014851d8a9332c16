#include "batch/dataset_csv.h"

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "base/parse_double.h"
#include "io/text_lines.h"

namespace visim::batch {
namespace {

// Calls `row(line_number, integer first column, the other columns)` for every data line
// ('#' lines are the header) of a CSV with at least `columns` columns.
// Calls row(ints, values) for each data row: the first `integers` columns as integers (stamps
// and ids, which a double holds exactly only below 2^53), the rest of `columns` as numbers.
template <typename RowFn>
absl::Status ForEachRow(const std::string& path, size_t columns, size_t integers, RowFn row) {
  // path, or path.gz for a run written with "compression": "gzip".
  absl::StatusOr<std::unique_ptr<TextLineReader>> in = TextLineReader::Open(path);
  if (!in.ok()) return absl::NotFoundError(absl::StrCat(path, ": cannot open"));
  std::string line;
  std::vector<int64_t> ints(integers);
  std::vector<double> values(columns - integers);
  for (size_t number = 1; (*in)->Next(&line); ++number) {
    const absl::string_view text = absl::StripAsciiWhitespace(line);
    if (text.empty() || text[0] == '#') continue;
    const std::vector<absl::string_view> cells = absl::StrSplit(text, ',');
    if (cells.size() < columns) {
      return absl::InvalidArgumentError(absl::StrCat((*in)->path(), ":", number, ": expected ",
                                                     columns, " columns, found ", cells.size()));
    }
    for (size_t c = 0; c < integers; ++c) {
      if (!absl::SimpleAtoi(absl::StripAsciiWhitespace(cells[c]), &ints[c])) {
        return absl::InvalidArgumentError(absl::StrCat((*in)->path(), ":", number, ": column ",
                                                       c + 1, " is not an integer: \"", cells[c],
                                                       "\""));
      }
    }
    for (size_t c = integers; c < columns; ++c) {
      if (!ParseDouble(absl::StripAsciiWhitespace(cells[c]), &values[c - integers])) {
        return absl::InvalidArgumentError(absl::StrCat((*in)->path(), ":", number, ": column ",
                                                       c + 1, " is not a number: \"", cells[c],
                                                       "\""));
      }
    }
    row(ints, values);
  }
  return (*in)->status();
}

Eigen::Vector3d Vec3(const std::vector<double>& v, size_t at) {
  return Eigen::Vector3d(v[at], v[at + 1], v[at + 2]);
}

}  // namespace

absl::StatusOr<std::vector<ImuRecord>> ReadImuCsv(const std::string& path) {
  std::vector<ImuRecord> out;
  absl::Status status =
      ForEachRow(path, 7, 1, [&](const std::vector<int64_t>& i, const std::vector<double>& v) {
        out.push_back({i[0], Vec3(v, 0), Vec3(v, 3)});
      });
  if (!status.ok()) return status;
  return out;
}

absl::StatusOr<std::vector<GroundTruthRecord>> ReadGroundTruthCsv(const std::string& path) {
  std::vector<GroundTruthRecord> out;
  absl::Status status =
      ForEachRow(path, 17, 1, [&](const std::vector<int64_t>& i, const std::vector<double>& v) {
        GroundTruthRecord r;
        r.t = i[0];
        r.p_GI = Vec3(v, 0);
        r.q_GI = Eigen::Quaterniond(v[3], v[4], v[5], v[6]).normalized();  // w x y z
        r.v_G = Vec3(v, 7);
        r.bias_gyro = Vec3(v, 10);
        r.bias_accel = Vec3(v, 13);
        out.push_back(r);
      });
  if (!status.ok()) return status;
  return out;
}

absl::StatusOr<std::vector<FeatureRecord>> ReadFeaturesCsv(const std::string& path) {
  std::vector<FeatureRecord> out;
  absl::Status status =
      ForEachRow(path, 6, 2, [&](const std::vector<int64_t>& i, const std::vector<double>& v) {
        out.push_back({i[0], i[1], Eigen::Vector2d(v[0], v[1]), Eigen::Vector2d(v[2], v[3])});
      });
  if (!status.ok()) return status;
  return out;
}

absl::StatusOr<std::map<int64_t, Eigen::Vector3d>> ReadPointCloudCsv(const std::string& path) {
  std::map<int64_t, Eigen::Vector3d> out;
  absl::Status status = ForEachRow(
      path, 4, 1,
      [&](const std::vector<int64_t>& i, const std::vector<double>& v) { out[i[0]] = Vec3(v, 0); });
  if (!status.ok()) return status;
  return out;
}

}  // namespace visim::batch
