#include "rig/camera_rig.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include "Eigen/Geometry"
#include "absl/numeric/int128.h"
#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "trajectory/sample_clock.h"

namespace visim {

PluginSpec<CameraModel> CameraParams::DefaultModel() {
  const auto* entry = Registry<CameraModel>::Get().Find("pinhole_radtan");
  return PluginSpec<CameraModel>(entry != nullptr ? entry->default_config
                                                  : nlohmann::json{{"type", "pinhole_radtan"}});
}

Eigen::Matrix4d CameraParams::DefaultExtrinsics() {
  Eigen::Matrix4d T;
  T << 0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975,  //
      0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768,       //
      -0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949,   //
      0.0, 0.0, 0.0, 1.0;
  return T;
}

void CameraParams::Validate(const std::string& path, ConfigErrors* errors) const {
  const std::string p = JoinPath(path, "T_IC");
  if (!T_IC.allFinite() ||
      (T_IC.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9) {
    errors->Add(p, "must be a finite rigid transform with last row [0, 0, 0, 1]");
    return;
  }
  const Eigen::Matrix3d R = T_IC.topLeftCorner<3, 3>();
  const double orthonormality =
      (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orthonormality > 1e-6 || R.determinant() < 0.0) {
    errors->Add(p, absl::StrCat("rotation part is not a rotation (max |R^T R - I| = ",
                                orthonormality, ", det = ", R.determinant(), ")"));
  }
}

namespace {

constexpr char kLimit[] = " (2^63 - 1), the largest feature id the outputs hold (they write int64)";

std::string Decimal(absl::uint128 v) {
  std::ostringstream text;
  text << v;
  return text.str();
}

}  // namespace

int64_t CameraRigParams::PointIndex(const FeatureMap& map, uint64_t feature_id) const {
  if (feature_id < id_offset) return -1;
  uint64_t id = feature_id - id_offset;
  if (!use_stereo) id %= map.max_id() + 1;  // camera i reports map id + i * (max_id + 1)
  return map.IndexOf(id);
}

absl::Status CameraRigParams::CheckFeatureIds(const FeatureMap& map,
                                              const std::string& path) const {
  // Ids are id_offset .. id_offset + C * (max_id + 1) - 1; 128 bits hold that sum exactly.
  const uint64_t copies = use_stereo ? 1 : cameras.size();
  const absl::uint128 span = absl::uint128(copies) * (absl::uint128(map.max_id()) + 1) - 1;
  const std::string ids =
      use_stereo ? absl::StrCat("the map's ids, up to ", map.max_id())
                 : absl::StrCat("the ", copies,
                                " cameras' ids without use_stereo (map id + camera index * "
                                "(largest map id ",
                                map.max_id(), " + 1)), up to ", Decimal(span));
  if (span > kMaxFeatureId) {
    return absl::InvalidArgumentError(absl::StrCat(
        JoinPath(path, "use_stereo"), ": ", ids, ", are above ", kMaxFeatureId, kLimit,
        ", even with id_offset 0: set use_stereo, or use fewer cameras or a map with smaller "
        "ids"));
  }
  const uint64_t max_offset = kMaxFeatureId - static_cast<uint64_t>(span);
  if (id_offset > max_offset) {
    return absl::InvalidArgumentError(
        absl::StrCat(JoinPath(path, "id_offset"), ": ", id_offset, " added to ", ids,
                     ", makes ids up to ", Decimal(absl::uint128(id_offset) + span), ", above ",
                     kMaxFeatureId, kLimit, ": at most ", max_offset, " with this map"));
  }
  return absl::OkStatus();
}

void CameraRigParams::Validate(const std::string& path, ConfigErrors* errors) const {
  // The map's ids come on top (CheckFeatureIds); this much is wrong whatever the map.
  if (id_offset > kMaxFeatureId) {
    errors->Add(JoinPath(path, "id_offset"),
                absl::StrCat(id_offset, " is above ", kMaxFeatureId, kLimit));
  }
  if (!(max_depth >= min_depth)) {
    errors->Add(JoinPath(path, "max_depth"),
                absl::StrCat("must be >= min_depth (", min_depth, "), got ", max_depth));
  }
  std::set<std::string> names;
  for (size_t i = 0; i < cameras.size(); ++i) {
    const std::string name = cameras[i].NameAt(i);
    if (!names.insert(name).second) {
      errors->Add(JoinPath(IndexPath(JoinPath(path, "cameras"), i), "name"),
                  absl::StrCat("camera name \"", name, "\" is used twice"));
    }
  }
}

absl::StatusOr<std::unique_ptr<CameraRig>> CameraRig::Create(const CameraRigParams& params,
                                                             double default_rate_hz,
                                                             uint64_t seed) {
  {
    ConfigErrors errors;
    params.Validate("", &errors);
    for (size_t i = 0; i < params.cameras.size(); ++i) {
      params.cameras[i].Validate(IndexPath("cameras", i), &errors);
    }
    if (!errors.empty()) return errors.ToStatus("camera rig");
  }
  if (params.cameras.empty()) return absl::InvalidArgumentError("a camera rig needs a camera");
  std::unique_ptr<CameraRig> rig(new CameraRig(params));
  for (size_t i = 0; i < params.cameras.size(); ++i) {
    const CameraParams& p = params.cameras[i];
    const std::string path = IndexPath("cameras.cameras", i);  // the scene's `cameras` is the rig
    auto camera = std::unique_ptr<RigCamera>(new RigCamera());
    camera->name_ = p.NameAt(i);
    VISIM_ASSIGN_OR_RETURN(camera->model_, p.model.Create(JoinPath(path, "model")));
    // Store an exact rotation: the config's is orthonormal only to its printed digits.
    camera->R_IC_ = Eigen::Quaterniond(Eigen::Matrix3d(p.T_IC.topLeftCorner<3, 3>()))
                        .normalized()
                        .toRotationMatrix();
    camera->p_IC_ = p.T_IC.topRightCorner<3, 1>();
    camera->rate_hz_ = p.rate_hz.value_or(default_rate_hz);
    if (!(camera->rate_hz_ > 0.0)) {
      return absl::InvalidArgumentError(absl::StrCat(JoinPath(path, "rate_hz"),
                                                     ": no positive camera rate (scene default ",
                                                     default_rate_hz, ")"));
    }
    camera->time_offset_ns_ = SecondsToNanos(p.time_offset_s);
    camera->pixel_noise_sigma_ = p.pixel_noise_sigma;
    CameraState state{std::move(camera), nullptr,
                      RandomStream(seed, absl::StrCat(p.NameAt(i), "/pixel_noise"))};
    state.query = std::make_unique<VisibilityQuery>(
        &state.camera->model(), VisibilityLimits{params.min_depth, params.max_depth});
    rig->cameras_.push_back(std::move(state));
  }
  return rig;
}

std::vector<MapGenerationCamera> CameraRig::MapCameras() const {
  std::vector<MapGenerationCamera> out;
  for (const CameraState& s : cameras_) {
    out.push_back(MapGenerationCamera{&s.camera->model(), s.camera->R_IC(), s.camera->p_IC(),
                                      params_.max_depth, s.query.get()});
  }
  return out;
}

std::vector<TimeNs> CameraRig::FrameStamps(int cam, TimeNs imu_begin, TimeNs imu_end) const {
  const RigCamera& c = camera(cam);
  std::vector<TimeNs> stamps;
  const SampleClock clock(imu_begin, c.rate_hz());  // the engine's frame grid
  for (int64_t k = 0;; ++k) {
    const TimeNs t_imu = clock.At(k);
    if (t_imu > imu_end) break;
    stamps.push_back(t_imu - c.time_offset_ns());
  }
  return stamps;
}

void CameraRig::SetLineOfSight(const LineOfSight* line_of_sight) {
  line_of_sight_ = line_of_sight;
  for (CameraState& state : cameras_) {
    VISIM_CHECK(state.lookahead == nullptr) << "SetLineOfSight after StartLookahead";
    state.query->set_line_of_sight(line_of_sight);
  }
}

void CameraRig::StartLookahead(int cam, std::vector<TimeNs> stamps, const Trajectory& trajectory,
                               const FeatureMap& map) {
  StopLookahead(cam);  // one at a time per camera
  CameraState& state = cameras_[cam];
  // A frame sees about 1.5-2 times the points it reports, at most about 3.2 times (tum_corridor
  // and udel_neighborhood at 250 and 1000 points a frame), and a query's buffers hold a chunk of
  // candidates beyond its result; capped, as num_pts may be "all of them".
  constexpr size_t kMaxExpectedVisible = 8192;
  const size_t expected_visible =
      std::min(kMaxExpectedVisible, 4 * static_cast<size_t>(std::max(0, params_.num_pts)) + 128);
  state.lookahead = std::make_unique<FrameLookahead>(
      *state.query, state.camera->R_IC(), state.camera->p_IC(), state.camera->time_offset_ns(),
      std::move(stamps), &trajectory, &map, expected_visible);
}

void CameraRig::StopLookahead(int cam) {
  std::unique_ptr<FrameLookahead>& lookahead = cameras_[cam].lookahead;
  if (lookahead == nullptr) return;
  stopped_lookahead_cpu_s_ += lookahead->WorkerCpuSeconds();
  lookahead.reset();
}

double CameraRig::LookaheadCpuSeconds() const {
  double cpu_s = stopped_lookahead_cpu_s_;
  for (const CameraState& state : cameras_) {
    if (state.lookahead != nullptr) cpu_s += state.lookahead->WorkerCpuSeconds();
  }
  return cpu_s;
}

bool CameraRig::Observe(int cam, TimeNs t_cam, const Trajectory& trajectory, const FeatureMap& map,
                        std::vector<CameraObservation>* out) {
  FrameLookahead* lookahead = cameras_[cam].lookahead.get();
  if (lookahead != nullptr && lookahead->trajectory() == &trajectory && lookahead->map() == &map) {
    if (const FrameLookahead::Frame* frame = lookahead->Take(t_cam, cameras_[cam].query.get())) {
      const bool has_pose = frame->has_pose;
      if (!has_pose) {
        out->clear();
      } else if (cameras_[cam].line_delay_s > 0.0) {
        ReportAtRowTimes(cam, t_cam, frame->visible(), trajectory, map, out);
      } else {
        Report(cam, t_cam, frame->visible(), map, out);
      }
      lookahead->Release();
      return has_pose;
    }
  }
  Kinematics k;
  if (!trajectory.Evaluate(ImuTime(cam, t_cam), Derivatives::kPose, &k)) {
    out->clear();
    return false;
  }
  if (cameras_[cam].line_delay_s > 0.0) {
    CameraState& state = cameras_[cam];
    const Eigen::Matrix3d R_GC = k.R_GI * state.camera->R_IC();
    const Eigen::Vector3d p_GC = k.p_GI + k.R_GI * state.camera->p_IC();
    ReportAtRowTimes(cam, t_cam, state.query->Find(map, R_GC, p_GC), trajectory, map, out);
  } else {
    ObserveAtPose(cam, t_cam, k.R_GI, k.p_GI, map, out);
  }
  return true;
}

void CameraRig::SetRowTiming(int cam, double line_delay_s, double stamp_row) {
  cameras_[cam].line_delay_s = line_delay_s;
  cameras_[cam].stamp_row = stamp_row;
}

TimeNs CameraRig::RowTime(const CameraState& state, TimeNs t_imu, double row) {
  return t_imu +
         static_cast<TimeNs>(std::llround((row - state.stamp_row) * state.line_delay_s * 1e9));
}

bool CameraRig::LandOnRow(const CameraState& state, TimeNs t_imu, const Trajectory& trajectory,
                          const Eigen::Vector3d& p_G, Eigen::Vector2d* uv, Kinematics* k) const {
  const RigCamera& c = *state.camera;
  // Each step shrinks the change by the line delay times the image's speed in rows per second
  // (6e-5 s x a few hundred rows/s: about 1e-2), so a few steps reach 1e-9 px.
  constexpr int kMaxSteps = 8;
  constexpr double kConvergedPx = 1e-9;
  for (int step = 0; step < kMaxSteps; ++step) {
    if (!trajectory.Evaluate(RowTime(state, t_imu, uv->y()), Derivatives::kPose, k)) return false;
    const Eigen::Vector3d p_C =
        c.R_IC().transpose() * (k->R_GI.transpose() * (p_G - k->p_GI) - c.p_IC());
    if (!(p_C.z() >= params_.min_depth && p_C.z() <= params_.max_depth)) return false;
    Eigen::Vector2d next;
    uint8_t valid = 0;
    c.model().ProjectBatch(absl::MakeConstSpan(&p_C, 1), &next, &valid);
    if (valid == 0) return false;
    const double moved = (next - *uv).norm();
    *uv = next;
    if (moved < kConvergedPx) break;
  }
  return true;
}

void CameraRig::ReportAtRowTimes(int cam, TimeNs t_cam, absl::Span<const VisiblePoint> at_stamp,
                                 const Trajectory& trajectory, const FeatureMap& map,
                                 std::vector<CameraObservation>* out) {
  CameraState& state = cameras_[cam];
  const RigCamera& c = *state.camera;
  const TimeNs t_imu = ImuTime(cam, t_cam);
  std::vector<VisiblePoint>& candidates = state.row_candidates;
  candidates.assign(at_stamp.begin(), at_stamp.end());
  // The rows between the first and the last see from poses between theirs: what those two see
  // adds the points that come into view during the readout.
  for (const double row : {0.0, static_cast<double>(c.model().height())}) {
    Kinematics k;
    if (!trajectory.Evaluate(RowTime(state, t_imu, row), Derivatives::kPose, &k)) continue;
    const absl::Span<const VisiblePoint> seen =
        state.query->Find(map, k.R_GI * c.R_IC(), k.p_GI + k.R_GI * c.p_IC());
    candidates.insert(candidates.end(), seen.begin(), seen.end());
  }
  // Each point once (the stamp's pixel, the first found, starts its fixed point), in map order.
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const VisiblePoint& a, const VisiblePoint& b) { return a.index < b.index; });
  candidates.erase(
      std::unique(candidates.begin(), candidates.end(),
                  [](const VisiblePoint& a, const VisiblePoint& b) { return a.index == b.index; }),
      candidates.end());
  // Each where its row sees it; those that land on no row of the image are not candidates.
  state.candidate_centres.clear();
  size_t kept = 0;
  for (const VisiblePoint& v : candidates) {
    Eigen::Vector2d uv = v.uv;
    Kinematics k;
    if (!LandOnRow(state, t_imu, trajectory, map.position(v.index), &uv, &k)) continue;
    candidates[kept++] = {v.index, uv};
    state.candidate_centres.push_back(k.p_GI + k.R_GI * c.p_IC());
  }
  candidates.resize(kept);
  Report(cam, t_cam, candidates, map, out);
  // The queries saw the world from their poses' camera centres; the rows see it from their own.
  if (line_of_sight_ == nullptr || out->empty()) return;
  state.row_centres.clear();
  state.row_points.clear();
  for (const uint32_t chosen : chosen_) {
    state.row_centres.push_back(state.candidate_centres[chosen]);
    state.row_points.push_back(map.position(candidates[chosen].index));
  }
  line_of_sight_->Test(state.row_centres, state.row_points, &state.row_clear);
  kept = 0;
  for (size_t i = 0; i < out->size(); ++i) {
    if (state.row_clear[i] != 0) (*out)[kept++] = (*out)[i];
  }
  out->resize(kept);
}

