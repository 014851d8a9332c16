// "rosbag": a ROS 1 bag (format 2.0, sim/outputs/bag_writer.h) of messages serialised with
// Debian's ROS message headers, chunked and compressed as it goes, so memory stays flat however
// long the run. Topics (each one
// configurable; an empty name leaves it out; "{i}" is the camera index):
//
//   /imu0                  sensor_msgs/Imu         every IMU sample; covariances from the noise
//   /groundtruth/pose      geometry_msgs/PoseStamped   T_GI at every IMU sample (or at
//                                                      groundtruth_rate_hz, groundtruth_rate.h)
//   /groundtruth/odometry  nav_msgs/Odometry       T_GI plus velocity (in the IMU frame), likewise
//   /cam{i}/features       sensor_msgs/PointCloud  every frame's observations (layout below)
//   /cam{i}/camera_info    sensor_msgs/CameraInfo  every frame, for lenses ROS can describe
//   /cam{i}/image_raw      sensor_msgs/Image       every rendered frame (mono8 / mono16)
//
// Stamps are the integer-ns clock split into ros::Time sec/nsec (no floating point); the bag
// record time equals the header stamp. IMU and ground truth use the IMU clock, camera topics
// the camera clock, as in the EuRoC folder.
//
// IMU covariance: the diagonal of the discrete white noise, density^2 * rate_hz (the
// continuous-time densities of the gyro / accel noise chains, as in imu0/sensor.yaml). Bias
// random walks are not measurement noise and are left out. Orientation is not measured:
// orientation_covariance[0] = -1 (ROS's "no estimate") and the quaternion is all zeros.
//
// Features (sensor_msgs/PointCloud, the layout VINS-Mono/Fusion's feature tracker publishes):
//   points[k]   = (x, y, 1): the noisy pixel unprojected through the true lens to the z = 1
//                 plane; a ray at or past 90 degrees (wide fisheye) is written as its unit
//                 bearing (z <= 0), a pixel the lens cannot unproject as NaN.
//   channels    = id_of_point, u_of_point, v_of_point (noisy pixel), velocity_x_of_point,
//                 velocity_y_of_point (change of x, y since the camera's previous frame per
//                 second, 0 for a feature new in this frame), u_true_of_point, v_true_of_point.
//   Channels are float32: ids are exact up to 2^24 (a larger id is an error), pixels keep
//   float precision (the exact doubles are in the EuRoC features.csv).
//
// CameraInfo: K from fx, fy, cx, cy; R = I; P = [K | 0] (no rectification); D by lens:
//   pinhole -> plumb_bob [0 0 0 0 0]; pinhole_radtan -> plumb_bob [k1 k2 p1 p2 k3 (0)];
//   equidistant -> equidistant [k1 k2 k3 k4]. double_sphere and eucm have no ROS distortion
//   model: no CameraInfo is written for them (summary.json says so per camera), their
//   calibration is in calibration/camchain-imucam.yaml.

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_replace.h"
#include "base/status_macros.h"
#include "camera/camera_model.h"
#include "geometry_msgs/PoseStamped.h"
#include "imu/imu.h"
#include "nav_msgs/Odometry.h"
#include "noise/chain_densities.h"
#include "plugins/registry.h"
#include "rig/camera_rig.h"
#include "sensor_msgs/CameraInfo.h"
#include "sensor_msgs/Image.h"
#include "sensor_msgs/Imu.h"
#include "sensor_msgs/PointCloud.h"
#include "sim/camera_frame.h"
#include "sim/output_sink.h"
#include "sim/outputs/bag_writer.h"
#include "sim/outputs/groundtruth_rate.h"
#include "sim/outputs/sensor_yaml.h"
#include "trajectory/decimal_time.h"

