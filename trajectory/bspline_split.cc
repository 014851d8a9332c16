#include "trajectory/bspline_split.h"

#include <cmath>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "base/status_macros.h"
#include "plugins/registry.h"
#include "trajectory/control_points.h"
#include "trajectory/spline_basis.h"

namespace visim {
namespace {

// ceil / floor of origin + (m * num) / (2 den) for the half-spacing knot grid.
TimeNs HalfSpacingCeil(const UniformKnots& k, int64_t m) {
  const __int128 n = static_cast<__int128>(m) * k.numerator();
  const __int128 d = 2 * static_cast<__int128>(k.denominator());
  __int128 q = n / d;
  if (n % d != 0 && n > 0) ++q;
  return k.origin() + static_cast<TimeNs>(q);
}
TimeNs HalfSpacingFloor(const UniformKnots& k, int64_t m) {
  const __int128 n = static_cast<__int128>(m) * k.numerator();
  const __int128 d = 2 * static_cast<__int128>(k.denominator());
  __int128 q = n / d;
  if (n % d != 0 && n < 0) --q;
  return k.origin() + static_cast<TimeNs>(q);
}

template <int K>
class SplitSpline final : public BsplineSplitTrajectory {
 public:
  using Basis = SplineBasis<K>;

  SplitSpline(const UniformKnots& knots, std::vector<SE3d> control) {
    knots_ = knots;
    control_ = std::move(control);
    const int64_t m = static_cast<int64_t>(control_.size());
    rot_increments_.assign(control_.size(), Eigen::Vector3d::Zero());
    for (int64_t j = 1; j < m; ++j) {
      rot_increments_[j] = LogSO3(control_[j - 1].R.transpose() * control_[j].R);
    }
    // Segment s covers x = (t - origin) / dt + K/2 in [s, s+1); valid s from K-1 to M-1.
    range_.begin = HalfSpacingCeil(knots_, 2 * (K - 1) - K);
    range_.end = HalfSpacingFloor(knots_, 2 * m - K);
    inv_dt_s_ = 1.0 / knots_.spacing_s();
  }

  int order() const override { return K; }

  bool Evaluate(TimeNs t, Derivatives order, Kinematics* out) const override {
    return EvaluateInline(t, 0.0, order, out);
  }
  bool EvaluateAt(TimeNs t, double fraction_ns, Derivatives order, Kinematics* out) const override {
    return EvaluateInline(t, fraction_ns, order, out);
  }
  bool EvaluateSorted(absl::Span<const TimeNs> times, Derivatives order,
                      Kinematics* out) const override {
    for (size_t i = 0; i < times.size(); ++i) {
      if (!EvaluateInline(times[i], 0.0, order, &out[i])) return false;
    }
    return true;
  }

 private:
  bool EvaluateInline(TimeNs t, double fraction_ns, Derivatives order, Kinematics* out) const {
    int64_t s;
    double u;
    knots_.Locate(t, fraction_ns, K, &s, &u);
    const int64_t m = static_cast<int64_t>(control_.size());
    if (s < K - 1 || s > m) return false;
    if (s == m) {
      if (u > 0.0) return false;
      s = m - 1;  // exactly at the end of the last segment
      u = 1.0;
    }
    const int64_t a = s - K + 1;
    typename Basis::Vector b, db, ddb, c, dc, ddc;
    const bool need_velocity = order != Derivatives::kPose;
    const bool need_acceleration = order == Derivatives::kAcceleration;
    Basis::Evaluate(Basis::Blending(), u, &b, need_velocity ? &db : nullptr,
                    need_acceleration ? &ddb : nullptr);
    Basis::Evaluate(Basis::Cumulative(), u, &c, need_velocity ? &dc : nullptr,
                    need_acceleration ? &ddc : nullptr);

    Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = p, acc = p;
    for (int j = 0; j < K; ++j) p += b[j] * control_[a + j].p;
    Eigen::Matrix3d R = control_[a].R;
    Eigen::Vector3d w = Eigen::Vector3d::Zero(), alpha = w;
    for (int j = 1; j < K; ++j) {
      const Eigen::Vector3d& d = rot_increments_[a + j];
      const Eigen::Matrix3d A = ExpSO3(c[j] * d);
      R = R * A;
      if (need_velocity) {
        // w_j = A^T w_{j-1} + c_j' d;  alpha_j = A^T alpha_{j-1} + c_j'' d + w_j x (c_j' d).
        const Eigen::Vector3d rate = (dc[j] * inv_dt_s_) * d;
        w = A.transpose() * w + rate;
        if (need_acceleration) {
          alpha = A.transpose() * alpha + (ddc[j] * inv_dt_s_ * inv_dt_s_) * d + w.cross(rate);
        }
      }
    }
    out->R_GI = R;
    out->p_GI = p;
    if (!need_velocity) return true;
    for (int j = 0; j < K; ++j) v += db[j] * control_[a + j].p;
    out->w_I = w;
    out->v_G = inv_dt_s_ * v;
    if (!need_acceleration) return true;
    for (int j = 0; j < K; ++j) acc += ddb[j] * control_[a + j].p;
    out->alpha_I = alpha;
    out->a_G = (inv_dt_s_ * inv_dt_s_) * acc;
    return true;
  }

