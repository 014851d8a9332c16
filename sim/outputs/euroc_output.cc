// "euroc": an EuRoC/ASL-style dataset folder.
//   mav0/imu0/data.csv                       #timestamp [ns], w_RS_S_{x,y,z}, a_RS_S_{x,y,z}
//   mav0/imu0/sensor.yaml
//   mav0/state_groundtruth_estimate0/data.csv  p, q (w x y z), v, b_w, b_a at every IMU sample
//                                            (or at groundtruth_rate_hz, groundtruth_rate.h)
//                                            With "groundtruth_columns": "pose_velocity" only
//                                            p, q, v (the first 11 columns); with "biases" the
//                                            file is biases.csv: stamp, b_w, b_a. A Monte Carlo
//                                            batch shares the first and keeps the second per run
//                                            (batch/shared_truth.h).
//   mav0/cam<i>/data.csv                     every frame: #timestamp [ns],filename (EuRoC's
//                                            frame list; filename is <stamp>.png, present
//                                            under data/ only when images are rendered)
//   mav0/cam<i>/features.csv                 one row per observation: stamp, id, u, v, u_true,
//                                            v_true (u, v only with "true_pixels": false); the 3D
//                                            point is the id's pointcloud0 row
//   mav0/cam<i>/sensor.yaml
//   mav0/pointcloud0/data.csv                the feature map: id, x, y, z
// With "compression": "gzip" every .csv above is <name>.csv.gz instead (same text, gzipped).

#include <algorithm>
#include <charconv>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "imu/imu.h"
#include "io/atomic_file.h"
#include "io/text_writer.h"
#include "plugins/registry.h"
#include "rig/camera_rig.h"
#include "sim/camera_frame.h"
#include "sim/output_sink.h"
#include "sim/outputs/groundtruth_rate.h"
#include "sim/outputs/sensor_yaml.h"
#include "sim/outputs/stamped_rows.h"

namespace visim {
namespace {

struct EurocParams {
  bool imu = true;
  bool groundtruth = true;
  bool features = true;
  bool map = true;
  bool frames = true;
  bool true_pixels = true;
  double groundtruth_rate_hz = 0.0;
  std::string groundtruth_columns = "all";
  std::string compression = "none";
  int compression_level = 1;
  template <typename V>
  void Fields(V& v) {
    v("imu", imu, Field().Doc("write mav0/imu0"));
    v("groundtruth", groundtruth, Field().Doc("write mav0/state_groundtruth_estimate0"));
    v("features", features, Field().Doc("write mav0/cam<i>/features.csv"));
    v("map", map, Field().Doc("write mav0/pointcloud0/data.csv"));
    v("frames", frames,
      Field().Doc("write mav0/cam<i>/data.csv, every frame stamp (also frames with nothing seen)"));
    v("true_pixels", true_pixels,
      Field().Doc("write each observation's noise-free pixel (u_true, v_true) in features.csv; "
                  "false: stamp, id, u, v, 40 % fewer bytes"));
    v("groundtruth_rate_hz", groundtruth_rate_hz,
      Field().Min(0).Doc("ground-truth rows per second, at IMU samples (e.g. EuRoC's 200); 0: "
                         "every IMU sample"));
    v("groundtruth_columns", groundtruth_columns,
      Field()
          .OneOf({"all", "pose_velocity", "biases"})
          .Doc("all: EuRoC's 17 columns; pose_velocity: the first 11 (what the seeds do not "
               "change); biases: stamp and the 6 bias columns, as biases.csv"));
    v("compression", compression,
      Field()
          .OneOf({"none", "gzip"})
          .Doc(
              "gzip: every CSV file is written as <name>.csv.gz (pandas and numpy read it as is)"));
    v("compression_level", compression_level,
      Field().Range(1, 9).Doc("gzip level: 1 fastest, 9 smallest; with compression \"gzip\""));
  }
  // A level other than the default only matters with gzip; without it, it is almost surely a
  // forgotten `compression` (the default level cannot be told from one not given, and is fine).
  void Validate(const std::string& path, ConfigErrors* errors) const {
    if (compression == "none" && compression_level != EurocParams().compression_level) {
      errors->Add(JoinPath(path, "compression_level"),
                  absl::StrCat(compression_level,
                               " has no effect with compression \"none\"; set compression to "
                               "\"gzip\" or leave the level out"));
    }
  }
};

// Each file (or a camera's pair of files) is a part of its own (OutputSink::Parts), so that the
// output threads can write them at the same time.

// mav0/imu0/data.csv
class ImuFile : public EventSink {
 public:
  void OnImu(const ImuSample& s) override {
    const double values[6] = {s.wm.x(), s.wm.y(), s.wm.z(), s.am.x(), s.am.y(), s.am.z()};
    block_.Add(s.t, values, &writer);
    ++rows;
  }
  // Writes the rows held back; before the writer closes.
  void WritePending() { block_.Write(&writer); }