namespace visim {
namespace {

// Feature ids below this are exact in a float32 channel (2^24).
constexpr uint64_t kMaxExactChannelId = uint64_t{1} << 24;

constexpr char kCameraIndex[] = "{i}";

struct RosbagParams {
  std::string filename = "dataset.bag";
  std::string compression = "lz4";
  int chunk_kib = 768;
  std::string imu_topic = "/imu0";
  std::string pose_topic = "/groundtruth/pose";
  std::string odometry_topic = "/groundtruth/odometry";
  double groundtruth_rate_hz = 0.0;
  std::string features_topic = "/cam{i}/features";
  std::string camera_info_topic = "/cam{i}/camera_info";
  std::string image_topic = "/cam{i}/image_raw";
  std::string world_frame = "world";
  std::string imu_frame = "imu0";
  std::string camera_frame = "cam{i}";

  template <typename V>
  void Fields(V& v) {
    // Not "file": scene keys named so are taken as paths relative to the scene file.
    v("filename", filename, Field().Doc("bag file name inside the output folder"));
    v("compression", compression, Field().OneOf({"none", "lz4", "bz2"}).Doc("chunk compression"));
    v("chunk_kib", chunk_kib,
      Field().Range(1, 1 << 20).Doc("chunk size before compression [KiB] (rosbag's 768)"));
    v("imu_topic", imu_topic, Field().Doc("sensor_msgs/Imu topic; \"\" leaves it out"));
    v("pose_topic", pose_topic, Field().Doc("ground truth geometry_msgs/PoseStamped; \"\": none"));
    v("odometry_topic", odometry_topic,
      Field().Doc("ground truth nav_msgs/Odometry (with velocity); \"\": none"));
    v("groundtruth_rate_hz", groundtruth_rate_hz,
      Field().Min(0).Doc("ground-truth messages per second, at IMU samples; 0: every IMU sample"));
    v("features_topic", features_topic,
      Field().Doc("per camera ({i}) sensor_msgs/PointCloud of the observations; \"\": none"));
    v("camera_info_topic", camera_info_topic,
      Field().Doc("per camera ({i}) sensor_msgs/CameraInfo at every frame; \"\": none"));
    v("image_topic", image_topic,
      Field().Doc("per camera ({i}) sensor_msgs/Image of rendered frames; \"\": none"));
    v("world_frame", world_frame, Field().Doc("frame_id of the ground truth (G)"));
    v("imu_frame", imu_frame, Field().Doc("frame_id of the IMU (I)"));
    v("camera_frame", camera_frame, Field().Doc("frame_id of camera {i}"));
  }

