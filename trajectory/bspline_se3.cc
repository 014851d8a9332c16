#include "trajectory/bspline_se3.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "base/status_macros.h"
#include "plugins/registry.h"
#include "simd/isa.h"
#include "simd/lanes.h"
#include "trajectory/control_points.h"

namespace visim {

namespace {

// A cubic spline of m control points is valid from knot 2 to knot m - 2, over m - 4 knot
// spacings, so one of positive length needs 5. The OpenVINS construction leaves the last pose
// out of its pose table and samples control points only at knots before the table's last pose:
// n poses give at most n - 1 control points (n - 2 at an exact pose spacing), so fewer than 6
// poses can never do. One reason for both messages.
constexpr int kMinControlPoints = 5;
constexpr size_t kMinPoses = kMinControlPoints + 1;
constexpr char kMinPosesReason[] =
    "a cubic spline of positive length needs 5 control points, and OpenVINS's construction "
    "samples them only before the second-to-last pose";

}  // namespace

// Declared as a friend in the header; defined in bspline_se3_fit.cc.
absl::Status FitSplineLeastSquares(const SplineFitOptions& options, BsplineSe3Trajectory* spline);

absl::StatusOr<std::unique_ptr<BsplineSe3Trajectory>> BsplineSe3Trajectory::Create(
    const Params& params) {
  SplineBuildNotes file_notes;
  VISIM_ASSIGN_OR_RETURN(std::vector<StampedPose> poses,
                         ReadSplineInput(params.input, kMinPoses, kMinPosesReason, &file_notes));
  SplineFitOptions options;
  static_cast<SplineSourceOptions&>(options) = params.input.SourceOptions();
  options.fit = params.fit == "least_squares" ? SplineFit::kLeastSquares : SplineFit::kInterpolate;
  options.position_sigma_m = params.fit_position_sigma_m;
  options.rotation_sigma_rad = params.fit_rotation_sigma_rad;
  options.max_iterations = params.fit_max_iterations;
  options.smoothness_weight = params.fit_smoothness_weight;
  VISIM_ASSIGN_OR_RETURN(auto spline, FromPoses(std::move(poses), options));
  spline->notes_.MergeFileNotes(file_notes);
  return spline;
}

absl::StatusOr<std::unique_ptr<BsplineSe3Trajectory>> BsplineSe3Trajectory::FromPoses(
    std::vector<StampedPose> poses, const SplineFitOptions& options) {
  // Pose files are checked as they are read; poses from memory here, since a control point is
  // found by bisection between them.
  for (size_t i = 1; i < poses.size(); ++i) {
    if (!(poses[i].t > poses[i - 1].t)) {
      return AtSource(options.source,
                      absl::InvalidArgumentError(absl::StrFormat(
                          "pose %d (t = %d ns) is not after pose %d (t = %d ns): times must "
                          "increase",
                          i, poses[i].t, i - 1, poses[i - 1].t)));
    }
  }
  SplineBuildNotes notes;
  const bool coarser_default = options.fit == SplineFit::kLeastSquares &&
                               options.knot_spacing_s.rule == KnotSpacingChoice::Rule::kMeanFloored;
  VISIM_ASSIGN_OR_RETURN(
      UniformKnots knots,
      KnotsForPoses(poses, options,
                    coarser_default ? SplineFitOptions::kLeastSquaresKnotMultiple : 1, &notes));
  // OpenVINS builds its pose table without the last input row; keep that for compatibility.
  const absl::Span<const StampedPose> table(poses.data(), poses.size() - 1);
  std::vector<SE3d> control;  // the least-squares fit starts from all of them
  if (coarser_default) {
    control = SampleControlPoints(table, knots, PoseInterpolation::kSE3, false);
    if (!CheckControlRotationSteps(control, knots, options.max_rotation_step_rad, "", {}).ok()) {
      // The coarser default knots would alias a fast turn that the poses themselves resolve
      // (they passed the step check): fall back to the pose spacing rather than refuse a good
      // file.
      const double coarse_s = knots.spacing_s();
      notes = SplineBuildNotes();
      VISIM_ASSIGN_OR_RETURN(knots, KnotsForPoses(poses, options, 1, &notes));
      notes.warnings.push_back(absl::StrFormat(
          "%sleast squares: knots at %.6f s would put more than the rotation bound between "
          "control points; using the pose spacing %.6f s instead (set knot_spacing_s to choose)",
          options.source.empty() ? "" : options.source + ": ", coarse_s, knots.spacing_s()));
      control = SampleControlPoints(table, knots, PoseInterpolation::kSE3, false);
    }
  }
  const int64_t num_control = coarser_default ? static_cast<int64_t>(control.size())
                                              : SampledControlPointCount(table, knots);
  if (num_control < kMinControlPoints) {
    return AtSource(
        options.source,
        absl::InvalidArgumentError(absl::StrFormat(
            "too few poses for a cubic spline: %d poses over %.6f s give %d control points at a "
            "spacing of %.6f s; %s (give more poses or a smaller knot_spacing_s)",
            poses.size(), NanosToSeconds(poses.back().t - poses.front().t), num_control,
            knots.spacing_s(), kMinPosesReason)));
  }
  std::unique_ptr<BsplineSe3Trajectory> spline(new BsplineSe3Trajectory());
  spline->max_rotation_step_rad_ = options.max_rotation_step_rad;
  spline->source_poses_ = std::move(poses);
  spline->Allocate(knots, num_control);
  if (coarser_default) spline->SetControl(control);
  // Steps the poses prove small are not built for the check; the others are measured on the
  // increments themselves (ControlRotationStep's arithmetic), so the verdict is the whole
  // construction's to the bit.
  const std::vector<StampedPose>& input = spline->source_poses_;
  ControlStepScreen screen(absl::MakeConstSpan(input.data(), input.size() - 1), knots,
                           options.max_rotation_step_rad);
  VISIM_RETURN_IF_ERROR(CheckControlRotationSteps(
      [&](size_t j) {
        const int64_t step = static_cast<int64_t>(j);
        return screen.ProvenWithin(step) ? 0.0 : spline->ControlStep(step);
      },
      static_cast<size_t>(num_control), knots, options.max_rotation_step_rad, options.source,
      input));
  spline->notes_ = std::move(notes);
  if (options.fit == SplineFit::kLeastSquares) {
    VISIM_RETURN_IF_ERROR(AtSource(options.source, FitSplineLeastSquares(options, spline.get())));
  }
  return spline;
}

absl::StatusOr<std::unique_ptr<BsplineSe3Trajectory>> BsplineSe3Trajectory::FromControlPoints(
    const UniformKnots& knots, std::vector<SE3d> control_points, double max_rotation_step_rad) {
  if (control_points.size() < 4) {
    return absl::InvalidArgumentError(absl::StrCat(
        "a cubic spline needs at least 4 control points, got ", control_points.size()));
  }
  VISIM_RETURN_IF_ERROR(
      CheckControlRotationSteps(control_points, knots, max_rotation_step_rad, "", {}));
  std::unique_ptr<BsplineSe3Trajectory> spline = Build(knots, std::move(control_points));
  spline->max_rotation_step_rad_ = max_rotation_step_rad;
  return spline;
}

std::unique_ptr<BsplineSe3Trajectory> BsplineSe3Trajectory::Build(const UniformKnots& knots,
                                                                  std::vector<SE3d> control) {
  std::unique_ptr<BsplineSe3Trajectory> spline(new BsplineSe3Trajectory());
  spline->Allocate(knots, static_cast<int64_t>(control.size()));
  spline->SetControl(control);
  return spline;
}

namespace {

// The increment between neighbouring control points a and b, for every way of building them.
spline_kernel::Increment IncrementBetween(const SE3d& a, const SE3d& b) {
  const Vector6d xi = LogSE3(a.inverse() * b);
  spline_kernel::Increment inc;
  inc.w = xi.head<3>();
  inc.v = xi.tail<3>();
  inc.w_x_v = inc.w.cross(inc.v);
  inc.w_x_w_x_v = inc.w.cross(inc.w_x_v);
  inc.theta = inc.w.norm();
  return inc;
}

}  // namespace

BsplineSe3Trajectory::~BsplineSe3Trajectory() {
  for (int64_t c = 0; c < NumChunks(); ++c) delete chunks_[c].load(std::memory_order_relaxed);
}

void BsplineSe3Trajectory::Allocate(const UniformKnots& knots, int64_t num_control) {
  knots_ = knots;
  num_control_ = num_control;
  chunks_.reset(new std::atomic<Chunk*>[static_cast<size_t>(NumChunks())]());
  range_.begin = knots_.KnotCeil(2);
  range_.end = knots_.KnotFloor(num_control - 2);
  inv_dt_s_ = 1.0 / knots_.spacing_s();
}

void BsplineSe3Trajectory::SetControl(absl::Span<const SE3d> control) {
  for (int64_t c = 0; c < NumChunks(); ++c) {
    auto chunk = std::make_unique<Chunk>();
    FillChunk(
        c, [&](int64_t j) { return control[j]; }, chunk.get());
    delete chunks_[c].exchange(chunk.release(), std::memory_order_acq_rel);
  }
}

void BsplineSe3Trajectory::FillChunk(int64_t c, absl::FunctionRef<SE3d(int64_t)> control_at,
                                     Chunk* chunk) const {
  const int64_t base = (c << kChunkBits) - 1;  // the j of entry 0
  const int64_t end = std::min(num_control_, base + Chunk::kEntries);
  // Entry 0's increment (from control point base - 1) is never read: no segment of the chunk
  // starts there, and ControlStep(base) reads the chunk before.
  const int64_t first = std::max<int64_t>(0, base);
  SE3d previous;
  for (int64_t j = first; j < end; ++j) {
    const SE3d current = control_at(j);
    if (j > first) chunk->increments[j - base] = IncrementBetween(previous, current);
    chunk->control[j - base] = current;
    previous = current;
  }
}

const BsplineSe3Trajectory::Chunk& BsplineSe3Trajectory::BuildChunk(int64_t c) const {
  std::lock_guard<std::mutex> lock(build_mutex_);
  if (const Chunk* built = chunks_[c].load(std::memory_order_relaxed)) return *built;
  // SampleControlPoints' walk, started at the chunk: the same brackets, so the same bits.
  const absl::Span<const StampedPose> table(source_poses_.data(), source_poses_.size() - 1);
  size_t a = LastPoseAtOrBefore(table, knots_, std::max<int64_t>(0, (c << kChunkBits) - 1));
  auto chunk = std::make_unique<Chunk>();
  FillChunk(
      c,
      [&](int64_t k) {
        AdvanceToLastPoseAtOrBefore(table, knots_, k, &a);
        return InterpolateControlPoint(knots_, k, table[a], table[a + 1], PoseInterpolation::kSE3);
      },
      chunk.get());
  Chunk* const built = chunk.release();
  chunks_[c].store(built, std::memory_order_release);
  return *built;
}

std::vector<SE3d> BsplineSe3Trajectory::control_points() const {
  std::vector<SE3d> control(static_cast<size_t>(num_control_));
  for (int64_t j = 0; j < num_control_; ++j) control[j] = Control(j);
  return control;
}

bool BsplineSe3Trajectory::Segment(TimeNs t, double fraction_ns,
                                   spline_kernel::SegmentRef* ref) const {
  int64_t i;
  double u;
  knots_.Locate(t, fraction_ns, 0, &i, &u);
  // Valid from knot 2 (as OpenVINS) to knot M-2 inclusive, decided exactly on the knot index.
  const int64_t last_segment = num_control_ - 3;
  if (i < 2 || i > last_segment + 1) return false;
  if (i > last_segment) {
    if (u > 0.0) return false;
    i = last_segment;  // exactly at the last knot: the end of the last segment
    u = 1.0;
  }
  const Chunk& chunk = ChunkFor(i);
  const int64_t entry = EntryIndex(i);
  *ref = {&chunk.control[entry - 1], &chunk.increments[entry], u};
  return true;
}

bool BsplineSe3Trajectory::EvaluateAt(TimeNs t, double fraction_ns, Derivatives order,
                                      Kinematics* out) const {
  spline_kernel::SegmentRef ref;
  if (!Segment(t, fraction_ns, &ref)) return false;
  spline_kernel::EvaluateSegments<double>(&ref, inv_dt_s_, order, &out);
  return true;
}

namespace {

constexpr int kAvx2Lanes = simd::LaneCount<simd::Lanes4>();

// Four samples at once (simd/isa.h): the same bits as four EvaluateSegments<double> calls.
__attribute__((target("avx2"))) void EvaluateSegmentsAvx2(const spline_kernel::SegmentRef* refs,
                                                          double inv_dt, Derivatives order,
                                                          Kinematics* const* out) {
  spline_kernel::EvaluateSegments<simd::Lanes4>(refs, inv_dt, order, out);
}

}  // namespace

bool BsplineSe3Trajectory::EvaluateSorted(absl::Span<const TimeNs> times, Derivatives order,
                                          Kinematics* out) const {
  // The segment lookup is O(1) and the logs are computed per knot, so a sorted run needs no state.
  size_t k = 0;
  if (simd::ActiveIsa() >= simd::Isa::kAvx2) {
    spline_kernel::SegmentRef refs[kAvx2Lanes];
    Kinematics* outs[kAvx2Lanes];
    for (; k + kAvx2Lanes <= times.size(); k += kAvx2Lanes) {
      bool all_valid = true;
      for (int l = 0; l < kAvx2Lanes; ++l) {
        all_valid = all_valid && Segment(times[k + l], 0.0, &refs[l]);
        outs[l] = &out[k + l];
      }
      // A block with a time outside the range goes one by one below, to stop where it fails.
      if (!all_valid) break;
      EvaluateSegmentsAvx2(refs, inv_dt_s_, order, outs);
    }
  }
  for (; k < times.size(); ++k) {
    if (!EvaluateAt(times[k], 0.0, order, &out[k])) return false;
  }
  return true;
}

std::vector<StampedPose> BsplineSe3Trajectory::ControlPoses() const {
  return StampedControlPoses(knots_, control_points());
}

Trajectory::ControlPoseWindow BsplineSe3Trajectory::ControlPosesShaping(
    const TimeRange& range) const {
  const auto [first, last] = ControlPosesShapingWindow(
      static_cast<size_t>(num_control_),
      [&](size_t j) { return knots_.KnotFloor(static_cast<int64_t>(j)); }, range);
  ControlPoseWindow window;
  window.first = first;
  window.total = static_cast<size_t>(num_control_);
  window.poses.reserve(last - first);
  for (size_t j = first; j < last; ++j) {
    const int64_t k = static_cast<int64_t>(j);
    window.poses.push_back(StampedControlPose(knots_, k, Control(k)));
  }
  return window;
}

nlohmann::json BsplineSe3Trajectory::BuildReport() const {
  nlohmann::json report = notes_.ToJson();
  if (fit_report_.has_value()) report["fit"] = fit_report_->ToJson();
  return report;
}

}  // namespace visim

VISIM_REGISTER_PLUGIN(visim::Trajectory, visim::BsplineSe3Trajectory, "bspline_se3",
                      "cumulative cubic SE(3) B-spline through a TUM or EuRoC pose file "
                      "(OpenVINS-compatible, or a least-squares fit)");
