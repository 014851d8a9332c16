#ifndef VISIM_RIG_CAMERA_RIG_H_
#define VISIM_RIG_CAMERA_RIG_H_

// A rig of cameras on the IMU and the observations they make of a point map.
//
// Conventions:
// - Extrinsics T_IC: the camera frame C in the IMU frame I (p_I = T_IC p_C), Kalibr's T_imu_cam.
// - Time offset (OpenVINS's calib_camimu_dt): t_imu = t_cam + time_offset_s. A frame stamped
//   t_cam on the camera clock was exposed at IMU-clock time t_cam + time_offset_s, so its
//   observations come from the true pose at that time. FrameStamps() puts frames on a grid of the
//   IMU clock (as OpenVINS's simulator does) and stamps them t_imu - time_offset_s.
// - Feature ids: with use_stereo, a map point keeps its map id in every camera (OpenVINS
//   use_stereo); without, camera i reports id + i * (map.max_id() + 1) (OpenVINS adds
//   i * map size; equal for the generated maps, whose ids are 0..N-1), so ids never collide.
//   `id_offset` is added to every id on top (the map's own ids stay as they are).
// - Pixel noise: Gaussian, sigma pixel_noise_sigma per axis, from the camera's own stream
//   RandomStream(seed, "<camera name>/pixel_noise"): independent between cameras (OpenVINS gives
//   every camera the same sequence) and unchanged when another camera is added.
// - At most num_pts observations per frame. When more points are visible, `spread` (default)
//   divides the image into grid_cols x grid_rows buckets and takes points round-robin over the
//   buckets, so every part of the image gets its share; inside a bucket, points this camera
//   observed in its previous frame come first (tracks continue rather than being replaced), the
//   rest in the map query's order (grid cell order, then map insertion order). `openvins` keeps
//   the visible points with the lowest ids, no spreading (OpenVINS keeps the first ones of its
//   hash map's iteration order, which is not reproducible across standard libraries).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "camera/camera_model.h"
#include "features/feature_map.h"
#include "features/feature_map_generator.h"
#include "features/line_of_sight.h"
#include "features/visibility.h"
#include "noise/random_stream.h"
#include "plugins/config_errors.h"
#include "plugins/params.h"
#include "plugins/registry.h"
#include "rig/frame_lookahead.h"
#include "trajectory/time.h"
#include "trajectory/trajectory.h"

namespace visim {

// Upper bounds of the rig's sizes: far beyond any real sensor, low enough that a typo (1e9)
// is an error instead of an allocation that exhausts memory.
inline constexpr double kMaxCameraRateHz = 1e4;
inline constexpr double kMaxObservationsPerFrame = 1e5;
inline constexpr double kMaxGridCells = 1000;  // buckets per image side
// Pixel noise stops being a measurement long before: more than the widest image. (1e308 drew
// pixels of -3e307, and could overflow to inf.)
inline constexpr double kMaxPixelNoiseSigma = 1000;

struct CameraParams {
  std::string name;  // default "cam<index>"
  PluginSpec<CameraModel> model = DefaultModel();
  Eigen::Matrix4d T_IC = DefaultExtrinsics();
  std::optional<double> rate_hz;  // default: the scene's camera rate
  double time_offset_s = 0.0;
  double pixel_noise_sigma = 1.0;

  template <typename V>
  void Fields(V& v) {
    v("name", name, Field().Doc("camera name (default cam<index>); names its noise stream"));
    v("model", model, Field().Doc("lens model plugin (camera_model category)"));
    v("T_IC", T_IC, Field().Doc("camera in IMU, 4x4 rows (Kalibr T_imu_cam)"));
    v("rate_hz", rate_hz,
      Field().Positive().Max(kMaxCameraRateHz).Doc("frame rate [Hz]; default: the scene's"));
    v("time_offset_s", time_offset_s,
      Field()
          .Range(-kMaxSeconds, kMaxSeconds)
          .Doc("OpenVINS calib_camimu_dt: t_imu = t_cam + time_offset_s [s]"));
    v("pixel_noise_sigma", pixel_noise_sigma,
      Field().NonNegative().Max(kMaxPixelNoiseSigma).Doc("pixel noise [px]"));
  }
  void Validate(const std::string& path, ConfigErrors* errors) const;
  // The camera's name: `name`, or "cam<index>" (its index in the rig) when that is empty.
  std::string NameAt(size_t index) const {
    return name.empty() ? absl::StrCat("cam", index) : name;
  }