  void Validate(const std::string& path, ConfigErrors* errors) const {
    if (filename.empty() || filename.find('/') != std::string::npos) {
      errors->Add(JoinPath(path, "filename"),
                  absl::StrCat("\"", filename, "\" must be a plain file name"));
    }
    std::map<std::string, std::string> seen;  // topic -> key
    const auto check_name = [&](const char* key, const std::string& name, bool per_camera,
                                bool topic) {
      if (topic && name.empty()) return;
      bool ok = !name.empty() && (!topic || name[0] == '/');
      for (char c : absl::StrReplaceAll(name, {{kCameraIndex, "0"}})) {
        ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/');
      }
      if (!ok) {
        errors->Add(JoinPath(path, key),
                    absl::StrCat("\"", name, "\" is no ROS name (letters, digits, _ and /",
                                 topic ? ", starting with /" : "", ")"));
      }
      if (per_camera && name.find(kCameraIndex) == std::string::npos) {
        errors->Add(JoinPath(path, key),
                    absl::StrCat("\"", name, "\" must contain {i} (the camera index)"));
      }
      if (topic && !seen.emplace(name, key).second) {
        errors->Add(JoinPath(path, key),
                    absl::StrCat("\"", name, "\" is also ", seen[name], "'s topic"));
      }
    };
    check_name("imu_topic", imu_topic, false, true);
    check_name("pose_topic", pose_topic, false, true);
    check_name("odometry_topic", odometry_topic, false, true);
    check_name("features_topic", features_topic, true, true);
    check_name("camera_info_topic", camera_info_topic, true, true);
    check_name("image_topic", image_topic, true, true);
    check_name("world_frame", world_frame, false, false);
    check_name("imu_frame", imu_frame, false, false);
    check_name("camera_frame", camera_frame, true, false);
  }
};

std::string ForCamera(const std::string& pattern, size_t camera) {
  return absl::StrReplaceAll(pattern, {{kCameraIndex, absl::StrCat(camera)}});
}

// The ROS distortion model and coefficients of a lens config, or "" when ROS has none.
struct RosDistortion {
  std::string model;
  std::vector<double> d;
};
RosDistortion RosDistortionOf(const nlohmann::json& lens) {
  const std::string type = lens.value("type", std::string());
  std::vector<double> coefficients = lens.value("distortion", std::vector<double>());
  if (type == "pinhole") return {"plumb_bob", {0, 0, 0, 0, 0}};
  if (type == "pinhole_radtan") {
    coefficients.resize(5, 0.0);  // k1 k2 p1 p2 k3
    return {"plumb_bob", coefficients};
  }
  if (type == "equidistant") return {"equidistant", coefficients};
  return {};
}

// ros::Time from the integer-ns clock, exactly; false when ROS cannot represent it.
bool ToRosTime(TimeNs t, ros::Time* out) {
  if (t < 0 || t / kNanosPerSecond > static_cast<TimeNs>(UINT32_MAX)) return false;
  out->sec = static_cast<uint32_t>(t / kNanosPerSecond);
  out->nsec = static_cast<uint32_t>(t % kNanosPerSecond);
  return true;
}

// One topic of the bag: its connection is added with the first message, so a topic that never
// gets one (no rendered images, say) is not in the bag.
struct Topic {
  std::string name;  // "" = not written
  int64_t connection = -1;
  int64_t messages = 0;
  std::string type;
};

// What is written for one camera.
struct CameraTopics {
  std::string frame_id;
  Topic features, camera_info, image;
  std::unique_ptr<CameraModel> lens;
  int width = 0, height = 0;
  sensor_msgs::PointCloud cloud;
  sensor_msgs::CameraInfo info;
  sensor_msgs::Image image_msg;
  // The normalised coordinates of the previous frame's features by id (sorted), for the velocity
  // channels; two reused vectors, so no allocation per observation.
  std::vector<std::pair<uint64_t, Eigen::Vector2d>> previous, current;
  TimeNs previous_t = 0;
  std::string camera_info_note;  // for the summary
};

class RosbagOutput : public OutputSink {
 public:
  using Params = RosbagParams;
  static absl::StatusOr<std::unique_ptr<RosbagOutput>> Create(const Params& params) {
    return std::make_unique<RosbagOutput>(params);
  }
  explicit RosbagOutput(const Params& params)
      : params_(params),
        imu_topic_{params.imu_topic},
        pose_topic_{params.pose_topic},
        odometry_topic_{params.odometry_topic},
        groundtruth_rate_(params.groundtruth_rate_hz) {}

  absl::Status Open(const OutputContext& context) override;
  void OnImu(const ImuSample& sample) override;
  void OnFrame(const CameraFrame& frame) override;
  void OnImage(const CameraImage& image) override;
  absl::Status Close(nlohmann::json* summary) override;

 private:
  absl::Status OpenCameras();
  void WriteFeatures(const CameraFrame& frame, const ros::Time& stamp, CameraTopics* camera);

  // Writes one message, counting it per topic; the first failure is kept for Close and stops
  // further writing.
  template <typename Message>
  void Write(Topic* topic, TimeNs t, const ros::Time& stamp, const Message& message) {
    if (!status_.ok()) return;
    if (topic->connection < 0) {
      topic->connection = writer_->AddConnection<Message>(topic->name);
      topic->type = ros::message_traits::datatype<Message>();
    }
    writer_->Write(static_cast<uint32_t>(topic->connection), stamp.sec, stamp.nsec, message);
    ++topic->messages;
    first_ns_ = first_ns_ < 0 ? t : std::min(first_ns_, t);
    last_ns_ = std::max(last_ns_, t);
  }
  bool Stamp(TimeNs t, ros::Time* stamp) {
    if (ToRosTime(t, stamp)) return true;
    Fail(absl::StrCat("stamp ", t, " ns is outside ros::Time (0 to 2^32 s)"));
    return false;
  }
  // The file by its name (path_ is in the run's staging folder, which the user never sees).
  void Fail(std::string message) {
    if (status_.ok()) {
      status_ =
          absl::InternalError(absl::StrCat("rosbag output ", params_.filename, ": ", message));
    }
  }