  TextWriter writer;
  int64_t rows = 0;

 private:
  StampedRows block_{6};
};

// The ground truth's 16 columns after the stamp, as EuRoC heads them.
constexpr const char* kGroundTruthHeads[16] = {"p_RS_R_x [m]",
                                               "p_RS_R_y [m]",
                                               "p_RS_R_z [m]",
                                               "q_RS_w []",
                                               "q_RS_x []",
                                               "q_RS_y []",
                                               "q_RS_z []",
                                               "v_RS_R_x [m s^-1]",
                                               "v_RS_R_y [m s^-1]",
                                               "v_RS_R_z [m s^-1]",
                                               "b_w_RS_S_x [rad s^-1]",
                                               "b_w_RS_S_y [rad s^-1]",
                                               "b_w_RS_S_z [rad s^-1]",
                                               "b_a_RS_S_x [m s^-2]",
                                               "b_a_RS_S_y [m s^-2]",
                                               "b_a_RS_S_z [m s^-2]"};

// What "groundtruth_columns" writes: columns [first, end) of the 16, into `file`.
struct GroundTruthColumns {
  int first;
  int end;
  const char* file;
};
GroundTruthColumns GroundTruthColumnsFor(const std::string& choice) {
  if (choice == "biases") return {10, 16, "biases.csv"};
  if (choice == "pose_velocity") return {0, 10, "data.csv"};
  return {0, 16, "data.csv"};  // "all"
}

// mav0/state_groundtruth_estimate0/data.csv (or biases.csv)
class GroundTruthFile : public EventSink {
 public:
  GroundTruthFile(double rate_hz, GroundTruthColumns columns)
      : columns_(columns), block_(columns.end - columns.first), rate_(rate_hz) {}

  const char* file_name() const { return columns_.file; }
  void Start(TimeNs origin) { rate_.Start(origin); }
  void WriteHeader() {
    writer.Append("#timestamp [ns]");
    for (int c = columns_.first; c < columns_.end; ++c) {
      writer.Append(",");
      writer.Append(kGroundTruthHeads[c]);
    }
    writer.EndLine();
  }

  void OnImu(const ImuSample& s) override {
    if (!rate_.Take(s.t)) return;
    // The pose and velocity columns come with the sample (the biases alone are what a Monte
    // Carlo run writes per run, with the shared layout).
    Eigen::Quaterniond q(s.R_GI);
    q.normalize();
    if (q.w() < 0) q.coeffs() = -q.coeffs();  // one sign, so files diff cleanly
    const double values[16] = {s.p_GI.x(),
                               s.p_GI.y(),
                               s.p_GI.z(),
                               q.w(),
                               q.x(),
                               q.y(),
                               q.z(),
                               s.v_G.x(),
                               s.v_G.y(),
                               s.v_G.z(),
                               s.bias_gyro.x(),
                               s.bias_gyro.y(),
                               s.bias_gyro.z(),
                               s.bias_accel.x(),
                               s.bias_accel.y(),
                               s.bias_accel.z()};
    block_.Add(s.t, values + columns_.first, &writer);
    ++rows;
  }
  // Writes the rows held back; before the writer closes.
  void WritePending() { block_.Write(&writer); }

  TextWriter writer;
  int64_t rows = 0;

 private:
  GroundTruthColumns columns_;
  StampedRows block_;
  GroundTruthRate rate_;
};

// mav0/cam<i>/features.csv and mav0/cam<i>/data.csv, for one camera's frames.
class CameraFiles : public EventSink {
 public:
  CameraFiles(int camera_id, bool true_pixels)
      : camera_id_(camera_id), columns_(true_pixels ? 4 : 2) {}

  void OnFrame(const CameraFrame& frame) override;

  TextWriter features;
  TextWriter frames;
  int64_t feature_rows = 0, frame_rows = 0;

