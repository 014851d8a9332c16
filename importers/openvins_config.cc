#include "importers/openvins_config.h"

#include <cctype>
#include <exception>
#include <filesystem>
#include <map>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "base/echo.h"
#include "base/input_file.h"
#include "opencv2/core.hpp"

namespace visim {
namespace {

// The text of a string scalar without an inline comment. YAML ends a plain scalar where " #"
// starts a comment, and OpenVINS's own configs put one after most values
// ("use_stereo: true # if we have ..."), but OpenCV's FileStorage keeps it in the string.
std::string ScalarText(const cv::FileNode& value) {
  std::string s = value;
  for (size_t i = 1; i < s.size(); ++i) {
    if (s[i] == '#' && (s[i - 1] == ' ' || s[i - 1] == '\t')) {
      s.resize(i);
      break;
    }
  }
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.pop_back();
  return s;
}

// An exception's message for an error, bounded: OpenCV's own without its file/line preamble.
std::string ExceptionText(const std::exception& e) {
  const auto* cv_error = dynamic_cast<const cv::Exception*>(&e);
  return EchoValue(cv_error != nullptr ? cv_error->err : std::string(e.what()), kMaxEchoedMessage);
}

// node[key], or an empty node when `node` is not a mapping: OpenCV's operator[] throws (asserts)
// on a scalar or a sequence, and a malformed file can put either where a mapping belongs.
cv::FileNode Child(const cv::FileNode& node, const std::string& key) {
  return node.isMap() ? node[key] : cv::FileNode();
}

#define VISIM_YAML_TRY(expr)        \
  do {                              \
    const absl::Status s_ = (expr); \
    if (!s_.ok()) return s_;        \
  } while (false)

// The line's key when it is a block mapping entry ("  cam0:", "key: value"), with its
// indentation; false for comments, sequence items, blank and other lines.
bool MappingKey(absl::string_view line, size_t* indent, std::string* key) {
  size_t i = 0;
  while (i < line.size() && line[i] == ' ') ++i;
  size_t end = i;
  while (end < line.size() &&
         (std::isalnum(static_cast<unsigned char>(line[end])) || line[end] == '_')) {
    ++end;
  }
  if (end == i || end >= line.size() || line[end] != ':') return false;
  if (end + 1 < line.size() && line[end + 1] != ' ' && line[end + 1] != '\t') return false;
  *indent = i;
  *key = std::string(line.substr(i, end - i));
  return true;
}

// Two checks of the block layout, made before OpenCV's FileStorage sees the text:
// - OpenCV keeps the last of two equal keys in one mapping (a second `cam0:` block silently
//   replaces the first); a config with one is refused, naming both lines.
// - A line indented less than the document's first line is invalid YAML (the root node cannot
//   end and another begin), and OpenCV 4.6's parser loops forever on some such files (an
//   indented list followed by `key:` and a list at the left margin): refused, naming both lines.
absl::Status CheckBlockLayout(const std::string& path, absl::string_view text) {
  struct Level {
    size_t indent;
    std::map<std::string, int> lines;  // key -> line where it was first given
  };
  std::vector<Level> levels;
  int line_number = 0;
  size_t root_indent = 0;
  int root_line = 0;  // the document's first content line; 0 before it
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    ++line_number;
    size_t first = 0;
    while (first < line.size() && line[first] == ' ') ++first;
    const bool content = first < line.size() && line[first] != '#' && line[first] != '\r' &&
                         line[first] != '\t' && !absl::StartsWith(line, "%");
    // A new document: "---" alone or before a space (a line "----x" is content, and OpenCV's
    // parser loops on some files with one after an indented list).
    const absl::string_view trimmed = absl::StripTrailingAsciiWhitespace(line);
    if (trimmed == "---" || absl::StartsWith(line, "--- ")) {
      root_line = 0;
      levels.clear();
      continue;
    }
    if (content && root_line == 0) {
      root_indent = first;
      root_line = line_number;
    } else if (content && first < root_indent) {
      return absl::InvalidArgumentError(
          absl::StrCat(path, ":", line_number, ": indented less than the document's first line (",
                       root_line, "); this is not valid YAML"));
    }
    if (first < line.size() && line[first] == '-') {
      // A sequence item starts new mappings below it.
      while (!levels.empty() && levels.back().indent > first) levels.pop_back();
      continue;
    }
    size_t indent = 0;
    std::string key;
    if (!MappingKey(line, &indent, &key)) continue;
    while (!levels.empty() && levels.back().indent > indent) levels.pop_back();
    if (levels.empty() || levels.back().indent < indent) levels.push_back({indent, {}});
    const auto [it, inserted] = levels.back().lines.emplace(key, line_number);
    if (!inserted) {
      return absl::InvalidArgumentError(absl::StrCat(path, ":", line_number, ": ", EchoValue(key),
                                                     " is given twice (first at line ", it->second,
                                                     ")"));
    }
  }
  return absl::OkStatus();
}

// One YAML file open through OpenCV's FileStorage, with errors that name the file and key.
class YamlFile {
 public:
  static absl::StatusOr<YamlFile> Open(const std::string& path) {
    absl::StatusOr<std::string> text = ReadWholeFile(path);
    if (!text.ok()) return text.status();
    if (text->find_first_not_of(" \t\r\n") == std::string::npos) {
      return absl::InvalidArgumentError(
          absl::StrCat(path, ": the file is empty (expected an OpenVINS or Kalibr YAML file)"));
    }
    VISIM_YAML_TRY(CheckBlockLayout(path, *text));
    // OpenCV wants a "%YAML:1.0" first line, which OpenVINS's own files have and Kalibr's do
    // not; OpenVINS reads both, so a file without it is read as if it had it.
    if (!absl::StartsWith(*text, "%YAML")) *text = "%YAML:1.0\n" + *text;
    YamlFile file(path);
    try {
      file.storage_.open(*text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
    } catch (const std::exception& e) {
      // Besides its own cv::Exception, OpenCV 4.6's parser lets library exceptions out on some
      // malformed files (a std::length_error, found by the fuzz target).
      return absl::InvalidArgumentError(
          absl::StrCat(path, ": not a readable YAML file (", ExceptionText(e), ")"));
    }
    if (!file.storage_.isOpened()) {
      return absl::InvalidArgumentError(absl::StrCat(path, ": not a readable YAML file"));
    }
    return file;
  }

  cv::FileNode Root() const { return storage_.root(); }
  const std::string& path() const { return path_; }

  // Reads `node[key]` into `out` if present; a value of the wrong kind is an error.
  template <typename T>
  absl::Status Optional(const cv::FileNode& node, const std::string& key, const std::string& where,
                        T* out) const {
    const cv::FileNode value = Child(node, key);
    if (value.empty() || value.isNone()) return absl::OkStatus();
    if constexpr (std::is_same_v<T, std::string>) {
      if (!value.isString()) return Bad(where, key, "a string");
      *out = ScalarText(value);
    } else if constexpr (std::is_same_v<T, bool>) {
      if (value.isString()) {
        const std::string s = ScalarText(value);
        if (s != "true" && s != "false") return Bad(where, key, "true or false");
        *out = s == "true";
      } else if (value.isInt()) {
        *out = static_cast<int>(value) != 0;
      } else {
        return Bad(where, key, "true or false");
      }
    } else {
      if (!value.isReal() && !value.isInt()) return Bad(where, key, "a number");
      *out = static_cast<T>(static_cast<double>(value));
    }
    return absl::OkStatus();
  }

  // A numeric sequence of exactly `n` values (n = 0: any length).
  absl::Status Numbers(const cv::FileNode& node, const std::string& key, const std::string& where,
                       size_t n, bool required, std::vector<double>* out) const {
    const cv::FileNode value = Child(node, key);
    if (value.empty() || value.isNone()) {
      if (required)
        return absl::InvalidArgumentError(absl::StrCat(path_, ": ", where, key, " is missing"));
      return absl::OkStatus();
    }
    if (!value.isSeq() || (n != 0 && value.size() != n)) {
      return Bad(where, key,
                 n == 0 ? "a list of numbers" : absl::StrCat("a list of ", n, " numbers"));
    }
    out->clear();
    for (const cv::FileNode& e : value) {
      if (!e.isReal() && !e.isInt()) return Bad(where, key, "a list of numbers");
      out->push_back(static_cast<double>(e));
    }
    return absl::OkStatus();
  }

  // A matrix given as a list of rows.
  template <int R, int C>
  absl::Status Matrix(const cv::FileNode& node, const std::string& key, const std::string& where,
                      Eigen::Matrix<double, R, C>* out) const {
    const cv::FileNode value = Child(node, key);
    if (value.empty() || value.isNone()) return absl::OkStatus();
    if (!value.isSeq() || value.size() != R) return Bad(where, key, absl::StrCat(R, " rows"));
    for (int r = 0; r < R; ++r) {
      const cv::FileNode row = value[r];
      if (!row.isSeq() || row.size() != C)
        return Bad(where, key, absl::StrCat(R, " rows of ", C, " numbers"));
      for (int c = 0; c < C; ++c) {
        if (!row[c].isReal() && !row[c].isInt()) return Bad(where, key, "numbers");
        (*out)(r, c) = static_cast<double>(row[c]);
      }
    }
    return absl::OkStatus();
  }

 private:
  explicit YamlFile(std::string path) : path_(std::move(path)) {}
  absl::Status Bad(const std::string& where, const std::string& key,
                   const std::string& what) const {
    return absl::InvalidArgumentError(absl::StrCat(path_, ": ", where, key, ": expected ", what));
  }

  std::string path_;
  cv::FileStorage storage_;
};

absl::Status ReadImuChain(const std::string& path, OpenVinsImu* imu) {
  auto file = YamlFile::Open(path);
  if (!file.ok()) return file.status();
  const cv::FileNode node = Child(file->Root(), "imu0");
  if (node.empty()) return absl::InvalidArgumentError(absl::StrCat(path, ": no imu0 entry"));
  if (!node.isMap()) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": imu0: expected a mapping of keys"));
  }
  const std::string where = "imu0.";
  VISIM_YAML_TRY(
      file->Optional(node, "gyroscope_noise_density", where, &imu->gyroscope_noise_density));
  VISIM_YAML_TRY(file->Optional(node, "gyroscope_random_walk", where, &imu->gyroscope_random_walk));
  VISIM_YAML_TRY(file->Optional(node, "accelerometer_noise_density", where,
                                &imu->accelerometer_noise_density));
  VISIM_YAML_TRY(
      file->Optional(node, "accelerometer_random_walk", where, &imu->accelerometer_random_walk));
  VISIM_YAML_TRY(file->Optional(node, "model", where, &imu->model));
  VISIM_YAML_TRY(file->Matrix(node, "Tw", where, &imu->Tw));
  VISIM_YAML_TRY(file->Matrix(node, "Ta", where, &imu->Ta));
  VISIM_YAML_TRY(file->Matrix(node, "R_IMUtoGYRO", where, &imu->R_IMUtoGYRO));
  VISIM_YAML_TRY(file->Matrix(node, "R_IMUtoACC", where, &imu->R_IMUtoACC));
  VISIM_YAML_TRY(file->Matrix(node, "Tg", where, &imu->Tg));
  if (imu->model != "kalibr" && imu->model != "rpng") {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": imu0.model: \"", imu->model, "\" is not kalibr or rpng"));
  }
  return absl::OkStatus();
}

