#include "reader/visim_folder.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "base/parse_double.h"
#include "base/status_macros.h"
#include "io/text_lines.h"

namespace visim {
namespace {

// The rows of a visim CSV ('#' header lines skipped): the integer first field (and, with
// `integer_second`, the second: an id, which a double holds exactly only below 2^53) and the
// other `columns - 1` or `columns - 2` numbers. A file that does not exist gives no rows.
struct CsvRow {
  int64_t first = 0;
  int64_t second = 0;
  std::vector<double> values;
};

absl::StatusOr<std::vector<CsvRow>> ReadCsv(const std::string& path, size_t columns,
                                            bool integer_second = false) {
  std::vector<CsvRow> rows;
  if (!PlainOrGzipExists(path)) {
    // A link whose file is gone (a Monte Carlo run's link into its batch's shared/) is an
    // error, not an absent file.
    std::error_code ec;
    for (const std::string& link : {path, path + ".gz"}) {
      if (std::filesystem::is_symlink(link, ec)) return FileNotFoundError(path);
    }
    return rows;
  }
  // path, or path.gz for a folder written with "compression": "gzip".
  VISIM_ASSIGN_OR_RETURN(std::unique_ptr<TextLineReader> in, TextLineReader::Open(path));
  std::string line;
  for (int number = 1; in->Next(&line); ++number) {
    if (line.empty() || line[0] == '#') continue;
    const std::vector<absl::string_view> fields = absl::StrSplit(line, ',');
    CsvRow row;
    bool ok = fields.size() >= columns && absl::SimpleAtoi(fields[0], &row.first);
    if (ok && integer_second) ok = absl::SimpleAtoi(fields[1], &row.second);
    for (size_t k = integer_second ? 2 : 1; ok && k < columns; ++k) {
      double v = 0.0;
      ok = ParseDouble(fields[k], &v);
      row.values.push_back(v);
    }
    if (!ok) {
      return absl::InvalidArgumentError(
          absl::StrCat(in->path(), ":", number, ": expected ", columns, " numeric fields"));
    }
    rows.push_back(std::move(row));
  }
  if (!in->status().ok()) return in->status();
  return rows;
}

// time_offset_s of a camera's sensor.yaml (0 when absent), in ns.
absl::StatusOr<int64_t> TimeOffsetNs(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    absl::string_view rest = line;
    if (!absl::ConsumePrefix(&rest, "time_offset_s:")) continue;
    double seconds = 0.0;
    if (!ParseDouble(absl::StripAsciiWhitespace(rest), &seconds)) {
      return absl::InvalidArgumentError(absl::StrCat(path, ":", number, ": bad time_offset_s"));
    }
    return static_cast<int64_t>(std::llround(seconds * 1e9));
  }
  return 0;
}

}  // namespace

absl::StatusOr<TrueStateRecord> VisimFolder::InitialState() const {
  if (imu.empty()) return absl::NotFoundError("no IMU samples");
  for (const TrueStateRecord& state : groundtruth) {
    if (state.t_ns == imu.front().t_ns) return state;
  }
  return absl::NotFoundError("no ground-truth row at the first IMU stamp");
}