  // pinhole_radtan with its defaults (OpenVINS rpng_sim cam0), when that model is linked.
  static PluginSpec<CameraModel> DefaultModel();
  // EuRoC / rpng_sim cam0's T_imu_cam.
  static Eigen::Matrix4d DefaultExtrinsics();
};

struct CameraRigParams {
  std::vector<CameraParams> cameras = {CameraParams()};
  bool use_stereo = true;
  int num_pts = 250;
  double min_depth = 0.1;
  double max_depth = 7.0;
  std::string selection = "spread";
  int grid_cols = 8;
  int grid_rows = 6;
  uint64_t id_offset = 0;

  template <typename V>
  void Fields(V& v) {
    v("cameras", cameras, Field().MinSize(1));
    v("use_stereo", use_stereo, Field().Doc("one id per map point across cameras"));
    v("num_pts", num_pts,
      Field().Range(1, kMaxObservationsPerFrame).Doc("most observations per camera frame"));
    v("min_depth", min_depth, Field().Positive().Doc("nearest visible depth Z [m]"));
    v("max_depth", max_depth, Field().Positive().Doc("farthest visible depth Z [m]"));
    v("selection", selection,
      Field().OneOf({"spread", "openvins"}).Doc("which points when too many"));
    v("grid_cols", grid_cols, Field().Range(1, kMaxGridCells).Doc("spread: buckets across"));
    v("grid_rows", grid_rows, Field().Range(1, kMaxGridCells).Doc("spread: buckets down"));
    v("id_offset", id_offset,
      Field().Doc("added to every feature id written (OpenVINS reserves ids up to 4 x num_aruco "
                  "for ArUco tags); the ids must stay at most 2^63 - 1"));
  }
  void Validate(const std::string& path, ConfigErrors* errors) const;
  // InvalidArgument, naming `<path>.id_offset` and the largest it may be, if an id the cameras
  // would report for `map` (see the id convention above) is above kMaxFeatureId. The map's ids
  // are known only once it is built: call this then, before anything is written.
  absl::Status CheckFeatureIds(const FeatureMap& map, const std::string& path) const;
  // The map index of the point an observation's `feature_id` names (the id convention above
  // undone: id_offset, and without use_stereo the camera's shift), or -1 if the map lacks it.
  int64_t PointIndex(const FeatureMap& map, uint64_t feature_id) const;
};

// One point seen in one frame. What the frame (CameraFrame: camera, stamps) and the map (the
// point's position, at CameraRigParams::PointIndex(map, feature_id)) hold is not repeated here:
// the observations are copied to the output thread and read there, and at 40 bytes instead of 80
// a run that writes them costs about 4 % less CPU.
struct CameraObservation {
  uint64_t feature_id = 0;   // see the id convention above
  Eigen::Vector2d uv_noisy;  // the measurement
  Eigen::Vector2d uv_true;   // ground truth pixel
};

// One camera of a built rig: its lens, where it sits on the IMU, its rate, clock offset and noise.
class RigCamera {
 public:
  const std::string& name() const { return name_; }
  const CameraModel& model() const { return *model_; }
  const Eigen::Matrix3d& R_IC() const { return R_IC_; }
  const Eigen::Vector3d& p_IC() const { return p_IC_; }
  double rate_hz() const { return rate_hz_; }
  TimeNs time_offset_ns() const { return time_offset_ns_; }
  double pixel_noise_sigma() const { return pixel_noise_sigma_; }

 private:
  friend class CameraRig;
  std::string name_;
  std::unique_ptr<CameraModel> model_;
  Eigen::Matrix3d R_IC_;
  Eigen::Vector3d p_IC_;
  double rate_hz_ = 0;
  TimeNs time_offset_ns_ = 0;
  double pixel_noise_sigma_ = 0;
};

class CameraRig {
 public:
  // `default_rate_hz` is the scene's camera rate (cameras without rate_hz); `seed` the scene's
  // measurement seed.
  static absl::StatusOr<std::unique_ptr<CameraRig>> Create(const CameraRigParams& params,
                                                           double default_rate_hz, uint64_t seed);