void CameraRig::ObserveAtPose(int cam, TimeNs t_cam, const Eigen::Matrix3d& R_GI,
                              const Eigen::Vector3d& p_GI, const FeatureMap& map,
                              std::vector<CameraObservation>* out) {
  CameraState& state = cameras_[cam];
  const RigCamera& c = *state.camera;
  const Eigen::Matrix3d R_GC = R_GI * c.R_IC();
  const Eigen::Vector3d p_GC = p_GI + R_GI * c.p_IC();
  Report(cam, t_cam, state.query->Find(map, R_GC, p_GC), map, out);
}

void CameraRig::Report(int cam, TimeNs t_cam, absl::Span<const VisiblePoint> visible,
                       const FeatureMap& map, std::vector<CameraObservation>* out) {
  CameraState& state = cameras_[cam];
  const RigCamera& c = *state.camera;
  const size_t words = (map.size() + 63) / 64;
  if (state.observed_last_frame.size() < words) state.observed_last_frame.resize(words, 0);
  state.last_visible = visible.size();

  Select(state, visible, map, &chosen_);

  VISIM_CHECK(map.max_id() < (std::numeric_limits<uint64_t>::max() - params_.id_offset) /
                                 (params_.use_stereo ? 1 : cameras_.size()))
      << "map ids plus id_offset too large to make them unique per camera";
  uint64_t id_offset = params_.id_offset;
  if (!params_.use_stereo) id_offset += static_cast<uint64_t>(cam) * (map.max_id() + 1);
  const size_t num_chosen = chosen_.size();
  out->resize(num_chosen);
  // This frame's observations replace the last frame's as "tracked" for the next.
  uint64_t* observed = state.observed_last_frame.data();
  for (const uint32_t index : state.observed_last_frame_indices) {
    observed[index >> 6] &= ~(uint64_t{1} << (index & 63));
  }
  state.observed_last_frame_indices.resize(num_chosen);
  const double sigma = c.pixel_noise_sigma();
  // Two draws per observation, u then v, always (even for sigma 0): the stream's position
  // depends only on the number of observations. They are drawn a block at a time with Normals(),
  // which gives exactly the values of successive Normal() calls, on the stack (no allocation).
  constexpr size_t kBlock = 128;  // observations per block of draws
  double noise[2 * kBlock];
  for (size_t begin = 0; begin < num_chosen; begin += kBlock) {
    const size_t end = std::min(num_chosen, begin + kBlock);
    state.noise.Normals(noise, static_cast<int>(2 * (end - begin)));
    for (size_t j = begin; j < end; ++j) {
      const VisiblePoint& v = visible[chosen_[j]];
      CameraObservation& o = (*out)[j];
      o.feature_id = map.id(v.index) + id_offset;
      o.uv_true = v.uv;
      const double nu = noise[2 * (j - begin)];
      const double nv = noise[2 * (j - begin) + 1];
      o.uv_noisy = v.uv + sigma * Eigen::Vector2d(nu, nv);
      observed[v.index >> 6] |= uint64_t{1} << (v.index & 63);
      state.observed_last_frame_indices[j] = v.index;
    }
  }
}

