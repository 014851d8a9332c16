#include "trajectory/pose_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <system_error>

#include "absl/container/inlined_vector.h"
#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "base/echo.h"
#include "base/input_file.h"
#include "base/parse_double.h"
#include "io/text_lines.h"
#include "simd/isa.h"
#include "trajectory/decimal_time.h"

namespace visim {
namespace {

// The numbers of one line in file order, before checks that need the previous line.
struct RawPose {
  TimeNs t = 0;
  double p[3] = {0, 0, 0};
  double q_xyzw[4] = {0, 0, 0, 1};
};

// Parses one non-comment line into `pose`, or returns the problem (without file and line).
using LineParser = absl::Status (*)(absl::string_view line, RawPose* pose);

// The fields of one line: a pose line has 8, so they live on the stack (no allocation per line).
using LineFields = absl::InlinedVector<absl::string_view, 12>;

absl::Status ParseFiniteDouble(absl::string_view token, absl::string_view what, double* out) {
  if (!ParseDouble(token, out)) {
    return absl::InvalidArgumentError(
        absl::StrCat(what, " \"", EchoValue(token), "\" is not a number"));
  }
  if (!std::isfinite(*out)) {
    return absl::InvalidArgumentError(
        absl::StrCat("non-finite value ", EchoValue(token), " for ", what));
  }
  return absl::OkStatus();
}

// `form` says what the format's times are ("seconds with a decimal point" and the like), for the
// message when a token is not one.
absl::Status CheckTimeToken(absl::string_view token, std::optional<TimeNs> parsed,
                            absl::string_view form, TimeNs* out) {
  if (parsed.has_value()) {
    *out = *parsed;
    return absl::OkStatus();
  }
  double value;
  if (ParseDouble(token, &value) && !std::isfinite(value)) {
    return absl::InvalidArgumentError(
        absl::StrCat("non-finite value ", EchoValue(token), " for the time"));
  }
  return absl::InvalidArgumentError(
      absl::StrCat("time \"", EchoValue(token), "\" is not ", form, ", or is out of range"));
}

const char* const kPositionNames[3] = {"x", "y", "z"};

// The largest TUM time: int64 nanoseconds.
constexpr double kMaxTumSeconds = 9.2e9;

// A TUM file whose times are all whole numbers a median of this many seconds apart or more holds
// nanoseconds or microseconds (counted from 0, so too short for LooksLikeNanoseconds): as seconds
// its poses would be hours apart, and a run would simulate years.
constexpr double kWholeSecondsSpacingLimit = 1000.0;

// InvalidArgument when every time of `poses` (from a TUM file) is a whole number of seconds and
// their median spacing is at least kWholeSecondsSpacingLimit.
absl::Status CheckTumTimeUnit(const std::vector<StampedPose>& poses, const std::string& path) {
  constexpr TimeNs kSecond = 1000000000;
  if (poses.size() < 2) return absl::OkStatus();
  for (const StampedPose& pose : poses) {
    if (pose.t % kSecond != 0) return absl::OkStatus();
  }
  std::vector<TimeNs> steps(poses.size() - 1);
  for (size_t i = 1; i < poses.size(); ++i) steps[i - 1] = poses[i].t - poses[i - 1].t;
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  const double median_s = NanosToSeconds(steps[steps.size() / 2]);
  if (median_s < kWholeSecondsSpacingLimit) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrCat(path, ":", poses[1].line,
                   ": every time is a whole number, and the poses are a median ", median_s,
                   " s apart: the times look like nanoseconds or microseconds, but TUM files hold "
                   "seconds (as seconds the run would span ",
                   NanosToSeconds(poses.back().t - poses[0].t),
                   " s); write the times in seconds (divide nanoseconds by 1e9)"));
}

// An integer of 16 or more digits is a nanosecond stamp (1.4e18 for 2014), not seconds: as
// seconds it would be over 300 million years.
bool LooksLikeNanoseconds(absl::string_view token) {
  return token.size() >= 16 && IsWholeNumber(token);
}

// What separates a TUM line's fields.
bool IsBlank(char c) { return c == ' ' || c == '\t'; }

// The fields of a line between runs of spaces and tabs: absl::StrSplit with ByAnyChar and
// SkipEmpty, by hand (ByAnyChar searches with find_first_of, which builds a character table for
// every field: a tenth of a long file's reading).
void SplitOnBlanks(absl::string_view line, LineFields* fields) {
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && IsBlank(line[i])) ++i;
    if (i == line.size()) break;
    const size_t start = i;
    while (i < line.size() && !IsBlank(line[i])) ++i;
    fields->push_back(line.substr(start, i - start));
  }
}