  Params params_;
  OutputContext context_;
  std::string path_;
  std::unique_ptr<BagWriter> writer_;
  absl::Status status_;
  sensor_msgs::Imu imu_msg_;
  geometry_msgs::PoseStamped pose_msg_;
  nav_msgs::Odometry odometry_msg_;
  std::vector<CameraTopics> cameras_;
  Topic imu_topic_, pose_topic_, odometry_topic_;
  GroundTruthRate groundtruth_rate_;
  int64_t first_ns_ = -1, last_ns_ = -1;
};

absl::Status RosbagOutput::Open(const OutputContext& context) {
  context_ = context;
  // A stamp outside ros::Time would fail the bag mid-run, after the run's time was spent, so
  // the run's stamps (frames in their cameras' clocks) are checked first.
  const TimeNs first = context.stamps.begin, last = context.stamps.end;
  ros::Time unused;
  if (!ToRosTime(first, &unused) || !ToRosTime(last, &unused)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "the run's stamps span ", FormatDecimalSeconds(first), " to ", FormatDecimalSeconds(last),
        " s (the simulated span, frames shifted by their cameras' time_offset_s), and a bag's "
        "stamps are ros::Time, 0 to 2^32 s: shift the trajectory's times into that range, or "
        "write the other outputs only"));
  }
  groundtruth_rate_.Start(context.simulated.begin);
  path_ = context.dir + "/" + params_.filename;
  VISIM_ASSIGN_OR_RETURN(
      writer_, BagWriter::Create(path_,
                                 params_.compression == "lz4"   ? BagWriter::Compression::kLz4
                                 : params_.compression == "bz2" ? BagWriter::Compression::kBz2
                                                                : BagWriter::Compression::kNone,
                                 static_cast<size_t>(params_.chunk_kib) * 1024));
  if (context.imu != nullptr) {
    const nlohmann::json imu = WriteParams(*context.imu);
    const double gyro = ChainDensities(imu["gyro_noise"]).noise_density;
    const double accel = ChainDensities(imu["accel_noise"]).noise_density;
    imu_msg_.header.frame_id = params_.imu_frame;
    imu_msg_.orientation.x = imu_msg_.orientation.y = imu_msg_.orientation.z = 0.0;
    imu_msg_.orientation.w = 0.0;
    imu_msg_.orientation_covariance.fill(0.0);
    imu_msg_.orientation_covariance[0] = -1.0;
    imu_msg_.angular_velocity_covariance.fill(0.0);
    imu_msg_.linear_acceleration_covariance.fill(0.0);
    for (int i = 0; i < 3; ++i) {
      imu_msg_.angular_velocity_covariance[4 * i] = gyro * gyro * context.imu->rate_hz;
      imu_msg_.linear_acceleration_covariance[4 * i] = accel * accel * context.imu->rate_hz;
    }
  }
  pose_msg_.header.frame_id = params_.world_frame;
  odometry_msg_.header.frame_id = params_.world_frame;
  odometry_msg_.child_frame_id = params_.imu_frame;
  odometry_msg_.pose.covariance.fill(0.0);  // ground truth: exact
  odometry_msg_.twist.covariance.fill(0.0);
  return OpenCameras();
}