void CameraRig::Select(CameraState& state, absl::Span<const VisiblePoint> visible,
                       const FeatureMap& map, std::vector<uint32_t>* chosen) {
  const size_t n = visible.size();
  if (n <= static_cast<size_t>(params_.num_pts)) {
    chosen->resize(n);
    for (size_t i = 0; i < n; ++i) (*chosen)[i] = static_cast<uint32_t>(i);
    return;
  }
  switch (selection_) {
    case SelectionRule::kLowestId:
      SelectLowestIds(state, visible, map, chosen);
      return;
    case SelectionRule::kSpread:
      SelectSpread(state, visible, chosen);
      return;
  }
}

void CameraRig::SelectLowestIds(CameraState& state, absl::Span<const VisiblePoint> visible,
                                const FeatureMap& map, std::vector<uint32_t>* chosen) const {
  std::vector<uint32_t>& order = state.order;
  order.resize(visible.size());
  for (size_t i = 0; i < visible.size(); ++i) order[i] = static_cast<uint32_t>(i);
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    return map.id(visible[a].index) < map.id(visible[b].index);
  });
  chosen->assign(order.begin(), order.begin() + params_.num_pts);
}

void CameraRig::SelectSpread(CameraState& state, absl::Span<const VisiblePoint> visible,
                             std::vector<uint32_t>* chosen) const {
  // A stable counting sort by slot = (bucket, tracked first), then round-robin over the buckets.
  const size_t n = visible.size();
  const size_t limit = static_cast<size_t>(params_.num_pts);
  const int cols = params_.grid_cols, rows = params_.grid_rows;
  const size_t buckets = static_cast<size_t>(cols) * rows;
  const size_t slots = 2 * buckets;
  const double sx = cols / static_cast<double>(state.camera->model().width());
  const double sy = rows / static_cast<double>(state.camera->model().height());
  // The loops below read and write through raw pointers held in locals: through the vectors,
  // every store into a counter could alias the vectors' own pointers, and the compiler would
  // reload them for every point.
  const uint64_t* observed_last_frame = state.observed_last_frame.data();
  state.slot_start.assign(slots + 1, 0);
  state.slot.resize(n);
  state.order.resize(n);
  uint32_t* slot = state.slot.data();
  uint32_t* start = state.slot_start.data();
  for (size_t i = 0; i < n; ++i) {
    const VisiblePoint& v = visible[i];
    // Visible pixels lie in [0, width] x [0, height]; the far edges belong to the last bucket.
    const int bx = std::min(cols - 1, std::max(0, static_cast<int>(v.uv.x() * sx)));
    const int by = std::min(rows - 1, std::max(0, static_cast<int>(v.uv.y() * sy)));
    const bool tracked = (observed_last_frame[v.index >> 6] >> (v.index & 63)) & 1;
    slot[i] = 2 * (by * cols + bx) + (tracked ? 0 : 1);
    ++start[slot[i] + 1];  // counts first; the prefix sum below turns them into positions
  }
  // Slot s then occupies [start[s], start[s + 1]) of `order`.
  for (size_t s = 0; s < slots; ++s) start[s + 1] += start[s];
  state.slot_next.assign(state.slot_start.begin(), state.slot_start.end() - 1);
  uint32_t* next = state.slot_next.data();
  uint32_t* sorted = state.order.data();
  for (size_t i = 0; i < n; ++i) sorted[next[slot[i]]++] = static_cast<uint32_t>(i);
  // One cursor per bucket over its two tiers (they are adjacent in `order`), and the buckets
  // with points left, in bucket order.
  state.bucket_cursor.resize(buckets);
  uint32_t* cursor = state.bucket_cursor.data();
  std::vector<uint32_t>& active = state.active_buckets;
  active.clear();
  for (size_t b = 0; b < buckets; ++b) {
    cursor[b] = start[2 * b];
    if (cursor[b] < start[2 * b + 2]) active.push_back(static_cast<uint32_t>(b));
  }
  // Round-robin: each round takes the next point of every bucket that has one left, in bucket
  // order, and drops the buckets it empties; so the work is O(chosen + buckets) however unevenly
  // the points are spread. Ends because n > limit.
  chosen->resize(limit);
  uint32_t* out = chosen->data();
  uint32_t* live = active.data();
  size_t num_live = active.size();
  size_t taken = 0;
  while (true) {
    size_t kept = 0;
    for (size_t a = 0; a < num_live; ++a) {
      const uint32_t b = live[a];
      out[taken++] = sorted[cursor[b]++];
      if (taken == limit) return;
      live[kept] = b;
      kept += cursor[b] < start[2 * b + 2];
    }
    num_live = kept;
  }
}

}  // namespace visim
