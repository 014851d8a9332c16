#ifndef VISIM_TRAJECTORY_BSPLINE_SE3_H_
#define VISIM_TRAJECTORY_BSPLINE_SE3_H_

// The coupled cumulative cubic B-spline on SE(3) (the one OpenVINS simulates with):
//   T_GI(u) = T_{i-1} exp(b0(u) W_i) exp(b1(u) W_{i+1}) exp(b2(u) W_{i+2}),
//   W_j = log(T_{j-1}^-1 T_j),  u = (t - t_i) / dt in [0, 1),
// with b0 = (5 + 3u - 3u^2 + u^3) / 6, b1 = (1 + 3u + 3u^2 - 2u^3) / 6, b2 = u^3 / 6.
// Control point j sits at knot t_0 + j dt. The logs are computed once per knot (for a spline from
// poses, a chunk of 256 knots at a time, the first time an evaluation reaches it), the segment is
// found by integer arithmetic in O(1), and the derivatives come from the O(k) body-twist recursion
// (Sommer et al. 2020), so an evaluation takes no log of its own.

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "absl/functional/function_ref.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "plugins/params.h"
#include "trajectory/bspline_se3_kernel.h"
#include "trajectory/control_points.h"
#include "trajectory/fit_residual.h"
#include "trajectory/lie.h"
#include "trajectory/pose_file.h"
#include "trajectory/spline_input.h"
#include "trajectory/trajectory.h"
#include "trajectory/uniform_knots.h"

namespace visim {

// How the control points are found from recorded poses.
enum class SplineFit {
  // OpenVINS: each control point is the SE(3) interpolation of the bracketing input poses at its
  // knot time (the spline smooths, it does not pass through the poses).
  kInterpolate,
  // Control points chosen so the spline passes as close as possible to the input poses
  // (weighted position and rotation residuals, Gauss-Newton on a banded system).
  kLeastSquares,
};

// knot_spacing_s (default: the mean input spacing floored at 0.05 s; for a least-squares fit
// twice that, so that the fit smooths rather than interpolates), the rotation-step bound and the
// source name come from SplineSourceOptions.
struct SplineFitOptions : SplineSourceOptions {
  SplineFit fit = SplineFit::kInterpolate;
  double position_sigma_m = 0.001;  // least squares: residual weights 1 / sigma
  double rotation_sigma_rad = 0.001;
  int max_iterations = 8;
  // Least squares: weight of the jerk regulariser, the third difference of neighbouring control
  // points (position / position_sigma_m, rotation / rotation_sigma_rad), one residual per knot.
  // 0 fits the data alone.
  double smoothness_weight = 0.1;
  // A least-squares default spacing is this many default (interpolating) spacings.
  static constexpr int kLeastSquaresKnotMultiple = 2;
};

struct BsplineSe3Params {
  SplineInputParams input;
  std::string fit = "interpolate";
  double fit_position_sigma_m = 0.001;
  double fit_rotation_sigma_rad = 0.001;
  int fit_max_iterations = 8;
  double fit_smoothness_weight = 0.1;

  template <typename V>
  void Fields(V& v) {
    input.Fields(v);
    v("fit", fit,
      Field()
          .OneOf({"interpolate", "least_squares"})
          .Doc("interpolate: as OpenVINS; "
               "least_squares: default knots twice "
               "as coarse, jerk-regularised"));
    v("fit_position_sigma_m", fit_position_sigma_m, Field().Positive());
    v("fit_rotation_sigma_rad", fit_rotation_sigma_rad, Field().Positive());
    v("fit_max_iterations", fit_max_iterations, Field().Range(1, 100));
    v("fit_smoothness_weight", fit_smoothness_weight,
      Field().NonNegative().Doc("least squares: weight of the jerk regulariser (0: none)"));
  }
};

class BsplineSe3Trajectory : public Trajectory {
 public:
  using Params = BsplineSe3Params;
  ~BsplineSe3Trajectory() override;

  // Reads the pose file and builds the spline.
  static absl::StatusOr<std::unique_ptr<BsplineSe3Trajectory>> Create(const Params& params);
  // From poses in memory (tests, tools).
  static absl::StatusOr<std::unique_ptr<BsplineSe3Trajectory>> FromPoses(
      std::vector<StampedPose> poses, const SplineFitOptions& options = {});
  // From control points directly: control point j at knot j of `knots`. InvalidArgument for fewer
  // than 4 points or a rotation step above `max_rotation_step_rad` between neighbours.
  static absl::StatusOr<std::unique_ptr<BsplineSe3Trajectory>> FromControlPoints(
      const UniformKnots& knots, std::vector<SE3d> control_points,
      double max_rotation_step_rad = kMaxRotationStepRad);