absl::Status RosbagOutput::OpenCameras() {
  if (context_.cameras == nullptr) return absl::OkStatus();
  // Checked here, before the run, for the offset alone (the map's ids are known only as it is
  // built): every id would be past what a float32 channel holds exactly.
  if (!params_.features_topic.empty() && context_.cameras->id_offset >= kMaxExactChannelId) {
    return absl::InvalidArgumentError(
        absl::StrCat("cameras.id_offset: ", context_.cameras->id_offset,
                     " leaves no feature id below 2^24 = ", kMaxExactChannelId,
                     ", the largest a rosbag's float32 id channel holds exactly: lower it, "
                     "or leave the features out of the bag (features_topic: \"\")"));
  }
  const std::vector<CameraParams>& cameras = context_.cameras->cameras;
  cameras_.resize(cameras.size());
  for (size_t i = 0; i < cameras.size(); ++i) {
    CameraTopics& c = cameras_[i];
    const nlohmann::json& lens = context_.calibration_true["cameras"][i]["model"];
    c.frame_id = ForCamera(params_.camera_frame, i);
    c.features.name = ForCamera(params_.features_topic, i);
    c.image.name = ForCamera(params_.image_topic, i);
    c.width = lens.value("width", 0);
    c.height = lens.value("height", 0);
    VISIM_ASSIGN_OR_RETURN(c.lens, cameras[i].model.Create());
    const RosDistortion distortion = RosDistortionOf(lens);
    if (params_.camera_info_topic.empty()) {
      c.camera_info_note = "not asked for";
    } else if (distortion.model.empty()) {
      c.camera_info_note =
          absl::StrCat("not written: ROS has no distortion model for ", lens.value("type", ""));
    } else {
      c.camera_info.name = ForCamera(params_.camera_info_topic, i);
      c.camera_info_note = distortion.model;
      sensor_msgs::CameraInfo& info = c.info;
      info.header.frame_id = c.frame_id;
      info.width = static_cast<uint32_t>(c.width);
      info.height = static_cast<uint32_t>(c.height);
      info.distortion_model = distortion.model;
      info.D = distortion.d;
      const double fx = lens.value("fx", 0.0), fy = lens.value("fy", 0.0);
      const double cx = lens.value("cx", 0.0), cy = lens.value("cy", 0.0);
      info.K = {fx, 0, cx, 0, fy, cy, 0, 0, 1};
      info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
      info.P = {fx, 0, cx, 0, 0, fy, cy, 0, 0, 0, 1, 0};
    }
    c.cloud.header.frame_id = c.frame_id;
    c.cloud.channels.resize(7);
    const char* names[7] = {"id_of_point",         "u_of_point",          "v_of_point",
                            "velocity_x_of_point", "velocity_y_of_point", "u_true_of_point",
                            "v_true_of_point"};
    for (int k = 0; k < 7; ++k) c.cloud.channels[k].name = names[k];
    c.image_msg.header.frame_id = c.frame_id;
    c.image_msg.is_bigendian = 0;
  }
  return absl::OkStatus();
}