 private:
  int camera_id_;
  size_t columns_;  // u, v and, with true_pixels, u_true, v_true
  ShortestDoubleTexts texts_;
};

void CameraFiles::OnFrame(const CameraFrame& frame) {
  if (frame.camera_id != camera_id_) return;
  // The stamp is the same on every row of the frame: format it once.
  char stamp[24];
  const size_t stamp_size = std::to_chars(stamp, stamp + sizeof(stamp), frame.t_cam).ptr - stamp;
  const absl::string_view stamp_text(stamp, stamp_size);
  if (frames.is_open()) {
    frames.Append(stamp_text);
    frames.Comma();
    frames.Append(stamp_text);
    frames.Append(".png");
    frames.EndLine();
    ++frame_rows;
  }
  if (!features.is_open()) return;
  // A block of rows' values at a time, their digits found together (ShortestDoubleTexts: four
  // values alone would not fill the formatter's lanes).
  const std::vector<CameraObservation>& observations = *frame.observations;
  constexpr size_t kMaxColumns = 4;
  const size_t block_capacity = ShortestDoubleTexts::kCapacity / columns_;
  for (size_t begin = 0; begin < observations.size(); begin += block_capacity) {
    const size_t block_rows = std::min(block_capacity, observations.size() - begin);
    for (size_t r = 0; r < block_rows; ++r) {
      const CameraObservation& o = observations[begin + r];
      double* const values = texts_.values() + columns_ * r;
      values[0] = o.uv_noisy.x();
      values[1] = o.uv_noisy.y();
      if (columns_ == kMaxColumns) {
        values[2] = o.uv_true.x();
        values[3] = o.uv_true.y();
      }
    }
    texts_.Find(columns_ * block_rows);
    constexpr size_t kMaxRowChars = TextWriter::kMaxIntChars + 1 + TextWriter::kMaxIntChars + 1 +
                                    ShortestDoublesScratchChars(kMaxColumns);
    for (size_t r = 0; r < block_rows; ++r) {
      char* out = features.BeginLine(kMaxRowChars);
      std::memcpy(out, stamp, stamp_size);
      out += stamp_size;
      *out++ = ',';
      out = std::to_chars(out, out + TextWriter::kMaxIntChars,
                          static_cast<int64_t>(observations[begin + r].feature_id))
                .ptr;
      *out++ = ',';
      features.EndLineAt(texts_.Write(columns_ * r, columns_, ',', out));
    }
  }
  feature_rows += static_cast<int64_t>(observations.size());
}

class EurocOutput : public OutputSink {
 public:
  using Params = EurocParams;
  static absl::StatusOr<std::unique_ptr<EurocOutput>> Create(const Params& params) {
    return std::make_unique<EurocOutput>(params);
  }
  explicit EurocOutput(const Params& params)
      : params_(params),
        groundtruth_(params.groundtruth_rate_hz,
                     GroundTruthColumnsFor(params.groundtruth_columns)) {}

  absl::Status Open(const OutputContext& context) override {
    context_ = context;
    const std::string mav0 = context.dir + "/mav0";
    if (context.imu != nullptr && params_.imu) {
      VISIM_RETURN_IF_ERROR(EnsureWritableDirectory(mav0 + "/imu0"));
      TextWriter& imu = imu_.writer;
      VISIM_RETURN_IF_ERROR(OpenCsv(mav0 + "/imu0/data.csv", &imu));
      imu.Append(
          "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
          "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]");
      imu.EndLine();
      VISIM_RETURN_IF_ERROR(
          WriteFileAtomically(mav0 + "/imu0/sensor.yaml", ImuSensorYaml(*context.imu)));
    }
    if (context.imu != nullptr && params_.groundtruth) {
      VISIM_RETURN_IF_ERROR(EnsureWritableDirectory(mav0 + "/state_groundtruth_estimate0"));
      VISIM_RETURN_IF_ERROR(
          OpenCsv(absl::StrCat(mav0, "/state_groundtruth_estimate0/", groundtruth_.file_name()),
                  &groundtruth_.writer));
      groundtruth_.WriteHeader();
      groundtruth_.Start(context.simulated.begin);
    }
    return OpenCameras(mav0);
  }

  std::vector<EventSink*> Parts() override {
    std::vector<EventSink*> parts;
    if (imu_.writer.is_open()) parts.push_back(&imu_);
    if (groundtruth_.writer.is_open()) parts.push_back(&groundtruth_);
    for (auto& camera : cameras_) {
      if (camera->features.is_open() || camera->frames.is_open()) parts.push_back(camera.get());
    }
    return parts;
  }