  int num_cameras() const { return static_cast<int>(cameras_.size()); }
  const RigCamera& camera(int i) const { return *cameras_[i].camera; }
  const CameraRigParams& params() const { return params_; }

  // The cameras as map generators see them.
  std::vector<MapGenerationCamera> MapCameras() const;

  // IMU-clock time of the frame stamped t_cam: t_cam + time_offset.
  TimeNs ImuTime(int cam, TimeNs t_cam) const {
    return t_cam + cameras_[cam].camera->time_offset_ns();
  }
  // Stamps of camera `cam`'s frames whose IMU time lies in [imu_begin, imu_end]: IMU times
  // imu_begin + round(k * 1e9 / rate) ns (integer arithmetic, no accumulated sum).
  std::vector<TimeNs> FrameStamps(int cam, TimeNs imu_begin, TimeNs imu_end) const;

  // The observations of the frame stamped `t_cam` by camera `cam`, with the IMU at (R_GI, p_GI)
  // (the true pose at ImuTime(cam, t_cam)). Replaces the contents of `out`, reusing its storage.
  // Frames of one camera must be given in time order: noise draws and track continuity follow it.
  void ObserveAtPose(int cam, TimeNs t_cam, const Eigen::Matrix3d& R_GI,
                     const Eigen::Vector3d& p_GI, const FeatureMap& map,
                     std::vector<CameraObservation>* out);
  // The same, taking the pose from `trajectory` at ImuTime(cam, t_cam); false (and `out` empty)
  // when that time is outside the trajectory.
  bool Observe(int cam, TimeNs t_cam, const Trajectory& trajectory, const FeatureMap& map,
               std::vector<CameraObservation>* out);

  // From now on, points hidden from a camera behind the world's surfaces are not observed
  // (null: no occlusion, the default). Call before StartLookahead; `line_of_sight` must outlive
  // the rig.
  void SetLineOfSight(const LineOfSight* line_of_sight);
  // Camera `cam` has a rolling shutter (its rendered images': render.effects.line_delay_s): row v
  // of a frame is exposed at ImuTime + (v - stamp_row) * line_delay_s. Observe() then selects
  // among the points as that camera's rows see them: each where it lands, at the time of its row,
  // so that the features are where the images show them. The candidates are the points visible
  // from the poses of the stamp, the first row and the last row (a point the stamp's pose does not
  // see, but a row's does, is found); one that lands on no row inside the image and the depth
  // limits is not one, and one that the world hides from the camera centre of its row's time
  // (SetLineOfSight) is dropped after the selection. A line delay of 0 (the default) is a global
  // shutter.
  void SetRowTiming(int cam, double line_delay_s, double stamp_row);

  // Computes the visibility of camera `cam`'s frames stamped `stamps` (camera clock, in the order
  // Observe() will be called for them) on a second thread, ahead of those calls
  // (frame_lookahead.h). Observe() of these frames with this trajectory and map then only selects
  // and draws noise; any other call works as without. Outputs are identical either way. The
  // trajectory and map must outlive the rig (or the next StartLookahead / StopLookahead) and stay
  // unchanged.
  void StartLookahead(int cam, std::vector<TimeNs> stamps, const Trajectory& trajectory,
                      const FeatureMap& map);
  void StopLookahead(int cam);
  // CPU seconds used by the lookahead workers so far, of running and stopped ones.
  double LookaheadCpuSeconds() const;

  // Work of camera `cam`'s last frame computed on this thread (not by a lookahead): map points
  // tested after cell culling, and points visible.
  size_t last_candidates(int cam) const { return cameras_[cam].query->last_candidates(); }
  size_t last_visible(int cam) const { return cameras_[cam].last_visible; }
  size_t last_scanned(int cam) const { return cameras_[cam].query->last_scanned(); }

