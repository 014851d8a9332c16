#include "trajectory/bspline_se3.h"

#include <cmath>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "base/status_macros.h"
#include "plugins/registry.h"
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
  SplineBuildNotes notes;
  const bool coarser_default = options.fit == SplineFit::kLeastSquares &&
                               options.knot_spacing_s.rule == KnotSpacingChoice::Rule::kMeanFloored;
  VISIM_ASSIGN_OR_RETURN(
      UniformKnots knots,
      KnotsForPoses(poses, options,
                    coarser_default ? SplineFitOptions::kLeastSquaresKnotMultiple : 1, &notes));
  // OpenVINS builds its pose table without the last input row; keep that for compatibility.
  const absl::Span<const StampedPose> table(poses.data(), poses.size() - 1);
  std::vector<SE3d> control = SampleControlPoints(table, knots, PoseInterpolation::kSE3, false);
  if (coarser_default &&
      !CheckControlRotationSteps(control, knots, options.max_rotation_step_rad, "", {}).ok()) {
    // The coarser default knots would alias a fast turn that the poses themselves resolve (they
    // passed the step check): fall back to the pose spacing rather than refuse a good file.
    const double coarse_s = knots.spacing_s();
    notes = SplineBuildNotes();
    VISIM_ASSIGN_OR_RETURN(knots, KnotsForPoses(poses, options, 1, &notes));
    notes.warnings.push_back(absl::StrFormat(
        "%sleast squares: knots at %.6f s would put more than the rotation bound between control "
        "points; using the pose spacing %.6f s instead (set knot_spacing_s to choose)",
        options.source.empty() ? "" : options.source + ": ", coarse_s, knots.spacing_s()));
    control = SampleControlPoints(table, knots, PoseInterpolation::kSE3, false);
  }
  if (control.size() < static_cast<size_t>(kMinControlPoints)) {
    return AtSource(
        options.source,
        absl::InvalidArgumentError(absl::StrFormat(
            "too few poses for a cubic spline: %d poses over %.6f s give %d control points at a "
            "spacing of %.6f s; %s (give more poses or a smaller knot_spacing_s)",
            poses.size(), NanosToSeconds(poses.back().t - poses.front().t), control.size(),
            knots.spacing_s(), kMinPosesReason)));
  }
  VISIM_RETURN_IF_ERROR(CheckControlRotationSteps(control, knots, options.max_rotation_step_rad,
                                                  options.source, poses));
  VISIM_ASSIGN_OR_RETURN(
      auto spline, FromControlPoints(knots, std::move(control), options.max_rotation_step_rad));
  spline->notes_ = std::move(notes);
  spline->source_poses_ = std::move(poses);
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
  std::unique_ptr<BsplineSe3Trajectory> spline(new BsplineSe3Trajectory());
  spline->knots_ = knots;
  spline->control_ = std::move(control_points);
  spline->Precompute();
  return spline;
}

void BsplineSe3Trajectory::Precompute() {
  const int64_t m = static_cast<int64_t>(control_.size());
  increments_.assign(control_.size(), Increment());
  for (int64_t j = 1; j < m; ++j) {
    const Vector6d xi = LogSE3(control_[j - 1].inverse() * control_[j]);
    Increment& inc = increments_[j];
    inc.w = xi.head<3>();
    inc.v = xi.tail<3>();
    inc.w_x_v = inc.w.cross(inc.v);
    inc.w_x_w_x_v = inc.w.cross(inc.w_x_v);
    inc.theta = inc.w.norm();
  }
  range_.begin = knots_.KnotCeil(2);
  range_.end = knots_.KnotFloor(m - 2);
  inv_dt_s_ = 1.0 / knots_.spacing_s();
}