  std::vector<Eigen::Vector3d> rot_increments_;  // [j]: log(R_{j-1}^T R_j)
  double inv_dt_s_ = 0.0;
};

}  // namespace

absl::StatusOr<std::unique_ptr<BsplineSplitTrajectory>> BsplineSplitTrajectory::Create(
    const Params& params) {
  SplineBuildNotes file_notes;
  VISIM_ASSIGN_OR_RETURN(std::vector<StampedPose> poses,
                         ReadSplineInput(params.input, static_cast<size_t>(params.order),
                                         absl::StrCat("an order-", params.order,
                                                      " spline needs as many control points"),
                                         &file_notes));
  VISIM_ASSIGN_OR_RETURN(auto spline,
                         FromPoses(std::move(poses), params.order, params.input.SourceOptions()));
  spline->notes_.MergeFileNotes(file_notes);
  return spline;
}

absl::StatusOr<std::unique_ptr<BsplineSplitTrajectory>> BsplineSplitTrajectory::FromPoses(
    std::vector<StampedPose> poses, int order, std::optional<double> knot_spacing_s) {
  SplineSourceOptions options;
  options.knot_spacing_s = knot_spacing_s;
  return FromPoses(std::move(poses), order, options);
}

absl::StatusOr<std::unique_ptr<BsplineSplitTrajectory>> BsplineSplitTrajectory::FromPoses(
    std::vector<StampedPose> poses, int order, const SplineSourceOptions& options) {
  SplineBuildNotes notes;
  VISIM_ASSIGN_OR_RETURN(const UniformKnots knots, KnotsForPoses(poses, options, 1, &notes));
  std::vector<SE3d> control =
      SampleControlPoints(poses, knots, PoseInterpolation::kSplit, /*include_last_pose=*/true);
  if (control.size() < static_cast<size_t>(order)) {
    return AtSource(options.source,
                    absl::InvalidArgumentError(absl::StrFormat(
                        "too few poses for an order-%d spline: %d poses over %.6f s give %d "
                        "control points at a spacing of %.6f s; %d are needed (give more poses "
                        "or a smaller knot_spacing_s)",
                        order, poses.size(), NanosToSeconds(poses.back().t - poses.front().t),
                        control.size(), knots.spacing_s(), order)));
  }
  VISIM_RETURN_IF_ERROR(CheckControlRotationSteps(control, knots, options.max_rotation_step_rad,
                                                  options.source, poses));
  VISIM_ASSIGN_OR_RETURN(auto spline, FromControlPoints(order, knots, std::move(control),
                                                        options.max_rotation_step_rad));
  spline->notes_ = std::move(notes);
  spline->source_poses_ = std::move(poses);
  return spline;
}

absl::StatusOr<std::unique_ptr<BsplineSplitTrajectory>> BsplineSplitTrajectory::FromControlPoints(
    int order, const UniformKnots& knots, std::vector<SE3d> control_points,
    double max_rotation_step_rad) {
  if (order < 4 || order > 6) {
    return absl::InvalidArgumentError(absl::StrCat("spline order must be 4, 5 or 6, got ", order));
  }
  if (control_points.size() < static_cast<size_t>(order)) {
    return absl::InvalidArgumentError(absl::StrCat("an order-", order, " spline needs at least ",
                                                   order, " control points, got ",
                                                   control_points.size()));
  }
  VISIM_RETURN_IF_ERROR(
      CheckControlRotationSteps(control_points, knots, max_rotation_step_rad, "", {}));
  std::unique_ptr<BsplineSplitTrajectory> spline;
  switch (order) {
    case 4:
      spline.reset(new SplitSpline<4>(knots, std::move(control_points)));
      break;
    case 5:
      spline.reset(new SplitSpline<5>(knots, std::move(control_points)));
      break;
    default:
      spline.reset(new SplitSpline<6>(knots, std::move(control_points)));
  }
  spline->max_rotation_step_rad_ = max_rotation_step_rad;
  return spline;
}

std::vector<StampedPose> BsplineSplitTrajectory::ControlPoses() const {
  return StampedControlPoses(knots_, control_);
}

}  // namespace visim

VISIM_REGISTER_PLUGIN(visim::Trajectory, visim::BsplineSplitTrajectory, "bspline_split",
                      "split SO(3) x R^3 uniform B-spline of order 4 to 6 through a pose file");