absl::Status ReadCameraChain(const std::string& path, int max_cameras,
                             std::vector<OpenVinsCamera>* cameras) {
  auto file = YamlFile::Open(path);
  if (!file.ok()) return file.status();
  for (int i = 0; i < max_cameras; ++i) {
    OpenVinsCamera cam;
    cam.name = absl::StrCat("cam", i);
    const cv::FileNode node = Child(file->Root(), cam.name);
    if (node.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat(path, ": max_cameras is ", max_cameras, " but there is no ", cam.name));
    }
    if (!node.isMap()) {
      return absl::InvalidArgumentError(
          absl::StrCat(path, ": ", cam.name, ": expected a mapping of keys"));
    }
    const std::string where = cam.name + ".";
    VISIM_YAML_TRY(file->Optional(node, "distortion_model", where, &cam.distortion_model));
    std::vector<double> values;
    VISIM_YAML_TRY(file->Numbers(node, "intrinsics", where, 4, true, &values));
    cam.intrinsics = Eigen::Vector4d(values[0], values[1], values[2], values[3]);
    VISIM_YAML_TRY(file->Numbers(node, "distortion_coeffs", where, 4, true, &cam.distortion));
    VISIM_YAML_TRY(file->Numbers(node, "resolution", where, 2, true, &values));
    cam.width = static_cast<int>(values[0]);
    cam.height = static_cast<int>(values[1]);
    // Kalibr writes T_cam_imu; OpenVINS's own files use T_imu_cam. One of them is required.
    const bool has_imu_cam = !Child(node, "T_imu_cam").empty();
    const bool has_cam_imu = !Child(node, "T_cam_imu").empty();
    if (has_imu_cam == has_cam_imu) {
      return absl::InvalidArgumentError(
          absl::StrCat(path, ": ", where,
                       has_imu_cam ? "has both T_imu_cam and T_cam_imu"
                                   : "needs T_imu_cam (or Kalibr's T_cam_imu)"));
    }
    if (has_imu_cam) {
      VISIM_YAML_TRY(file->Matrix(node, "T_imu_cam", where, &cam.T_imu_cam));
    } else {
      Eigen::Matrix4d T_cam_imu = Eigen::Matrix4d::Identity();
      VISIM_YAML_TRY(file->Matrix(node, "T_cam_imu", where, &T_cam_imu));
      cam.T_imu_cam.setIdentity();
      cam.T_imu_cam.topLeftCorner<3, 3>() = T_cam_imu.topLeftCorner<3, 3>().transpose();
      cam.T_imu_cam.topRightCorner<3, 1>() =
          -T_cam_imu.topLeftCorner<3, 3>().transpose() * T_cam_imu.topRightCorner<3, 1>();
    }
    VISIM_YAML_TRY(file->Optional(node, "timeshift_cam_imu", where, &cam.timeshift_cam_imu));
    if (cam.distortion_model != "radtan" && cam.distortion_model != "equidistant") {
      return absl::InvalidArgumentError(absl::StrCat(path, ": ", where, "distortion_model: \"",
                                                     cam.distortion_model,
                                                     "\" is not radtan or equidistant"));
    }
    cameras->push_back(std::move(cam));
  }
  return absl::OkStatus();
}