// The common TUM line in one pass, without splitting it first: blank-separated fields, each of
// the seven numbers one that ParseLeadingDouble reads whole and finite (what ParseDouble takes
// from its token without its fallback), the time plain decimal seconds. Any other line returns
// false, and the general parser reads it, with its messages; for a line read here it gives the same
// values. `read_number` is ParseLeadingDouble or its AVX2 twin, inlined into the copy for each.
template <const char* (*read_number)(const char*, const char*, double*)>
inline __attribute__((always_inline)) bool ParseTumLineFastWith(absl::string_view line,
                                                                RawPose* pose) {
  const char* p = line.data();
  const char* const end = p + line.size();
  while (p < end && IsBlank(*p)) ++p;
  const char* time_end = p;
  while (time_end < end && !IsBlank(*time_end)) ++time_end;
  const absl::string_view time(p, static_cast<size_t>(time_end - p));
  if (LooksLikeNanoseconds(time)) return false;
  const std::optional<TimeNs> t = ParseDecimalSecondsToNanos(time);
  if (!t.has_value()) return false;
  double values[7];
  p = time_end;
  for (double& value : values) {
    if (p == end || !IsBlank(*p)) return false;
    while (p < end && IsBlank(*p)) ++p;
    p = read_number(p, end, &value);
    if (p == nullptr || !std::isfinite(value)) return false;
    if (p != end && !IsBlank(*p)) return false;  // the field goes on: not a number read whole
  }
  pose->t = *t;
  for (int k = 0; k < 3; ++k) pose->p[k] = values[k];
  for (int k = 0; k < 4; ++k) pose->q_xyzw[k] = values[3 + k];
  return true;
}

bool ParseTumLineFast(absl::string_view line, RawPose* pose) {
  return ParseTumLineFastWith<ParseLeadingDouble>(line, pose);
}

#if defined(__x86_64__)
// The same compiled for AVX2, so that ParseLeadingDoubleAvx2 inlines: a call for each number cost
// more than the vector instructions saved.
__attribute__((target("avx2"))) bool ParseTumLineFastAvx2(absl::string_view line, RawPose* pose) {
  return ParseTumLineFastWith<ParseLeadingDoubleAvx2>(line, pose);
}
#endif

// Any TUM line the fast parser does not take, with the messages for the malformed ones.
absl::Status ParseTumLineInFields(absl::string_view line, RawPose* pose) {
  LineFields fields;
  SplitOnBlanks(line, &fields);
  if (fields.size() < 8) {
    return absl::InvalidArgumentError(
        absl::StrCat("expected at least 8 space-separated values (t x y z qx qy qz qw), got ",
                     fields.size(), CommaSeparatedHint(line)));
  }
  if (LooksLikeNanoseconds(fields[0])) {
    return absl::InvalidArgumentError(absl::StrCat(
        "time \"", EchoValue(fields[0]),
        "\" looks like nanoseconds (TUM files hold seconds): use format euroc for a file of "
        "nanosecond stamps, or write the times in seconds"));
  }
  if (auto s = CheckTimeToken(fields[0], ParseDecimalSecondsToNanos(fields[0]),
                              "a decimal number of seconds (TUM)", &pose->t);
      !s.ok()) {
    // A whole number past the range: nanoseconds or microseconds counted from 0.
    if (!IsWholeNumber(fields[0])) return s;
    return absl::InvalidArgumentError(absl::StrCat(
        s.message(), " (", kMaxTumSeconds,
        " s at most): a whole number this large is most likely nanoseconds or microseconds; "
        "TUM files hold seconds"));
  }
  const char* const q_names[4] = {"qx", "qy", "qz", "qw"};
  for (int k = 0; k < 3; ++k) {
    if (auto s = ParseFiniteDouble(fields[1 + k], kPositionNames[k], &pose->p[k]); !s.ok())
      return s;
  }
  for (int k = 0; k < 4; ++k) {
    if (auto s = ParseFiniteDouble(fields[4 + k], q_names[k], &pose->q_xyzw[k]); !s.ok()) return s;
  }
  return absl::OkStatus();
}