absl::StatusOr<VisimFolder> ReadVisimFolder(const std::string& dir) {
  const std::string mav0 = dir + "/mav0";
  if (!std::filesystem::is_directory(mav0)) {
    return absl::NotFoundError(absl::StrCat(mav0, ": not a visim output folder"));
  }
  VisimFolder out;
  absl::StatusOr<std::vector<CsvRow>> imu = ReadCsv(mav0 + "/imu0/data.csv", 7);
  if (!imu.ok()) return imu.status();
  for (const CsvRow& r : *imu) {
    out.imu.push_back({r.first, Eigen::Vector3d(r.values[0], r.values[1], r.values[2]),
                       Eigen::Vector3d(r.values[3], r.values[4], r.values[5])});
  }
  // A run of a Monte Carlo batch's shared layout has the pose and velocity in data.csv (11
  // columns, shared by the batch) and its own biases in biases.csv (batch/shared_truth.h).
  const std::string gt_dir = mav0 + "/state_groundtruth_estimate0";
  const bool split = PlainOrGzipExists(gt_dir + "/biases.csv");
  std::error_code ec;
  if (split && !PlainOrGzipExists(gt_dir + "/data.csv") &&
      !std::filesystem::is_symlink(gt_dir + "/data.csv", ec) &&
      !std::filesystem::is_symlink(gt_dir + "/data.csv.gz", ec)) {
    return absl::NotFoundError(
        absl::StrCat(gt_dir,
                     ": biases.csv without data.csv (the euroc output's groundtruth_columns "
                     "\"biases\" alone): the ground truth's pose and velocity are missing"));
  }
  absl::StatusOr<std::vector<CsvRow>> gt = ReadCsv(gt_dir + "/data.csv", split ? 11 : 17);
  if (!gt.ok()) return gt.status();
  if (split) {
    absl::StatusOr<std::vector<CsvRow>> biases = ReadCsv(gt_dir + "/biases.csv", 7);
    if (!biases.ok()) return biases.status();
    for (size_t i = 0; i < gt->size() || i < biases->size(); ++i) {
      if (i >= gt->size() || i >= biases->size() || (*gt)[i].first != (*biases)[i].first) {
        return absl::InvalidArgumentError(
            absl::StrCat(gt_dir, "/biases.csv: data row ", i + 1,
                         " does not have the stamp of data.csv's row ", i + 1));
      }
      (*gt)[i].values.insert((*gt)[i].values.end(), (*biases)[i].values.begin(),
                             (*biases)[i].values.end());
    }
  }
  for (const CsvRow& r : *gt) {
    const std::vector<double>& v = r.values;
    TrueStateRecord s;
    s.t_ns = r.first;
    s.p_GI = Eigen::Vector3d(v[0], v[1], v[2]);
    s.q_GI = Eigen::Quaterniond(v[3], v[4], v[5], v[6]);  // w x y z
    s.v_GI = Eigen::Vector3d(v[7], v[8], v[9]);
    s.gyro_bias = Eigen::Vector3d(v[10], v[11], v[12]);
    s.accel_bias = Eigen::Vector3d(v[13], v[14], v[15]);
    out.groundtruth.push_back(s);
  }
  std::map<int64_t, FrameEvent> events;  // by IMU-clock time
  for (int cam = 0; std::filesystem::is_directory(absl::StrCat(mav0, "/cam", cam)); ++cam) {
    const std::string cam_dir = absl::StrCat(mav0, "/cam", cam);
    absl::StatusOr<int64_t> offset = TimeOffsetNs(cam_dir + "/sensor.yaml");
    if (!offset.ok()) return offset.status();
    absl::StatusOr<std::vector<CsvRow>> stamps = ReadCsv(cam_dir + "/data.csv", 1);
    if (!stamps.ok()) return stamps.status();
    absl::StatusOr<std::vector<CsvRow>> features =
        ReadCsv(cam_dir + "/features.csv", 4, /*integer_second=*/true);
    if (!features.ok()) return features.status();
    // features.csv rows are grouped by frame, in frame order.
    size_t next = 0;
    for (const CsvRow& stamp : *stamps) {
      FrameRecord frame;
      frame.camera = cam;
      frame.stamp_ns = stamp.first;
      for (; next < features->size() && (*features)[next].first == stamp.first; ++next) {
        const CsvRow& row = (*features)[next];
        // Ids are written as int64, at most kMaxFeatureId (2^63 - 1): never negative.
        frame.features.push_back(
            {static_cast<uint64_t>(row.second), Eigen::Vector2d(row.values[0], row.values[1])});
      }
      FrameEvent& event = events[stamp.first + *offset];
      event.t_imu_ns = stamp.first + *offset;
      event.frames.push_back(std::move(frame));
    }
    if (next != features->size()) {
      return absl::InvalidArgumentError(absl::StrCat(cam_dir, "/features.csv: row ", next + 1,
                                                     " has a stamp that is not in data.csv order"));
    }
  }
  for (auto& [t, event] : events) out.frame_events.push_back(std::move(event));
  return out;
}

}  // namespace visim