  absl::Status Close(nlohmann::json* summary) override {
    if (imu_.writer.is_open()) imu_.WritePending();
    VISIM_RETURN_IF_ERROR(imu_.writer.Close());
    if (groundtruth_.writer.is_open()) groundtruth_.WritePending();
    VISIM_RETURN_IF_ERROR(groundtruth_.writer.Close());
    int64_t feature_rows = 0, frame_rows = 0;
    for (auto& camera : cameras_) {
      VISIM_RETURN_IF_ERROR(camera->features.Close());
      VISIM_RETURN_IF_ERROR(camera->frames.Close());
      feature_rows += camera->feature_rows;
      frame_rows += camera->frame_rows;
    }
    nlohmann::json& me = (*summary)["euroc"];
    me["imu_rows"] = imu_.rows;
    me["groundtruth_rows"] = groundtruth_.rows;
    me["feature_rows"] = feature_rows;
    me["map_rows"] = map_rows_;
    me["frame_rows"] = frame_rows;
    return absl::OkStatus();
  }

 private:
  // Opens the CSV file `path`, as `path`.gz with compression.
  absl::Status OpenCsv(const std::string& path, TextWriter* writer) const {
    if (params_.compression == "gzip") {
      return writer->Open(path + ".gz", TextCompression{true, params_.compression_level});
    }
    return writer->Open(path);
  }
  absl::Status OpenCameras(const std::string& mav0);

  Params params_;
  OutputContext context_;
  ImuFile imu_;
  GroundTruthFile groundtruth_;
  std::vector<std::unique_ptr<CameraFiles>> cameras_;
  int64_t map_rows_ = 0;
};

absl::Status EurocOutput::OpenCameras(const std::string& mav0) {
  if (context_.cameras == nullptr) return absl::OkStatus();
  const std::vector<CameraParams>& cameras = context_.cameras->cameras;
  for (size_t i = 0; i < cameras.size(); ++i) {
    const std::string dir = absl::StrCat(mav0, "/cam", i);
    VISIM_RETURN_IF_ERROR(EnsureWritableDirectory(dir));
    VISIM_ASSIGN_OR_RETURN(const std::string sensor_yaml,
                           CameraSensorYaml(context_.calibration_true["cameras"][i], i));
    VISIM_RETURN_IF_ERROR(WriteFileAtomically(dir + "/sensor.yaml", sensor_yaml));
    auto camera = std::make_unique<CameraFiles>(static_cast<int>(i), params_.true_pixels);
    if (params_.features) {
      VISIM_RETURN_IF_ERROR(OpenCsv(dir + "/features.csv", &camera->features));
      camera->features.Append(
          params_.true_pixels ? "#timestamp [ns],feature_id,u [px],v [px],u_true [px],v_true [px]"
                              : "#timestamp [ns],feature_id,u [px],v [px]");
      camera->features.EndLine();
    }
    if (params_.frames) {
      VISIM_RETURN_IF_ERROR(OpenCsv(dir + "/data.csv", &camera->frames));
      camera->frames.Append("#timestamp [ns],filename");
      camera->frames.EndLine();
    }
    cameras_.push_back(std::move(camera));
  }
  if (params_.map && context_.map != nullptr) {
    VISIM_RETURN_IF_ERROR(EnsureWritableDirectory(mav0 + "/pointcloud0"));
    TextWriter map;
    VISIM_RETURN_IF_ERROR(OpenCsv(mav0 + "/pointcloud0/data.csv", &map));
    map.Append("#id,p_x [m],p_y [m],p_z [m]");
    map.EndLine();
    // The ids the cameras report for the points (use_stereo: equal; else camera 0's).
    const uint64_t id_offset = context_.cameras != nullptr ? context_.cameras->id_offset : 0;
    for (size_t i = 0; i < context_.map->size(); ++i) {
      map.AppendInt(static_cast<int64_t>(context_.map->id(i) + id_offset));
      const Eigen::Vector3d& p = context_.map->position(i);
      map.Comma();
      map.AppendDoubles(p.data(), 3);
      map.EndLine();
      ++map_rows_;
    }
    VISIM_RETURN_IF_ERROR(map.Close());
  }
  return absl::OkStatus();
}

}  // namespace
}  // namespace visim

VISIM_REGISTER_PLUGIN(
    visim::OutputSink, visim::EurocOutput, "euroc",
    "EuRoC/ASL folder: imu0, ground truth, per-camera features, map, sensor.yaml");