// A TUM line: `fast`'s one pass, or field by field.
template <bool (*fast)(absl::string_view, RawPose*)>
absl::Status ParseTumLineWith(absl::string_view line, RawPose* pose) {
  if (fast(line, pose)) return absl::OkStatus();
  return ParseTumLineInFields(line, pose);
}

// The TUM line parser for the processor, chosen once per file (simd::ActiveIsa(), so that tests
// can compare the two).
LineParser TumLineParser() {
#if defined(__x86_64__)
  if (simd::ActiveIsa() >= simd::Isa::kAvx2) return ParseTumLineWith<ParseTumLineFastAvx2>;
#endif
  return ParseTumLineWith<ParseTumLineFast>;
}

absl::Status ParseEurocLine(absl::string_view line, RawPose* pose) {
  LineFields fields = absl::StrSplit(line, ',');
  if (fields.size() < 8) {
    return absl::InvalidArgumentError(absl::StrCat(
        "expected at least 8 comma-separated values (timestamp, p_x, p_y, p_z, q_w, q_x, q_y, "
        "q_z), got ",
        fields.size()));
  }
  for (auto& f : fields) f = absl::StripAsciiWhitespace(f);
  if (auto s = CheckTimeToken(fields[0], ParseIntegerNanos(fields[0]),
                              "a whole number of nanoseconds (EuRoC)", &pose->t);
      !s.ok()) {
    return s;
  }
  for (int k = 0; k < 3; ++k) {
    if (auto s = ParseFiniteDouble(fields[1 + k], kPositionNames[k], &pose->p[k]); !s.ok())
      return s;
  }
  // EuRoC writes the scalar first.
  const char* const q_names[4] = {"q_w", "q_x", "q_y", "q_z"};
  const int slot[4] = {3, 0, 1, 2};
  for (int k = 0; k < 4; ++k) {
    if (auto s = ParseFiniteDouble(fields[4 + k], q_names[k], &pose->q_xyzw[slot[k]]); !s.ok()) {
      return s;
    }
  }
  return absl::OkStatus();
}

// How many poses to reserve for the file at `path`: its size over the mean length of the lines
// in its first 16 KiB (a pose file's lines are alike), with 1/32 spare, so that the poses are
// read into one block of about their size, neither copied at every doubling nor copied once more
// out of a block several times too large. A compressed file's size says little: there a line is
// bounded by its 8 numbers and 8 separators. At most kMaxReservedPoses (2.6 MB): a larger block
// is a separate mapping of 4 KiB pages, each a fault when first filled, while a smaller one
// comes from the heap's huge pages (base/huge_page_heap.h). Longer files grow from there.
constexpr size_t kMaxReservedPoses = 32768;
size_t ReservedPoseCount(const std::string& path) {
  std::error_code size_error;
  const uintmax_t size = std::filesystem::file_size(path, size_error);
  if (size_error) return 0;
  const auto bounded = [](uintmax_t count) {
    return static_cast<size_t>(std::min<uintmax_t>(count, kMaxReservedPoses));
  };
  if (absl::EndsWith(path, ".gz")) return bounded(size / 16 + 1);
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) return 0;
  char head[1 << 14];
  const size_t read = std::fread(head, 1, sizeof head, file);
  std::fclose(file);
  const size_t lines = static_cast<size_t>(std::count(head, head + read, '\n'));
  if (read == size) return bounded(lines + 1);  // the whole file
  if (lines == 0) return bounded(size / 16 + 1);
  const uintmax_t estimate = size * lines / read + 1;
  return bounded(estimate + estimate / 32 + 16);
}

