#include "sim/simulator.h"

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <optional>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "base/status_macros.h"
#include "base/stopwatch.h"
#include "noise/seed_set.h"
#include "sim/start_rule.h"

namespace visim {
namespace {

constexpr size_t kImuChunk = 256;
constexpr TimeNs kDefaultStartRuleStep = 100000000;  // 0.1 s, OpenVINS's camera period
constexpr int64_t kFirstFrame = 1;  // on the frame clock: OpenVINS's first frame is one period in

}  // namespace

Simulator::Simulator(const SceneParams& scene, const SimulatorOptions& options)
    : scene_(scene), options_(options) {}

Simulator::~Simulator() {
  // The lookahead threads read the map and the trajectory: stop them before those go.
  if (rig_ != nullptr) {
    for (int cam = 0; cam < rig_->num_cameras(); ++cam) rig_->StopLookahead(cam);
  }
}

absl::StatusOr<TimeRange> SimulatedSpan(const SceneParams& scene, const Trajectory& trajectory) {
  const std::string what = absl::StrCat("trajectory (\"", scene.trajectory.type(), "\")");
  VISIM_RETURN_IF_ERROR(CheckTrajectoryRange(trajectory, what));
  // OpenVINS steps the start rule at the camera period.
  TimeNs start_step = kDefaultStartRuleStep;
  if (scene.cameras.has_value()) {
    const auto& first = scene.cameras->cameras.front();
    start_step = SecondsToNanos(1.0 / first.rate_hz.value_or(scene.camera_rate_hz));
  }
  if (scene.start_rule_step_s.has_value()) start_step = SecondsToNanos(*scene.start_rule_step_s);
  TimeRange span;
  VISIM_ASSIGN_OR_RETURN(span.begin, FindStartTime(trajectory, scene.start_distance_m, start_step));
  span.end = trajectory.valid_range().end;
  if (scene.duration_s.has_value()) {
    span.end = std::min(span.end, AddSaturating(span.begin, SecondsToNanos(*scene.duration_s)));
  }
  VISIM_RETURN_IF_ERROR(CheckTrajectoryKinematics(trajectory, span, what));
  return span;
}

absl::StatusOr<RunEstimate> RunEstimator::Estimate(const SceneParams& scene) {
  std::unique_ptr<Trajectory>& trajectory = trajectories_[scene.trajectory.config.dump()];
  if (trajectory == nullptr) {
    VISIM_ASSIGN_OR_RETURN(trajectory, scene.trajectory.Create("trajectory"));
  }
  VISIM_ASSIGN_OR_RETURN(const TimeRange span, SimulatedSpan(scene, *trajectory));
  return EstimateRun(scene, span.begin, span.end);
}

absl::StatusOr<std::unique_ptr<Simulator>> Simulator::Create(const SceneParams& scene,
                                                             const SimulatorOptions& options) {
  std::unique_ptr<Simulator> sim(new Simulator(scene, options));
  VISIM_RETURN_IF_ERROR(sim->Build());
  return sim;
}

absl::Status Simulator::Build() {
  Stopwatch build_clock;
  VISIM_ASSIGN_OR_RETURN(trajectory_, scene_.trajectory.Create("trajectory"));
  time_trajectory_ = build_clock.Elapsed();
  VISIM_ASSIGN_OR_RETURN(const TimeRange span, SimulatedSpan(scene_, *trajectory_));
  start_time_ = span.begin;
  end_time_ = span.end;
  context_.trajectory = trajectory_.get();
  context_.simulated = {start_time_, end_time_};
  context_.stamps = context_.simulated;  // widened by the cameras' frames once they are built
  VISIM_RETURN_IF_ERROR(
      CheckRunBudget(EstimateRun(scene_, start_time_, end_time_), options_.budget));
  const Stopwatch guard_clock;
  // OpenVINS's first sample is one IMU period after the start.
  std::optional<ImuSampling> imu_sampling;
  if (scene_.imu.has_value()) {
    imu_sampling =
        ImuSampling{scene_.imu->rate_hz, start_time_ + SecondsToNanos(1.0 / scene_.imu->rate_hz)};
  }
  VISIM_ASSIGN_OR_RETURN(DynamicsGuard guard,
                         DynamicsGuard::Create(scene_.dynamics, scene_.imu, *trajectory_,
                                               {start_time_, end_time_}, imu_sampling));
  dynamics_.emplace(std::move(guard));
  time_trajectory_ += guard_clock.Elapsed();

  nlohmann::json calibration = nlohmann::json::object();
  if (scene_.imu.has_value()) {
    const ImuParams& params = *scene_.imu;
    VISIM_ASSIGN_OR_RETURN(
        imu_, Imu::Create(params, MakeStream(scene_.seeds, SeedKind::kMeasurements, "imu0"),
                          imu_sampling->first_sample_time));
    imu_->set_kinematics_observer(dynamics_->sampler());
    imu_buffer_.resize(kImuChunk);
    bias_history_.resize(kBiasHistory);
    imu_done_ = false;
    context_.imu = &*scene_.imu;
    calibration["imu"] = WriteParams(params);
  }
  if (scene_.world.has_value()) {
    const Stopwatch world_clock;
    VISIM_ASSIGN_OR_RETURN(world_, scene_.world->Create("world"));
    time_world_ = world_clock.Elapsed();
  }
  if (scene_.cameras.has_value()) {
    VISIM_RETURN_IF_ERROR(BuildCameras());
    if (scene_.render.has_value()) {
      VISIM_RETURN_IF_ERROR(BuildRenderer());
      // The features are then those the images show: none hidden behind a surface, each where
      // the row that shows it was exposed.
      rig_->SetLineOfSight(renderer_->line_of_sight());
      for (int cam = 0; cam < rig_->num_cameras(); ++cam) {
        const ImageRenderer::RowTiming timing = renderer_->row_timing(cam);
        rig_->SetRowTiming(cam, timing.line_delay_s, timing.stamp_row);
      }
    }
    StartCameraLookahead();
    nlohmann::json cameras = nlohmann::json::array();
    for (int cam = 0; cam < rig_->num_cameras(); ++cam) {
      nlohmann::json camera = WriteParams(scene_.cameras->cameras[cam]);
      camera["name"] = rig_->camera(cam).name();
      camera["rate_hz"] = rig_->camera(cam).rate_hz();  // the effective rate
      cameras.push_back(std::move(camera));
    }
    calibration["cameras"] = cameras;
    calibration["use_stereo"] = scene_.cameras->use_stereo;
  }
  context_.calibration_true = calibration;
  context_.calibration_perturbed = calibration;
  RandomStream perturb_stream = MakeStream(scene_.seeds, SeedKind::kPerturb, "calibration");
  VISIM_RETURN_IF_ERROR(
      PerturbCalibration(scene_.perturbation, &perturb_stream, &context_.calibration_perturbed));
  return absl::OkStatus();
}

absl::Status Simulator::BuildCameras() {
  const CameraRigParams& params = *scene_.cameras;
  VISIM_ASSIGN_OR_RETURN(rig_, CameraRig::Create(params, scene_.camera_rate_hz,
                                                 scene_.seeds.Seed(SeedKind::kMeasurements)));
  // The map is drawn from the state-init seed, as OpenVINS draws its map points.
  const Stopwatch map_clock;
  PluginSpec<FeatureMapGenerator> generator_spec = scene_.feature_map.value_or(
      PluginSpec<FeatureMapGenerator>(nlohmann::json{{"type", "random_rays"}}));
  VISIM_ASSIGN_OR_RETURN(std::unique_ptr<FeatureMapGenerator> generator,
                         generator_spec.Create("feature_map"));
  MapGenerationContext map_context;
  map_context.trajectory = trajectory_.get();
  map_context.cameras = rig_->MapCameras();
  map_context.seed = scene_.seeds.Seed(SeedKind::kStateInit);
  map_context.world = world_.get();
  // The cameras observe the frames stamped in [start, end] on the IMU clock, shifted by their
  // time offsets; a generator may leave out what that span cannot see.
  TimeNs max_offset = 0;
  for (int cam = 0; cam < rig_->num_cameras(); ++cam) {
    max_offset = std::max(max_offset, std::abs(rig_->camera(cam).time_offset_ns()));
  }
  map_context.simulated = {start_time_ - max_offset, end_time_ + max_offset};
  VISIM_ASSIGN_OR_RETURN(FeatureMap map, generator->Generate(map_context));
  VISIM_RETURN_IF_ERROR(params.CheckFeatureIds(map, "cameras"));
  map_ = std::make_unique<FeatureMap>(std::move(map));
  time_map_ = map_clock.Elapsed();
  context_.cameras = &*scene_.cameras;
  context_.map = map_.get();

  for (int cam = 0; cam < rig_->num_cameras(); ++cam) {
    const RigCamera& camera = rig_->camera(cam);
    frame_clocks_.emplace_back(start_time_, camera.rate_hz());
    const SampleClock& clock = frame_clocks_.back();
    const int64_t last = clock.FirstAfter(end_time_) - 1;
    if (last >= kFirstFrame) {
      context_.stamps.begin =
          std::min(context_.stamps.begin, clock.At(kFirstFrame) - camera.time_offset_ns());
      context_.stamps.end = std::max(context_.stamps.end, clock.At(last) - camera.time_offset_ns());
    }
  }
  next_frame_.assign(rig_->num_cameras(), kFirstFrame);
  cameras_done_.assign(rig_->num_cameras(), false);
  observations_per_camera_.assign(rig_->num_cameras(), 0);
  observations_.reserve(static_cast<size_t>(params.num_pts));
  return absl::OkStatus();
}

void Simulator::StartCameraLookahead() {
  if (!options_.camera_lookahead) return;
  // The stamps EmitFrame() will ask for, in its order.
  for (int cam = 0; cam < rig_->num_cameras(); ++cam) {
    std::vector<TimeNs> stamps;
    for (int64_t k = next_frame_[cam]; frame_clocks_[cam].At(k) <= end_time_; ++k) {
      stamps.push_back(frame_clocks_[cam].At(k) - rig_->camera(cam).time_offset_ns());
    }
    rig_->StartLookahead(cam, std::move(stamps), *trajectory_, *map_);
  }
}

absl::Status Simulator::BuildRenderer() {
  const Stopwatch render_clock;
  VISIM_ASSIGN_OR_RETURN(renderer_, scene_.render->Create("render"));
  RenderSetup setup;
  setup.world = world_.get();
  setup.trajectory = trajectory_.get();
  setup.seed = scene_.seeds.Seed(SeedKind::kMeasurements);
  for (int cam = 0; cam < rig_->num_cameras(); ++cam) {
    const RigCamera& camera = rig_->camera(cam);
    setup.cameras.push_back(RenderCamera{camera.name(), &camera.model(), camera.R_IC(),
                                         camera.p_IC(), SecondsToNanos(1.0 / camera.rate_hz())});
  }
  VISIM_RETURN_IF_ERROR(renderer_->Prepare(setup));
  time_render_ += render_clock.Elapsed();
  return absl::OkStatus();
}

TimeNs Simulator::NextFrameTime(int cam) const {
  if (cameras_done_[cam]) return std::numeric_limits<TimeNs>::max();
  return frame_clocks_[cam].At(next_frame_[cam]);
}

bool Simulator::EmitFrame(int cam, Event* event) {
  const TimeNs t_imu = NextFrameTime(cam);
  ++next_frame_[cam];
  const TimeNs t_cam = t_imu - rig_->camera(cam).time_offset_ns();
  camera_timer_.Start();
  const bool ok =
      t_imu <= end_time_ && rig_->Observe(cam, t_cam, *trajectory_, *map_, &observations_);
  camera_timer_.Stop();
  if (!ok) {
    cameras_done_[cam] = true;
    return false;
  }
  if (renderer_ != nullptr && renderer_->Renders(cam)) {
    const Stopwatch render_clock;
    const bool rendered = renderer_->Render(cam, t_imu, &rendered_);
    time_render_ += render_clock.Elapsed();
    // An exposure or rolling shutter reaching past the trajectory's end: the camera stops here,
    // so every listed frame has its image.
    if (!rendered) {
      cameras_done_[cam] = true;
      return false;
    }
    image_ = CameraImage{cam,
                         t_cam,
                         rendered_.width,
                         rendered_.height,
                         rendered_.bits,
                         rendered_.pixels.data(),
                         rendered_.stride_bytes(),
                         rendered_.depth_m.empty() ? nullptr : rendered_.depth_m.data(),
                         rendered_.flow_px.empty() ? nullptr : rendered_.flow_px.data()};
    event->image = &image_;
    ++image_count_;
  }
  frame_ = CameraFrame{cam, t_cam, t_imu, &observations_};
  event->frame = &frame_;
  ++frame_count_;
  observation_count_ += static_cast<int64_t>(observations_.size());
  observations_per_camera_[cam] += static_cast<int64_t>(observations_.size());
  if (static_cast<int>(observations_.size()) < scene_.cameras->num_pts) ++frames_below_num_pts_;
  return true;
}

bool Simulator::RefillImu() {
  imu_timer_.Start();
  auto n = imu_->Generate(*trajectory_, absl::MakeSpan(imu_buffer_));
  imu_timer_.Stop();
  if (!n.ok()) {
    // A time the trajectory cannot evaluate: the dynamics check, finished here, names it as the
    // up-front check did, if one of its own times is among them.
    const absl::Status check = FinishDynamics();
    status_ = check.ok() ? n.status() : check;
    imu_done_ = true;
    return false;
  }
  if (dynamics_->sampling_failed()) {
    // Before any of these samples is handed out.
    status_ = FinishDynamics();
    imu_done_ = true;
    return false;
  }
  size_t count = *n;
  // The scene's duration may end the stream before the trajectory does.
  while (count > 0 && imu_buffer_[count - 1].t > end_time_) --count;
  imu_next_ = 0;
  imu_buffer_count_ = count;
  if (count == 0) {
    imu_done_ = true;
    return false;
  }
  if (dynamics_->clips()) {
    for (size_t i = 0; i < count; ++i) dynamics_->Clip(&imu_buffer_[i]);
  }
  for (size_t i = 0; i < count; ++i) {
    const ImuSample& s = imu_buffer_[i];
    bias_history_[bias_written_ % kBiasHistory] = {s.t, s.bias_gyro, s.bias_accel};
    ++bias_written_;
  }
  return true;
}

bool Simulator::Next(Event* event) {
  event->imu = nullptr;
  event->frame = nullptr;
  event->image = nullptr;
  while (true) {
    if (!imu_done_ && imu_next_ >= imu_buffer_count_) RefillImu();
    if (!status_.ok()) return false;
    const TimeNs imu_time =
        imu_done_ ? std::numeric_limits<TimeNs>::max() : imu_buffer_[imu_next_].t;
    int camera = -1;
    TimeNs camera_time = std::numeric_limits<TimeNs>::max();
    for (size_t cam = 0; cam < next_frame_.size(); ++cam) {
      const TimeNs t = NextFrameTime(static_cast<int>(cam));
      if (t < camera_time) {
        camera_time = t;
        camera = static_cast<int>(cam);
      }
    }
    if (imu_done_ && camera < 0) {
      // The end of the run: the dynamics check the IMU stream fed, if any, is completed.
      status_ = FinishDynamics();
      return false;
    }
    // At equal times the IMU sample goes first (OpenVINS's rule).
    if (!imu_done_ && imu_time <= camera_time) {
      event->imu = &imu_buffer_[imu_next_++];
      ++imu_count_;
      return true;
    }
    if (EmitFrame(camera, event)) return true;
    // That camera has run out; look again.
  }
}

absl::Status Simulator::FinishDynamics() {
  const Stopwatch clock;
  const absl::Status status = dynamics_->FinishSampling();
  if (imu_ != nullptr) imu_->set_kinematics_observer(nullptr);  // the sampler is gone
  time_trajectory_ += clock.Elapsed();
  return status;
}

absl::StatusOr<TrueState> Simulator::TrueStateAt(TimeNs t) const {
  Kinematics k;
  if (t < start_time_ || t > end_time_ || !trajectory_->Evaluate(t, Derivatives::kVelocity, &k)) {
    return absl::OutOfRangeError(absl::StrCat("TrueStateAt: t = ", t,
                                              " ns is outside the simulated span [", start_time_,
                                              ", ", end_time_, "] ns"));
  }
  TrueState state;
  state.t = t;
  state.q_GI = Eigen::Quaterniond(k.R_GI).normalized();
  state.p_GI = k.p_GI;
  state.v_G = k.v_G;
  state.w_I = k.w_I;
  if (bias_written_ == 0) return state;  // no IMU sample yet: biases start at zero
  const size_t oldest = bias_written_ > kBiasHistory ? bias_written_ - kBiasHistory : 0;
  const BiasRecord& newest = bias_history_[(bias_written_ - 1) % kBiasHistory];
  if (t > newest.t) {
    return absl::OutOfRangeError(absl::StrCat("TrueStateAt: t = ", t,
                                              " ns is after the newest IMU sample (", newest.t,
                                              " ns); call Next() further first"));
  }
  const BiasRecord& first = bias_history_[oldest % kBiasHistory];
  if (t < first.t) {
    if (oldest == 0) return state;  // before the first sample the biases are the initial ones
    return absl::OutOfRangeError(
        absl::StrCat("TrueStateAt: t = ", t, " ns is older than the kept bias history"));
  }
  // Binary search in the ring for the last record with time <= t.
  size_t lo = oldest, hi = bias_written_ - 1;
  while (lo < hi) {
    const size_t mid = lo + (hi - lo + 1) / 2;
    if (bias_history_[mid % kBiasHistory].t <= t)
      lo = mid;
    else
      hi = mid - 1;
  }
  const BiasRecord& a = bias_history_[lo % kBiasHistory];
  if (lo + 1 >= bias_written_ || a.t == t) {
    state.bias_gyro = a.gyro;
    state.bias_accel = a.accel;
    return state;
  }
  const BiasRecord& b = bias_history_[(lo + 1) % kBiasHistory];
  const double lambda = static_cast<double>(t - a.t) / static_cast<double>(b.t - a.t);
  state.bias_gyro = (1 - lambda) * a.gyro + lambda * b.gyro;
  state.bias_accel = (1 - lambda) * a.accel + lambda * b.accel;
  return state;
}

nlohmann::json Simulator::Summary() const {
  nlohmann::json built = {{"trajectory", scene_.trajectory.type()},
                          {"imu", imu_ != nullptr},
                          {"cameras", rig_ != nullptr ? rig_->num_cameras() : 0},
                          {"feature_map", map_ != nullptr},
                          {"world", scene_.world.has_value() ? scene_.world->type() : "none"},
                          {"render", renderer_ != nullptr}};
  nlohmann::json counts = {{"imu_samples", imu_count_},
                           {"camera_frames", frame_count_},
                           {"observations", observation_count_},
                           {"frames_below_num_pts", frames_below_num_pts_},
                           {"map_points", map_ != nullptr ? map_->size() : 0},
                           {"images", image_count_}};
  // Wall seconds per stage, and "<stage>_cpu" the CPU seconds of the thread that ran it (for imu
  // and cameras estimated from every 16th chunk or frame: base/stopwatch.h IntervalTimer); the
  // camera lookahead's workers (queries and waiting) as "lookahead_cpu".
  nlohmann::json times = nlohmann::json::object();
  const std::pair<const char*, CpuWall> stages[] = {
      {"trajectory", time_trajectory_},   {"imu", imu_timer_.Total()}, {"map", time_map_},
      {"cameras", camera_timer_.Total()}, {"world", time_world_},      {"render", time_render_}};
  for (const auto& [stage, t] : stages) {
    times[stage] = t.wall_s;
    times[absl::StrCat(stage, "_cpu")] = t.cpu_s;
  }
  times["lookahead_cpu"] = rig_ != nullptr ? rig_->LookaheadCpuSeconds() : 0.0;
  nlohmann::json out = {{"scene", scene_.name}, {"built", built},          {"counts", counts},
                        {"time_s", times},      {"start_ns", start_time_}, {"end_ns", end_time_}};
  if (imu_ != nullptr) out["imu_report"] = imu_->Report();
  const nlohmann::json build = trajectory_->BuildReport();
  if (!build.empty()) out["trajectory_build"] = build;
  out["feasibility"] = dynamics_->ToJson();
  out["warnings"] = Warnings();
  return out;
}

std::vector<std::string> Simulator::Warnings() const {
  std::vector<std::string> warnings;
  const nlohmann::json build = trajectory_->BuildReport();
  if (build.contains("warnings")) {
    for (const auto& w : build["warnings"]) warnings.push_back(w.get<std::string>());
  }
  for (const std::string& w : dynamics_->warnings()) warnings.push_back("trajectory: " + w);
  // A spline's motion changes at its knots: knots closer than the IMU's samples put changes of
  // acceleration between two samples, which the samples cannot show.
  if (imu_ != nullptr && build.contains("knot_spacing_s") && build["knot_spacing_s"].is_number()) {
    const double knot_spacing_s = build["knot_spacing_s"].get<double>();
    if (knot_spacing_s < imu_->dt()) {
      warnings.push_back(
          absl::StrCat("trajectory: its knots are ", knot_spacing_s,
                       " s apart, closer than the IMU's samples (", imu_->dt(),
                       " s): the acceleration changes between samples, so integrating the IMU "
                       "does not reproduce the ground truth (a knot spacing of at least ",
                       imu_->dt(), " s, or a higher imu.rate_hz)"));
    }
  }
  if (imu_ != nullptr) {
    const nlohmann::json imu_report = imu_->Report();
    for (std::string& w : NoiseChainWarnings(imu_report)) warnings.push_back(std::move(w));
    if (dynamics_.has_value()) {
      std::string clipped = dynamics_->ClipWarning(imu_report.value("samples", int64_t{0}));
      if (!clipped.empty()) warnings.push_back(std::move(clipped));
    }
  }
  // A rolling shutter reads a frame out within its period: a longer readout has the next frame's
  // first rows exposed before this frame's last, which no camera does.
  for (int cam = 0; renderer_ != nullptr && cam < rig_->num_cameras(); ++cam) {
    const RigCamera& camera = rig_->camera(cam);
    const double rows = camera.model().height() - 1;
    const double readout_s = renderer_->row_timing(cam).line_delay_s * rows;
    const double period_s = 1.0 / camera.rate_hz();
    if (renderer_->Renders(cam) && readout_s > period_s) {
      warnings.push_back(absl::StrFormat(
          "render.effects.line_delay_s: camera \"%s\" reads its rows out in %g s, longer than "
          "its frame period of %g s, which a real rolling shutter cannot (at most %.3g s a row "
          "at %g Hz)",
          camera.name(), readout_s, period_s, period_s / rows, camera.rate_hz()));
    }
  }
  // A duration longer than what the trajectory has left after the start is cut silently otherwise.
  if (scene_.duration_s.has_value() && end_time_ > start_time_ &&
      end_time_ - start_time_ < SecondsToNanos(*scene_.duration_s)) {
    warnings.push_back(absl::StrCat(
        "duration_s is ", *scene_.duration_s, " s, but the trajectory ends ",
        NanosToSeconds(end_time_ - start_time_), " s after the start: that much was simulated"));
  }
  if (end_time_ <= start_time_) {
    warnings.push_back(absl::StrCat("the simulated span is ",
                                    NanosToSeconds(std::max<TimeNs>(0, end_time_ - start_time_)),
                                    " s (the trajectory ends at the start time)"));
  }
  // The ASL (EuRoC) format's stamps are unsigned nanoseconds: Kalibr's bag maker and readers that
  // parse them as uint64 refuse a negative one, which a trajectory with times before 0 gives.
  const TimeNs first_stamp = context_.stamps.begin;
  if (first_stamp < 0) {
    warnings.push_back(absl::StrCat(
        "the run's first stamp is ", NanosToSeconds(first_stamp),
        " s: negative stamps are written as they are (the EuRoC folder's nanoseconds too), and "
        "readers of the ASL format, which takes them as unsigned, refuse them; shift the "
        "trajectory's times to start at 0 or later"));
  }
  if (imu_ != nullptr && imu_count_ == 0) warnings.push_back("the IMU produced 0 samples");
  for (size_t cam = 0; cam < observations_per_camera_.size(); ++cam) {
    if (observations_per_camera_[cam] == 0) {
      warnings.push_back(absl::StrCat("camera ", rig_->camera(static_cast<int>(cam)).name(),
                                      " made 0 observations over the whole run"));
    }
  }
  return warnings;
}

}  // namespace visim