SE3d BsplineSe3Trajectory::ScaledExp(const Increment& inc, double beta) const {
  // exp(beta [w; v]) with R = I + s1 W + s2 W^2 and p = beta v + s2 (w x v) + s3 w x (w x v),
  // s1 = beta sin(phi)/phi, s2 = beta^2 (1 - cos phi)/phi^2, s3 = beta^3 (phi - sin phi)/phi^3.
  const double phi = beta * inc.theta;
  double sin_over, one_minus_cos_over, t_minus_sin_over;
  if (phi < 1e-4) {
    const double p2 = phi * phi;
    sin_over = 1.0 - p2 / 6.0 * (1.0 - p2 / 20.0);
    one_minus_cos_over = 0.5 - p2 / 24.0 * (1.0 - p2 / 30.0);
    t_minus_sin_over = 1.0 / 6.0 - p2 / 120.0 + p2 * p2 / 5040.0;
  } else {
    const double s = std::sin(phi), c = std::cos(phi);
    const double p2 = phi * phi;
    sin_over = s / phi;
    // 1 - cos without cancellation on both sides of pi/2.
    one_minus_cos_over = (c > 0.0 ? s * s / (1.0 + c) : 1.0 - c) / p2;
    t_minus_sin_over = phi < 0.05
                           ? 1.0 / 6.0 - p2 / 120.0 + p2 * p2 / 5040.0 - p2 * p2 * p2 / 362880.0
                           : (phi - s) / (p2 * phi);
  }
  const double s1 = beta * sin_over;
  const double s2 = beta * beta * one_minus_cos_over;
  const double s3 = beta * beta * beta * t_minus_sin_over;
  const Eigen::Vector3d& w = inc.w;
  // W^2 = w w^T - |w|^2 I.
  const double theta2 = inc.theta * inc.theta;
  SE3d out;
  out.R(0, 0) = 1.0 + s2 * (w.x() * w.x() - theta2);
  out.R(1, 1) = 1.0 + s2 * (w.y() * w.y() - theta2);
  out.R(2, 2) = 1.0 + s2 * (w.z() * w.z() - theta2);
  const double xy = s2 * w.x() * w.y(), xz = s2 * w.x() * w.z(), yz = s2 * w.y() * w.z();
  out.R(0, 1) = xy - s1 * w.z();
  out.R(1, 0) = xy + s1 * w.z();
  out.R(0, 2) = xz + s1 * w.y();
  out.R(2, 0) = xz - s1 * w.y();
  out.R(1, 2) = yz - s1 * w.x();
  out.R(2, 1) = yz + s1 * w.x();
  out.p = beta * inc.v + s2 * inc.w_x_v + s3 * inc.w_x_w_x_v;
  return out;
}