// `seconds`: the format's times are seconds (TUM), checked for another unit.
absl::StatusOr<std::vector<StampedPose>> ReadPoses(const std::string& path,
                                                   const PoseFileOptions& options,
                                                   const LineParser& parse_line, bool seconds,
                                                   PoseFileNotes* notes) {
  PoseFileNotes local_notes;
  if (notes == nullptr) notes = &local_notes;
  *notes = PoseFileNotes();
  // The file, or path.gz in its place (a ground truth written with "compression": "gzip").
  const std::string found = PlainOrGzipPath(path);
  const std::string& file_path = found.empty() ? path : found;
  if (const absl::Status readable = CheckInputFile(file_path); !readable.ok()) return readable;
  absl::StatusOr<std::unique_ptr<TextLineReader>> file = TextLineReader::Open(file_path);
  if (!file.ok()) return absl::NotFoundError(absl::StrCat(file_path, ": cannot open pose file"));
  std::vector<StampedPose> poses;
  poses.reserve(ReservedPoseCount(file_path));
  absl::string_view line;
  int line_number = 0;
  int previous_line = 0;
  bool cr_only_lines = false;
  while ((*file)->Next(&line)) {
    ++line_number;
    absl::string_view content = line;
    // Editors on Windows start UTF-8 files with a byte order mark; it is not part of the data.
    if (line_number == 1) absl::ConsumePrefix(&content, kUtf8ByteOrderMark);
    content = absl::StripAsciiWhitespace(content);
    if (content.empty() || content[0] == '#') {
      // A file whose lines end in CR alone (old Mac editors) is one line: a leading comment then
      // hides every pose.
      cr_only_lines = cr_only_lines || content.find('\r') != absl::string_view::npos;
      continue;
    }
    const auto error = [&](absl::string_view message) {
      return absl::InvalidArgumentError(absl::StrCat(file_path, ":", line_number, ": ", message));
    };
    RawPose raw;
    if (absl::Status s = parse_line(content, &raw); !s.ok()) return error(s.message());
    if (!poses.empty() && raw.t <= poses.back().t) {
      return error(absl::StrCat(raw.t == poses.back().t ? "duplicate" : "out-of-order",
                                " timestamp ", raw.t, " ns: times must increase (previous pose at ",
                                poses.back().t, " ns, line ", previous_line, ")"));
    }
    Eigen::Quaterniond q(raw.q_xyzw[3], raw.q_xyzw[0], raw.q_xyzw[1], raw.q_xyzw[2]);
    if (absl::Status s =
            NormaliseQuaternion(options.quaternion_norm_tolerance, line_number, &q, notes);
        !s.ok()) {
      return error(s.message());
    }
    StampedPose pose;
    pose.t = raw.t;
    pose.q_GI = q;
    pose.p_GI = Eigen::Vector3d(raw.p[0], raw.p[1], raw.p[2]);
    pose.line = line_number;
    poses.push_back(pose);
    previous_line = line_number;
  }
  if (!(*file)->status().ok()) return (*file)->status();
  if (poses.size() < options.min_poses) {
    return absl::InvalidArgumentError(absl::StrCat(
        file_path, ":", line_number, ": only ", poses.size(),
        poses.size() == 1 ? " pose" : " poses", ", need at least ", options.min_poses,
        options.min_poses_reason.empty() ? "" : " (" + options.min_poses_reason + ")",
        cr_only_lines ? "; its lines end in a carriage return alone (CR, as old Mac editors "
                        "wrote them), which makes them one line: convert them to LF "
                        "(tr '\\r' '\\n' < in > out)"
                      : ""));
  }
  // The spline keeps these poses for the whole run, and a block mostly unused in the heap's huge
  // pages pushes everything allocated after it into further 2 MiB pages, each zeroed by the
  // kernel when first touched (~1 ms on the virtual machines measured): a reservation far above
  // the count (a compressed file's bound, lines longer than the first block's) is given back by
  // one copy of the poses into a block of their size. The estimate's 1/32 spare is kept.
  if (seconds) {
    if (absl::Status unit = CheckTumTimeUnit(poses, file_path); !unit.ok()) return unit;
  }
  if (poses.capacity() > poses.size() + poses.size() / 16 + 64) poses.shrink_to_fit();
  return poses;
}

}  // namespace