void RosbagOutput::OnImu(const ImuSample& s) {
  ros::Time stamp;
  if (!Stamp(s.t, &stamp)) return;
  if (!params_.imu_topic.empty()) {
    imu_msg_.header.stamp = stamp;
    ++imu_msg_.header.seq;
    imu_msg_.angular_velocity.x = s.wm.x();
    imu_msg_.angular_velocity.y = s.wm.y();
    imu_msg_.angular_velocity.z = s.wm.z();
    imu_msg_.linear_acceleration.x = s.am.x();
    imu_msg_.linear_acceleration.y = s.am.y();
    imu_msg_.linear_acceleration.z = s.am.z();
    Write(&imu_topic_, s.t, stamp, imu_msg_);
  }
  if (params_.pose_topic.empty() && params_.odometry_topic.empty()) return;
  if (!groundtruth_rate_.Take(s.t)) return;
  Eigen::Quaterniond q(s.R_GI);
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // the EuRoC folder's sign
  geometry_msgs::Pose pose;
  pose.position.x = s.p_GI.x();
  pose.position.y = s.p_GI.y();
  pose.position.z = s.p_GI.z();
  pose.orientation.x = q.x();
  pose.orientation.y = q.y();
  pose.orientation.z = q.z();
  pose.orientation.w = q.w();
  if (!params_.pose_topic.empty()) {
    pose_msg_.header.stamp = stamp;
    ++pose_msg_.header.seq;
    pose_msg_.pose = pose;
    Write(&pose_topic_, s.t, stamp, pose_msg_);
  }
  if (!params_.odometry_topic.empty()) {
    odometry_msg_.header.stamp = stamp;
    ++odometry_msg_.header.seq;
    odometry_msg_.pose.pose = pose;
    // ROS puts the twist in the child frame (the IMU): v_I = R_GI^T v_G.
    const Eigen::Vector3d v_I = s.R_GI.transpose() * s.v_G;
    odometry_msg_.twist.twist.linear.x = v_I.x();
    odometry_msg_.twist.twist.linear.y = v_I.y();
    odometry_msg_.twist.twist.linear.z = v_I.z();
    odometry_msg_.twist.twist.angular.x = s.w_true.x();
    odometry_msg_.twist.twist.angular.y = s.w_true.y();
    odometry_msg_.twist.twist.angular.z = s.w_true.z();
    Write(&odometry_topic_, s.t, stamp, odometry_msg_);
  }
}

void RosbagOutput::OnFrame(const CameraFrame& frame) {
  CameraTopics& camera = cameras_[frame.camera_id];
  ros::Time stamp;
  if (!Stamp(frame.t_cam, &stamp)) return;
  if (!camera.camera_info.name.empty()) {
    camera.info.header.stamp = stamp;
    ++camera.info.header.seq;
    Write(&camera.camera_info, frame.t_cam, stamp, camera.info);
  }
  if (!camera.features.name.empty()) WriteFeatures(frame, stamp, &camera);
}