bool BsplineSe3Trajectory::EvaluateAt(TimeNs t, double fraction_ns, Derivatives order,
                                      Kinematics* out) const {
  int64_t i;
  double u;
  knots_.Locate(t, fraction_ns, 0, &i, &u);
  // Valid from knot 2 (as OpenVINS) to knot M-2 inclusive, decided exactly on the knot index.
  const int64_t last_segment = static_cast<int64_t>(control_.size()) - 3;
  if (i < 2 || i > last_segment + 1) return false;
  if (i > last_segment) {
    if (u > 0.0) return false;
    i = last_segment;  // exactly at the last knot: the end of the last segment
    u = 1.0;
  }
  const double u2 = u * u, u3 = u2 * u;
  constexpr double kSixth = 1.0 / 6.0;
  const double b0 = kSixth * (5.0 + 3.0 * u - 3.0 * u2 + u3);
  const double b1 = kSixth * (1.0 + 3.0 * u + 3.0 * u2 - 2.0 * u3);
  const double b2 = kSixth * u3;
  const Increment& inc0 = increments_[i];
  const Increment& inc1 = increments_[i + 1];
  const Increment& inc2 = increments_[i + 2];
  const SE3d A0 = ScaledExp(inc0, b0);
  const SE3d A1 = ScaledExp(inc1, b1);
  const SE3d A2 = ScaledExp(inc2, b2);
  const SE3d T = control_[i - 1] * A0 * A1 * A2;
  out->R_GI = T.R;
  out->p_GI = T.p;
  if (order == Derivatives::kPose) return true;

  // Body twist xi = T^-1 dT/dt = [w_I; R^T v_G], accumulated one factor at a time:
  // xi_j = Ad(A_j^-1) xi_{j-1} + b_j' W_j.
  const double d0 = kSixth * inv_dt_s_ * (3.0 - 6.0 * u + 3.0 * u2);
  const double d1 = kSixth * inv_dt_s_ * (3.0 + 6.0 * u - 6.0 * u2);
  const double d2 = kSixth * inv_dt_s_ * (3.0 * u2);
  const auto apply_inverse_rotation_part = [](const SE3d& A, const Eigen::Vector3d& w,
                                              const Eigen::Vector3d& v, Eigen::Vector3d* w_out,
                                              Eigen::Vector3d* v_out) {
    // Ad(A^-1) [w; v] = [R^T w; R^T (v - p x w)]
    *w_out = A.R.transpose() * w;
    *v_out = A.R.transpose() * (v - A.p.cross(w));
  };
  Eigen::Vector3d w = d0 * inc0.w, v = d0 * inc0.v;
  Eigen::Vector3d w1, v1, w2, v2;
  apply_inverse_rotation_part(A1, w, v, &w1, &v1);
  w1 += d1 * inc1.w;
  v1 += d1 * inc1.v;
  apply_inverse_rotation_part(A2, w1, v1, &w2, &v2);
  w2 += d2 * inc2.w;
  v2 += d2 * inc2.v;
  out->w_I = w2;
  out->v_G = T.R * v2;
  if (order == Derivatives::kVelocity) return true;

  // d/dt xi_j = Ad(A_j^-1) d/dt xi_{j-1} + b_j'' W_j + [xi_j, b_j' W_j].
  const double inv_dt2 = inv_dt_s_ * inv_dt_s_;
  const double dd0 = kSixth * inv_dt2 * (-6.0 + 6.0 * u);
  const double dd1 = kSixth * inv_dt2 * (6.0 - 12.0 * u);
  const double dd2 = kSixth * inv_dt2 * (6.0 * u);
  const auto bracket_add = [](const Eigen::Vector3d& xw, const Eigen::Vector3d& xv, double d,
                              const Increment& inc, Eigen::Vector3d* aw, Eigen::Vector3d* av) {
    // [xi, d W] = [xw x (d w); xw x (d v) + xv x (d w)]
    *aw += d * xw.cross(inc.w);
    *av += d * (xw.cross(inc.v) + xv.cross(inc.w));
  };
  Eigen::Vector3d aw = dd0 * inc0.w, av = dd0 * inc0.v;
  Eigen::Vector3d aw1, av1, aw2, av2;
  apply_inverse_rotation_part(A1, aw, av, &aw1, &av1);
  aw1 += dd1 * inc1.w;
  av1 += dd1 * inc1.v;
  bracket_add(w1, v1, d1, inc1, &aw1, &av1);
  apply_inverse_rotation_part(A2, aw1, av1, &aw2, &av2);
  aw2 += dd2 * inc2.w;
  av2 += dd2 * inc2.v;
  bracket_add(w2, v2, d2, inc2, &aw2, &av2);
  out->alpha_I = aw2;
  // p' = R nu, so p'' = R (w x nu + nu').
  out->a_G = T.R * (w2.cross(v2) + av2);
  return true;
}

bool BsplineSe3Trajectory::EvaluateSorted(absl::Span<const TimeNs> times, Derivatives order,
                                          Kinematics* out) const {
  // The segment lookup is O(1) and the logs are precomputed, so a sorted run needs no state; this
  // just avoids one virtual call per element.
  for (size_t k = 0; k < times.size(); ++k) {
    if (!EvaluateAt(times[k], 0.0, order, &out[k])) return false;
  }
  return true;
}

std::vector<StampedPose> BsplineSe3Trajectory::ControlPoses() const {
  return StampedControlPoses(knots_, control_);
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