absl::StatusOr<OpenVinsConfig> ReadConfigFiles(const std::string& estimator_config_path) {
  auto file = YamlFile::Open(estimator_config_path);
  if (!file.ok()) return file.status();
  OpenVinsConfig config;
  config.source = estimator_config_path;
  const cv::FileNode root = file->Root();
  VISIM_YAML_TRY(file->Optional(root, "gravity_mag", "", &config.gravity_mag));
  VISIM_YAML_TRY(file->Optional(root, "use_stereo", "", &config.use_stereo));
  VISIM_YAML_TRY(file->Optional(root, "max_cameras", "", &config.max_cameras));
  VISIM_YAML_TRY(file->Optional(root, "num_pts", "", &config.num_pts));
  VISIM_YAML_TRY(file->Optional(root, "up_msckf_sigma_px", "", &config.up_msckf_sigma_px));
  VISIM_YAML_TRY(file->Optional(root, "sim_seed_state_init", "", &config.sim_seed_state_init));
  VISIM_YAML_TRY(file->Optional(root, "sim_seed_preturb", "", &config.sim_seed_preturb));
  VISIM_YAML_TRY(file->Optional(root, "sim_seed_measurements", "", &config.sim_seed_measurements));
  VISIM_YAML_TRY(file->Optional(root, "sim_do_perturbation", "", &config.sim_do_perturbation));
  VISIM_YAML_TRY(file->Optional(root, "sim_traj_path", "", &config.sim_traj_path));
  VISIM_YAML_TRY(
      file->Optional(root, "sim_distance_threshold", "", &config.sim_distance_threshold));
  VISIM_YAML_TRY(file->Optional(root, "sim_freq_cam", "", &config.sim_freq_cam));
  VISIM_YAML_TRY(file->Optional(root, "sim_freq_imu", "", &config.sim_freq_imu));
  VISIM_YAML_TRY(
      file->Optional(root, "sim_min_feature_gen_dist", "", &config.sim_min_feature_gen_dist));
  VISIM_YAML_TRY(
      file->Optional(root, "sim_max_feature_gen_dist", "", &config.sim_max_feature_gen_dist));
  if (config.max_cameras < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat(estimator_config_path, ": max_cameras must be at least 1"));
  }

  std::string imu_file, imucam_file;
  VISIM_YAML_TRY(file->Optional(root, "relative_config_imu", "", &imu_file));
  VISIM_YAML_TRY(file->Optional(root, "relative_config_imucam", "", &imucam_file));
  if (imu_file.empty() || imucam_file.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(
        estimator_config_path, ": relative_config_imu and relative_config_imucam are required"));
  }
  const std::string dir = std::filesystem::path(estimator_config_path).parent_path().string();
  // Relative names are beside the estimator config; an absolute one is taken as it is.
  const auto beside = [&dir](const std::string& name) {
    return (std::filesystem::path(dir) / name).string();
  };
  VISIM_YAML_TRY(ReadImuChain(beside(imu_file), &config.imu));
  VISIM_YAML_TRY(ReadCameraChain(beside(imucam_file), config.max_cameras, &config.cameras));
  return config;
}

}  // namespace

absl::StatusOr<OpenVinsConfig> ReadOpenVinsConfig(const std::string& estimator_config_path) {
  // Every lookup above checks the node's kind first; this is the net for an OpenCV assertion or
  // library exception that a malformed file still reaches, so that it becomes an error instead
  // of an abort.
  try {
    return ReadConfigFiles(estimator_config_path);
  } catch (const std::exception& e) {
    return absl::InvalidArgumentError(absl::StrCat(estimator_config_path,
                                                   " (or a chain file it names): not readable (",
                                                   ExceptionText(e), ")"));
  }
}

}  // namespace visim