bool IsWholeNumber(absl::string_view token) {
  return !token.empty() &&
         std::all_of(token.begin(), token.end(), [](char c) { return c >= '0' && c <= '9'; });
}

std::string NormalisedQuaternionsWarning(const std::string& path, const PoseFileNotes& notes) {
  if (notes.renormalised_count == 0) return "";
  return absl::StrFormat(
      "%s:%d: %d quaternions were off unit by more than %g and were normalised; the worst, "
      "| |q| - 1 | = %.3g, is on this line",
      path, notes.worst_norm_line, notes.renormalised_count,
      PoseFileOptions::kSilentQuaternionNormError, notes.worst_norm_error);
}

absl::Status NormaliseQuaternion(double tolerance, int line, Eigen::Quaterniond* q,
                                 PoseFileNotes* notes) {
  const double norm = q->norm();
  const double defect = std::abs(norm - 1.0);
  if (!(defect <= tolerance)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "quaternion norm ", norm, " is off unit by ", defect, ", more than the tolerance ",
        tolerance,
        defect <= 0.1 ? " (quaternion_norm_tolerance accepts and normalises such rows)" : ""));
  }
  if (defect > PoseFileOptions::kSilentQuaternionNormError) ++notes->renormalised_count;
  if (defect > notes->worst_norm_error) {
    notes->worst_norm_error = defect;
    notes->worst_norm_line = line;
  }
  q->coeffs() /= norm;
  return absl::OkStatus();
}

bool IsWholeNanoseconds(absl::string_view token) {
  absl::ConsumePrefix(&token, "-");
  return IsWholeNumber(token);
}

// From the line's first field: whole nanoseconds make it an EuRoC file; a time in seconds makes it
// TUM's columns with commas, which the euroc format would not take either (it wants whole
// nanoseconds and the quaternion scalar first), so the hint is to change the separators.
std::string CommaSeparatedHint(absl::string_view line) {
  if (std::count(line.begin(), line.end(), ',') < 7) return "";
  const absl::string_view first = absl::StripAsciiWhitespace(line.substr(0, line.find(',')));
  if (IsWholeNanoseconds(first)) {
    return "; the line is comma-separated with a whole-number stamp: an EuRoC file (ns stamps, "
           "p, q as w x y z) is read as \"euroc\" (a scene's trajectory \"format\": "
           "\"euroc\", evaluate's --format=euroc)";
  }
  return absl::StrCat(
      "; the line is comma-separated and its time \"", EchoValue(first),
      "\" is not whole nanoseconds, so it is neither TUM (separated by spaces) nor EuRoC (ns "
      "stamps, q as w x y z): if the columns are t x y z qx qy qz qw in seconds, replace the "
      "commas with spaces (tr ',' ' ' < in > out)");
}

absl::StatusOr<std::vector<StampedPose>> ReadTumPoseFile(const std::string& path,
                                                         size_t min_poses) {
  PoseFileOptions options;
  options.min_poses = min_poses;
  return ReadPoses(path, options, TumLineParser(), /*seconds=*/true, nullptr);
}

absl::StatusOr<std::vector<StampedPose>> ReadEurocPoseFile(const std::string& path,
                                                           size_t min_poses) {
  PoseFileOptions options;
  options.min_poses = min_poses;
  return ReadPoses(path, options, ParseEurocLine, /*seconds=*/false, nullptr);
}

absl::StatusOr<std::vector<StampedPose>> ReadPoseFile(const std::string& path,
                                                      const std::string& format,
                                                      const PoseFileOptions& options,
                                                      PoseFileNotes* notes) {
  if (format != "tum" && format != "euroc") {
    return absl::InvalidArgumentError(
        absl::StrCat("pose file format must be \"tum\" or \"euroc\", got \"", format, "\""));
  }
  const bool euroc = format == "euroc";
  return ReadPoses(path, options, euroc ? ParseEurocLine : TumLineParser(), !euroc, notes);
}

}  // namespace visim