 private:
  struct CameraState {
    std::unique_ptr<RigCamera> camera;
    std::unique_ptr<VisibilityQuery> query;
    RandomStream noise;
    // The map points this camera observed in its last frame: one bit per map point (a map of
    // millions of points costs an eighth of a byte each, not a frame number's four bytes), and
    // their indices, to clear those bits at the next frame.
    std::vector<uint64_t> observed_last_frame;
    std::vector<uint32_t> observed_last_frame_indices;
    size_t last_visible = 0;
    double line_delay_s = 0.0;  // SetRowTiming
    double stamp_row = 0.0;
    // ReportAtRowTimes' scratch: the candidates (from the stamp's, the first and the last row's
    // poses, then where they land), each one's camera centre at its row's time, the selected
    // points and their centres, and whether the world leaves the segment between them clear.
    std::vector<VisiblePoint> row_candidates;
    std::vector<Eigen::Vector3d> candidate_centres;
    std::vector<Eigen::Vector3d> row_centres;
    std::vector<Eigen::Vector3d> row_points;
    std::vector<uint8_t> row_clear;
    // Selection scratch, reused: the visible points sorted by slot (the lowest-id rule sorts by
    // id), each point's slot, the first position of each slot in `order`, the next free position
    // of each slot while sorting, then the next point of each bucket while taking, and the buckets
    // with points left.
    std::vector<uint32_t> order;
    std::vector<uint32_t> slot;
    std::vector<uint32_t> slot_start;
    std::vector<uint32_t> slot_next;
    std::vector<uint32_t> bucket_cursor;
    std::vector<uint32_t> active_buckets;
    // Last, so that it stops (and its thread lets go of the camera) before the rest is destroyed.
    std::unique_ptr<FrameLookahead> lookahead;
  };

  // Report() of a rolling-shutter frame (SetRowTiming): `at_stamp` (the points visible from the
  // stamp's pose) and the points visible from the first and the last row's poses, each moved to
  // the row it lands on, selected there, and the selected ones the world hides at their row's
  // time dropped.
  void ReportAtRowTimes(int cam, TimeNs t_cam, absl::Span<const VisiblePoint> at_stamp,
                        const Trajectory& trajectory, const FeatureMap& map,
                        std::vector<CameraObservation>* out);
  // The IMU time at which row `row` (a pixel's v, not only whole rows) of a frame at IMU time
  // `t_imu` is exposed (SetRowTiming), to the nanosecond.
  static TimeNs RowTime(const CameraState& state, TimeNs t_imu, double row);
  // Where the rows of camera `cam`'s frame at IMU time `t_imu` see p_G: the fixed point of "row
  // v's pose projects it to v", iterated from *uv. False if an iterate leaves the trajectory, the
  // depth limits or the image; else *uv is the pixel and *k the pose it was projected from.
  bool LandOnRow(const CameraState& state, TimeNs t_imu, const Trajectory& trajectory,
                 const Eigen::Vector3d& p_G, Eigen::Vector2d* uv, Kinematics* k) const;

  // CameraRigParams::selection, decided once at Create.
  enum class SelectionRule { kSpread, kLowestId };

  double stopped_lookahead_cpu_s_ = 0.0;
  const LineOfSight* line_of_sight_ = nullptr;  // SetLineOfSight

  explicit CameraRig(const CameraRigParams& params)
      : params_(params),
        selection_(params.selection == "openvins" ? SelectionRule::kLowestId
                                                  : SelectionRule::kSpread) {}
  // The observations of a frame from its visible points: selection, noise, records.
  void Report(int cam, TimeNs t_cam, absl::Span<const VisiblePoint> visible, const FeatureMap& map,
              std::vector<CameraObservation>* out);
  // Indices into `visible` of the points to report, in report order: all when they are at most
  // num_pts, else by the scene's selection rule.
  void Select(CameraState& state, absl::Span<const VisiblePoint> visible, const FeatureMap& map,
              std::vector<uint32_t>* chosen);
  // OpenVINS's rule: the num_pts lowest map ids.
  void SelectLowestIds(CameraState& state, absl::Span<const VisiblePoint> visible,
                       const FeatureMap& map, std::vector<uint32_t>* chosen) const;
  // Spread over a grid of image buckets, points tracked from the last frame first in each bucket.
  void SelectSpread(CameraState& state, absl::Span<const VisiblePoint> visible,
                    std::vector<uint32_t>* chosen) const;

  CameraRigParams params_;
  SelectionRule selection_;
  std::vector<CameraState> cameras_;
  std::vector<uint32_t> chosen_;
};

}  // namespace visim

#endif  // VISIM_RIG_CAMERA_RIG_H_
