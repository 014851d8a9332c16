#include "eval/trajectory_io.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "Eigen/Cholesky"
#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "absl/strings/strip.h"
#include "base/parse_double.h"
#include "base/status_macros.h"
#include "io/text_lines.h"
#include "trajectory/decimal_time.h"
#include "trajectory/pose_file.h"

namespace visim::eval {
namespace {

// One data line of a text file: its 1-based number and its whitespace-separated fields.
struct DataLine {
  int number = 0;
  std::vector<std::string> fields;
};

std::string Where(const std::string& path, int line) { return absl::StrCat(path, ":", line); }

// Reads the data lines of a whitespace-separated text file, skipping blank and `#` lines.
absl::StatusOr<std::vector<DataLine>> ReadDataLines(const std::string& path) {
  // path, or path.gz (a visim folder written with "compression": "gzip"), plain or gzipped.
  absl::StatusOr<std::unique_ptr<TextLineReader>> file = TextLineReader::Open(path);
  if (!file.ok()) return file.status();
  std::vector<DataLine> lines;
  std::string text;
  int number = 0;
  while ((*file)->Next(&text)) {
    ++number;
    absl::string_view view = absl::StripAsciiWhitespace(text);
    if (view.empty() || view[0] == '#') continue;
    DataLine line;
    line.number = number;
    line.fields = absl::StrSplit(view, absl::ByAnyChar(" \t"), absl::SkipEmpty());
    lines.push_back(std::move(line));
  }
  if (!(*file)->status().ok()) return (*file)->status();
  return lines;
}

absl::Status ParseFinite(const std::string& text, const std::string& where, const char* what,
                         double* out) {
  if (!ParseDouble(text, out)) {
    return absl::InvalidArgumentError(
        absl::StrCat(where, ": ", what, " '", text, "' is not a number"));
  }
  if (!std::isfinite(*out)) {
    return absl::InvalidArgumentError(absl::StrCat(where, ": ", what, " is not finite"));
  }
  return absl::OkStatus();
}

// Parses `t x y z qx qy qz qw` from fields[0..7] of `line` with the checks of the header.
absl::Status ParsePose(const DataLine& line, const std::string& where,
                       double quaternion_norm_tolerance, StampedPose* pose, PoseFileNotes* notes) {
  if (!ParseSecondsExactly(line.fields[0], &pose->t)) {
    return absl::InvalidArgumentError(
        absl::StrCat(where, ": time '", line.fields[0], "' is not a number of seconds"));
  }
  double v[7];
  static const char* kNames[7] = {"x", "y", "z", "qx", "qy", "qz", "qw"};
  for (int i = 0; i < 7; ++i) {
    VISIM_RETURN_IF_ERROR(ParseFinite(line.fields[1 + i], where, kNames[i], &v[i]));
  }
  pose->p_GI = Eigen::Vector3d(v[0], v[1], v[2]);
  Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
  if (absl::Status s = NormaliseQuaternion(quaternion_norm_tolerance, line.number, &q, notes);
      !s.ok()) {
    return absl::InvalidArgumentError(absl::StrCat(where, ": ", s.message()));
  }
  pose->q_GI = q;
  return absl::OkStatus();
}

// A symmetric matrix from its upper triangle `a11 a12 a13 a22 a23 a33`.
Eigen::Matrix3d FromUpperTriangle(const double* u) {
  Eigen::Matrix3d m;
  m << u[0], u[1], u[2], u[1], u[3], u[4], u[2], u[4], u[5];
  return m;
}

absl::Status CheckCovariance(const Eigen::Matrix3d& cov, const std::string& where,
                             const char* what) {
  Eigen::LLT<Eigen::Matrix3d> llt(cov);
  if (llt.info() != Eigen::Success) {
    return absl::InvalidArgumentError(
        absl::StrCat(where, ": ", what, " covariance is not positive definite"));
  }
  return absl::OkStatus();
}

absl::Status CheckIncreasing(const std::vector<StampedPose>& poses, const StampedPose& next,
                             const std::string& where) {
  if (!poses.empty() && next.t <= poses.back().t) {
    return absl::InvalidArgumentError(absl::StrCat(where, ": time ", NanosToSeconds(next.t),
                                                   " s does not increase (previous ",
                                                   NanosToSeconds(poses.back().t), " s)"));
  }
  return absl::OkStatus();
}

absl::Status CheckCount(const std::string& path, size_t count, const PoseFileOptions& options) {
  if (count < options.min_poses) {
    return absl::InvalidArgumentError(absl::StrCat(
        path, ": ", count, count == 1 ? " pose" : " poses", ", at least ", options.min_poses,
        " are needed",
        options.min_poses_reason.empty() ? "" : " (" + options.min_poses_reason + ")"));
  }
  return absl::OkStatus();
}

}  // namespace

bool ParseSecondsExactly(const std::string& text, TimeNs* out) {
  const std::optional<TimeNs> t = ParseDecimalSecondsToNanos(text);
  if (t.has_value()) *out = *t;
  return t.has_value();
}

absl::StatusOr<TrajectoryFormat> ParseTrajectoryFormat(const std::string& name) {
  if (name == "auto") return TrajectoryFormat::kAuto;
  if (name == "tum") return TrajectoryFormat::kTum;
  if (name == "euroc") return TrajectoryFormat::kEuroc;
  if (name == "ov_path") return TrajectoryFormat::kOpenVinsPath;
  if (name == "ov_state") return TrajectoryFormat::kOpenVinsState;
  return absl::InvalidArgumentError(
      absl::StrCat("unknown trajectory format '", name, "' (auto, tum, euroc, ov_path, ov_state)"));
}

const char* TrajectoryFormatName(TrajectoryFormat format) {
  switch (format) {
    case TrajectoryFormat::kAuto:
      return "auto";
    case TrajectoryFormat::kTum:
      return "tum";
    case TrajectoryFormat::kEuroc:
      return "euroc";
    case TrajectoryFormat::kOpenVinsPath:
      return "ov_path";
    case TrajectoryFormat::kOpenVinsState:
      return "ov_state";
  }
  return "?";
}

absl::StatusOr<TrajectoryFormat> DetectTrajectoryFormat(const std::string& path) {
  absl::StatusOr<std::unique_ptr<TextLineReader>> file = TextLineReader::Open(path);
  if (!file.ok()) return file.status();
  std::string text;
  int number = 0;
  while ((*file)->Next(&text)) {
    ++number;
    absl::string_view view = text;
    if (number == 1) absl::ConsumePrefix(&view, kUtf8ByteOrderMark);
    view = absl::StripAsciiWhitespace(view);
    if (view.empty() || view[0] == '#') continue;
    if (view.find(',') != absl::string_view::npos) {
      // EuRoC's stamps are whole nanoseconds; a full line of values with a time in seconds and
      // commas is neither format.
      const absl::string_view first = absl::StripAsciiWhitespace(view.substr(0, view.find(',')));
      const std::string hint = CommaSeparatedHint(view);
      if (IsWholeNanoseconds(first) || hint.empty()) return TrajectoryFormat::kEuroc;
      return absl::InvalidArgumentError(
          absl::StrCat(Where(path, number), ": cannot tell the format", hint));
    }
    const std::vector<absl::string_view> fields =
        absl::StrSplit(view, absl::ByAnyChar(" \t"), absl::SkipEmpty());
    if (fields.size() == 8) return TrajectoryFormat::kTum;
    if (fields.size() == 20) return TrajectoryFormat::kOpenVinsPath;
    if (fields.size() >= 19) return TrajectoryFormat::kOpenVinsState;
    return absl::InvalidArgumentError(
        absl::StrCat(Where(path, number), ": cannot tell the format from ", fields.size(),
                     " columns (expected 8, 20, 19 or more, or a CSV); pass --format"));
  }
  return absl::InvalidArgumentError(absl::StrCat(path, ": no data lines"));
}

absl::StatusOr<EvalTrajectory> ReadOpenVinsPathFile(const std::string& path,
                                                    const PoseFileOptions& options) {
  VISIM_ASSIGN_OR_RETURN(const std::vector<DataLine> lines, ReadDataLines(path));
  EvalTrajectory trajectory;
  const size_t columns = lines.empty() ? 8 : lines.front().fields.size();
  if (columns != 8 && columns != 20) {
    return absl::InvalidArgumentError(absl::StrCat(Where(path, lines.front().number), ": ", columns,
                                                   " columns, expected 8 or 20"));
  }
  for (const DataLine& line : lines) {
    const std::string where = Where(path, line.number);
    if (line.fields.size() != columns) {
      return absl::InvalidArgumentError(
          absl::StrCat(where, ": ", line.fields.size(), " columns, the first line has ", columns));
    }
    StampedPose pose;
    VISIM_RETURN_IF_ERROR(
        ParsePose(line, where, options.quaternion_norm_tolerance, &pose, &trajectory.notes));
    VISIM_RETURN_IF_ERROR(CheckIncreasing(trajectory.poses, pose, where));
    trajectory.poses.push_back(pose);
    if (columns == 20) {
      double u[12];
      for (int i = 0; i < 12; ++i) {
        VISIM_RETURN_IF_ERROR(ParseFinite(line.fields[8 + i], where, "covariance entry", &u[i]));
      }
      const Eigen::Matrix3d cov_orientation = FromUpperTriangle(u);
      const Eigen::Matrix3d cov_position = FromUpperTriangle(u + 6);
      VISIM_RETURN_IF_ERROR(CheckCovariance(cov_orientation, where, "orientation"));
      VISIM_RETURN_IF_ERROR(CheckCovariance(cov_position, where, "position"));
      trajectory.cov_orientation.push_back(cov_orientation);
      trajectory.cov_position.push_back(cov_position);
    }
  }
  VISIM_RETURN_IF_ERROR(CheckCount(path, trajectory.poses.size(), options));
  return trajectory;
}

absl::StatusOr<EvalTrajectory> ReadOpenVinsStateFile(const std::string& path,
                                                     const std::string& std_path,
                                                     const PoseFileOptions& options) {
  VISIM_ASSIGN_OR_RETURN(const std::vector<DataLine> lines, ReadDataLines(path));
  EvalTrajectory trajectory;
  for (const DataLine& line : lines) {
    const std::string where = Where(path, line.number);
    if (line.fields.size() < 8) {
      return absl::InvalidArgumentError(
          absl::StrCat(where, ": ", line.fields.size(), " columns, a state line has at least 8"));
    }
    // State lines are `t q(4) p(3) ...`; reorder into the `t p q` of ParsePose.
    DataLine reordered;
    reordered.fields = {line.fields[0], line.fields[5], line.fields[6], line.fields[7],
                        line.fields[1], line.fields[2], line.fields[3], line.fields[4]};
    StampedPose pose;
    reordered.number = line.number;
    VISIM_RETURN_IF_ERROR(
        ParsePose(reordered, where, options.quaternion_norm_tolerance, &pose, &trajectory.notes));
    VISIM_RETURN_IF_ERROR(CheckIncreasing(trajectory.poses, pose, where));
    trajectory.poses.push_back(pose);
  }
  VISIM_RETURN_IF_ERROR(CheckCount(path, trajectory.poses.size(), options));
  if (std_path.empty()) return trajectory;

  VISIM_ASSIGN_OR_RETURN(const std::vector<DataLine> std_lines, ReadDataLines(std_path));
  if (std_lines.size() != trajectory.poses.size()) {
    return absl::InvalidArgumentError(absl::StrCat(std_path, ": ", std_lines.size(), " lines, but ",
                                                   path, " has ", trajectory.poses.size()));
  }
  for (size_t k = 0; k < std_lines.size(); ++k) {
    const DataLine& line = std_lines[k];
    const std::string where = Where(std_path, line.number);
    if (line.fields.size() < 7) {
      return absl::InvalidArgumentError(
          absl::StrCat(where, ": ", line.fields.size(), " columns, a std line has at least 7"));
    }
    TimeNs t = 0;
    if (!ParseSecondsExactly(line.fields[0], &t) || t != trajectory.poses[k].t) {
      return absl::InvalidArgumentError(absl::StrCat(where, ": time '", line.fields[0],
                                                     "' differs from line ", lines[k].number,
                                                     " of ", path));
    }
    double sigma[6];
    for (int i = 0; i < 6; ++i) {
      VISIM_RETURN_IF_ERROR(
          ParseFinite(line.fields[1 + i], where, "standard deviation", &sigma[i]));
      if (!(sigma[i] > 0.0)) {
        return absl::InvalidArgumentError(
            absl::StrCat(where, ": standard deviation ", sigma[i], " is not positive"));
      }
    }
    const Eigen::Vector3d so(sigma[0], sigma[1], sigma[2]);
    const Eigen::Vector3d sp(sigma[3], sigma[4], sigma[5]);
    trajectory.cov_orientation.push_back(so.cwiseAbs2().asDiagonal());
    trajectory.cov_position.push_back(sp.cwiseAbs2().asDiagonal());
  }
  return trajectory;
}

absl::StatusOr<EvalTrajectory> ReadTrajectory(const std::string& path, TrajectoryFormat format,
                                              const std::string& std_path,
                                              const PoseFileOptions& options) {
  if (format == TrajectoryFormat::kAuto) {
    VISIM_ASSIGN_OR_RETURN(format, DetectTrajectoryFormat(path));
  }
  if (!std_path.empty() && format != TrajectoryFormat::kOpenVinsState) {
    return absl::InvalidArgumentError(absl::StrCat("a standard-deviation file (", std_path,
                                                   ") goes with the ov_state format only; ", path,
                                                   " is ", TrajectoryFormatName(format)));
  }
  EvalTrajectory trajectory;
  switch (format) {
    case TrajectoryFormat::kTum: {
      VISIM_ASSIGN_OR_RETURN(trajectory.poses,
                             ReadPoseFile(path, "tum", options, &trajectory.notes));
      return trajectory;
    }
    case TrajectoryFormat::kEuroc: {
      VISIM_ASSIGN_OR_RETURN(trajectory.poses,
                             ReadPoseFile(path, "euroc", options, &trajectory.notes));
      return trajectory;
    }
    case TrajectoryFormat::kOpenVinsPath:
      return ReadOpenVinsPathFile(path, options);
    case TrajectoryFormat::kOpenVinsState:
      return ReadOpenVinsStateFile(path, std_path, options);
    case TrajectoryFormat::kAuto:
      break;
  }
  return absl::InternalError("unreachable trajectory format");
}

}  // namespace visim::eval