  // [t_0 + 2 dt, t_0 + (M - 2) dt] rounded inwards to whole ns, as OpenVINS.
  TimeRange valid_range() const override { return range_; }
  bool Evaluate(TimeNs t, Derivatives order, Kinematics* out) const override {
    return EvaluateAt(t, 0.0, order, out);
  }
  bool EvaluateSorted(absl::Span<const TimeNs> times, Derivatives order,
                      Kinematics* out) const override;
  // Evaluation at t + fraction_ns (fraction in [0, 1)): for comparisons with data sampled off the
  // nanosecond grid.
  bool EvaluateAt(TimeNs t, double fraction_ns, Derivatives order, Kinematics* out) const;

  std::vector<StampedPose> ControlPoses() const override;
  ControlPoseWindow ControlPosesShaping(const TimeRange& range) const override;
  std::optional<double> ControlRotationBoundRad() const override { return max_rotation_step_rad_; }
  absl::Span<const StampedPose> SourcePoses() const override { return source_poses_; }
  nlohmann::json BuildReport() const override;

  const UniformKnots& knots() const { return knots_; }
  int64_t num_control_points() const { return num_control_; }
  // All control points, copied (a spline from poses builds the ones not yet evaluated).
  std::vector<SE3d> control_points() const;
  // Residual against the source poses (least-squares fits only; see feasibility.h otherwise).
  const std::optional<SplineFitReport>& fit_report() const { return fit_report_; }

 private:
  using Increment = spline_kernel::Increment;

  // A spline from poses builds its control points and their increments chunk by chunk, the first
  // time an evaluation (or a check) needs one, and allocates only the chunks it builds: a run over
  // 10 % of a long file builds and holds about 10 % of them. Chunks are built under one mutex and
  // published with a release store, so concurrent readers (Trajectory's thread-safety contract)
  // see a chunk whole or wait while it is built (readers of built chunks never wait). Every chunk
  // holds the same bits as the whole construction (SampleControlPoints, then the increments).
  static constexpr int kChunkBits = 8;
  static constexpr int64_t kChunkSize = int64_t{1} << kChunkBits;  // about 0.1 ms to build
  // Chunk c serves the segments i in [c C, c C + C) (C = kChunkSize), which blend control point
  // i - 1 and increments i to i + 2, and control points and increments j in the same range:
  // it holds both for j in [c C - 1, c C + C + 2), entry j at j - c C + 1, so that no segment
  // reads across two chunks. Entries outside [0, num_control) are left unset, and so is entry
  // 0's increment, which nothing reads.
  struct Chunk {
    static constexpr int64_t kEntries = kChunkSize + 3;
    SE3d control[kEntries];
    Increment increments[kEntries];  // increments[k] between control entries k - 1 and k
  };

  BsplineSe3Trajectory() = default;
  // From control points that passed CheckControlRotationSteps and number at least 4: built now.
  static std::unique_ptr<BsplineSe3Trajectory> Build(const UniformKnots& knots,
                                                     std::vector<SE3d> control);
  int64_t NumChunks() const { return (num_control_ + kChunkSize - 1) >> kChunkBits; }
  // Sets the knots, the count and the valid range; no chunk is built.
  void Allocate(const UniformKnots& knots, int64_t num_control);
  // Builds every chunk from `control` (all num_control_ of them), replacing any built before.
  void SetControl(absl::Span<const SE3d> control);
  // The chunk holding entry j (and segment j), built if it was not.
  const Chunk& ChunkFor(int64_t j) const {
    const int64_t c = j >> kChunkBits;
    const Chunk* chunk = chunks_[c].load(std::memory_order_acquire);
    return chunk != nullptr ? *chunk : BuildChunk(c);
  }
  static int64_t EntryIndex(int64_t j) { return (j & (kChunkSize - 1)) + 1; }
  const Chunk& BuildChunk(int64_t c) const;
  // Fills `chunk` c from control points given in increasing j by `control_at`.
  void FillChunk(int64_t c, absl::FunctionRef<SE3d(int64_t)> control_at, Chunk* chunk) const;
  const SE3d& Control(int64_t j) const { return ChunkFor(j).control[EntryIndex(j)]; }
  // The rotation step from control point j - 1 to j, as the increments hold it.
  double ControlStep(int64_t j) const { return ChunkFor(j).increments[EntryIndex(j)].theta; }
  // The segment of knot time t + fraction_ns; false outside the valid range.
  bool Segment(TimeNs t, double fraction_ns, spline_kernel::SegmentRef* ref) const;

  UniformKnots knots_;
  double max_rotation_step_rad_ = kMaxRotationStepRad;  // what the construction checked against
  int64_t num_control_ = 0;
  std::unique_ptr<std::atomic<Chunk*>[]> chunks_;  // null until built; owned
  mutable std::mutex build_mutex_;
  TimeRange range_;
  double inv_dt_s_ = 0.0;
  // The input; control points are interpolated from all but the last pose (as OpenVINS).
  std::vector<StampedPose> source_poses_;
  std::optional<SplineFitReport> fit_report_;
  SplineBuildNotes notes_;

  friend absl::Status FitSplineLeastSquares(const SplineFitOptions& options,
                                            BsplineSe3Trajectory* spline);
};

}  // namespace visim

#endif  // VISIM_TRAJECTORY_BSPLINE_SE3_H_