void RosbagOutput::WriteFeatures(const CameraFrame& frame, const ros::Time& stamp,
                                 CameraTopics* camera) {
  const std::vector<CameraObservation>& observations = *frame.observations;
  sensor_msgs::PointCloud& cloud = camera->cloud;
  cloud.header.stamp = stamp;
  ++cloud.header.seq;
  cloud.points.resize(observations.size());
  for (auto& channel : cloud.channels) channel.values.resize(observations.size());
  const double dt = static_cast<double>(frame.t_cam - camera->previous_t) * 1e-9;
  camera->current.clear();
  for (size_t k = 0; k < observations.size(); ++k) {
    const CameraObservation& o = observations[k];
    if (o.feature_id >= kMaxExactChannelId) {
      Fail(absl::StrCat(
          "feature id ", o.feature_id,
          " is not exact in a float32 channel (ids must stay below 2^24 = ", kMaxExactChannelId,
          "): lower cameras.id_offset, use fewer map points, or leave the features "
          "out of the bag (features_topic: \"\")"));
      return;
    }
    Eigen::Vector3d bearing;
    Eigen::Vector3d point = Eigen::Vector3d::Constant(std::nan(""));
    if (camera->lens->Unproject(o.uv_noisy, &bearing)) {
      point = bearing.z() > 0 ? Eigen::Vector3d(bearing / bearing.z()) : bearing.normalized();
    }
    Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
    const auto it = std::lower_bound(
        camera->previous.begin(), camera->previous.end(), o.feature_id,
        [](const std::pair<uint64_t, Eigen::Vector2d>& e, uint64_t id) { return e.first < id; });
    if (it != camera->previous.end() && it->first == o.feature_id && dt > 0 && point.z() > 0) {
      velocity = (point.head<2>() - it->second) / dt;
    }
    if (point.z() > 0) camera->current.emplace_back(o.feature_id, point.head<2>());
    cloud.points[k].x = static_cast<float>(point.x());
    cloud.points[k].y = static_cast<float>(point.y());
    cloud.points[k].z = static_cast<float>(point.z());
    const double values[7] = {static_cast<double>(o.feature_id),
                              o.uv_noisy.x(),
                              o.uv_noisy.y(),
                              velocity.x(),
                              velocity.y(),
                              o.uv_true.x(),
                              o.uv_true.y()};
    for (int c = 0; c < 7; ++c) cloud.channels[c].values[k] = static_cast<float>(values[c]);
  }
  std::sort(camera->current.begin(), camera->current.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  camera->previous.swap(camera->current);
  camera->previous_t = frame.t_cam;
  Write(&camera->features, frame.t_cam, stamp, cloud);
}

void RosbagOutput::OnImage(const CameraImage& image) {
  if (image.camera_id < 0 || static_cast<size_t>(image.camera_id) >= cameras_.size()) {
    Fail(absl::StrCat("image of camera ", image.camera_id, ", which the rig lacks"));
    return;
  }
  CameraTopics& camera = cameras_[image.camera_id];
  if (camera.image.name.empty()) return;
  if ((image.bits != 8 && image.bits != 16) || image.width != camera.width ||
      image.height != camera.height) {
    Fail(absl::StrCat("camera ", image.camera_id, " image is ", image.width, "x", image.height,
                      " at ", image.bits, " bits; the lens is ", camera.width, "x", camera.height,
                      " (8 or 16 bits)"));
    return;
  }
  ros::Time stamp;
  if (!Stamp(image.t_cam, &stamp)) return;
  sensor_msgs::Image& msg = camera.image_msg;
  msg.header.stamp = stamp;
  ++msg.header.seq;
  msg.width = static_cast<uint32_t>(image.width);
  msg.height = static_cast<uint32_t>(image.height);
  msg.encoding = image.bits == 8 ? "mono8" : "mono16";
  // Rows packed; mono16 little-endian (is_bigendian = 0), this machine's order.
  msg.step = static_cast<uint32_t>(image.width * (image.bits / 8));
  msg.data.resize(static_cast<size_t>(msg.step) * msg.height);
  const auto* src = static_cast<const uint8_t*>(image.pixels);
  for (int row = 0; row < image.height; ++row) {
    std::memcpy(msg.data.data() + row * msg.step, src + row * image.stride_bytes, msg.step);
  }
  Write(&camera.image, image.t_cam, stamp, msg);
}

absl::Status RosbagOutput::Close(nlohmann::json* summary) {
  if (writer_ == nullptr) return absl::FailedPreconditionError("rosbag: Close without Open");
  const absl::Status written = writer_->Close();  // the last chunk and the index
  VISIM_RETURN_IF_ERROR(status_);
  VISIM_RETURN_IF_ERROR(written);
  nlohmann::json& me = (*summary)["rosbag"];
  me["file"] = params_.filename;
  me["compression"] = params_.compression;
  int64_t messages = 0;
  nlohmann::json topics = nlohmann::json::object();
  std::vector<const Topic*> all = {&imu_topic_, &pose_topic_, &odometry_topic_};
  for (const CameraTopics& c : cameras_) {
    for (const Topic* t : {&c.features, &c.camera_info, &c.image}) all.push_back(t);
  }
  for (const Topic* t : all) {
    if (t->messages == 0) continue;
    topics[t->name] = {{"type", t->type}, {"messages", t->messages}};
    messages += t->messages;
  }
  me["topics"] = topics;
  me["messages"] = messages;
  me["start_ns"] = first_ns_;
  me["end_ns"] = last_ns_;
  me["duration_ns"] = messages > 0 ? last_ns_ - first_ns_ : 0;
  nlohmann::json info = nlohmann::json::array();
  for (const CameraTopics& c : cameras_) info.push_back(c.camera_info_note);
  me["camera_info"] = info;
  return absl::OkStatus();
}

}  // namespace
}  // namespace visim

VISIM_REGISTER_PLUGIN(visim::OutputSink, visim::RosbagOutput, "rosbag",
                      "ROS 1 bag: sensor_msgs/Imu, ground truth pose + odometry, feature "
                      "PointCloud, CameraInfo, rendered Images; chunked, lz4/bz2");
