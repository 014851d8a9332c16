#ifndef VISIM_TRAJECTORY_BSPLINE_SPLIT_H_
#define VISIM_TRAJECTORY_BSPLINE_SPLIT_H_

// A split SO(3) x R^3 uniform B-spline of order K = 4, 5 or 6 (degree K-1):
//   R(u) = R_a prod_{j=1}^{K-1} exp(Bc_j(u) d_j),  d_j = log(R_{a+j-1}^T R_{a+j}),
//   p(u) = sum_{j=0}^{K-1} B_j(u) p_{a+j},
// with a = s - K + 1 for segment s. Control point j belongs to time t_0 + j dt (its Greville
// abscissa), so the knots are shifted by K/2 spacings (half a spacing for odd K); the spline is
// then centred on the data for every order. Rotation logs are precomputed; derivatives come from
// the O(K) recursion of Sommer et al. 2020.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "plugins/params.h"
#include "trajectory/control_points.h"
#include "trajectory/lie.h"
#include "trajectory/pose_file.h"
#include "trajectory/spline_input.h"
#include "trajectory/trajectory.h"
#include "trajectory/uniform_knots.h"

namespace visim {

struct BsplineSplitParams {
  SplineInputParams input;
  int order = 4;

  template <typename V>
  void Fields(V& v) {
    input.Fields(v);
    v("order", order, Field().Range(4, 6).Doc("spline order K (degree K-1)"));
  }
};

class BsplineSplitTrajectory : public Trajectory {
 public:
  using Params = BsplineSplitParams;

  static absl::StatusOr<std::unique_ptr<BsplineSplitTrajectory>> Create(const Params& params);
  // Control points at the knots of ChooseKnots (rotation slerp, position linear between the
  // bracketing poses).
  static absl::StatusOr<std::unique_ptr<BsplineSplitTrajectory>> FromPoses(
      std::vector<StampedPose> poses, int order, const SplineSourceOptions& options);
  static absl::StatusOr<std::unique_ptr<BsplineSplitTrajectory>> FromPoses(
      std::vector<StampedPose> poses, int order, std::optional<double> knot_spacing_s = {});
  // Control point j at time knots.origin + j spacing. InvalidArgument for fewer than `order`
  // points, an order outside 4..6, or a rotation step above `max_rotation_step_rad`.
  static absl::StatusOr<std::unique_ptr<BsplineSplitTrajectory>> FromControlPoints(
      int order, const UniformKnots& knots, std::vector<SE3d> control_points,
      double max_rotation_step_rad = kMaxRotationStepRad);

  virtual int order() const = 0;
  // Evaluation at t + fraction_ns (fraction in [0, 1)), for data off the nanosecond grid.
  virtual bool EvaluateAt(TimeNs t, double fraction_ns, Derivatives order,
                          Kinematics* out) const = 0;
  const UniformKnots& knots() const { return knots_; }
  const std::vector<SE3d>& control_points() const { return control_; }
  TimeRange valid_range() const override { return range_; }
  absl::Span<const StampedPose> SourcePoses() const override { return source_poses_; }
  std::vector<StampedPose> ControlPoses() const override;
  std::optional<double> ControlRotationBoundRad() const override { return max_rotation_step_rad_; }
  nlohmann::json BuildReport() const override { return notes_.ToJson(); }

 protected:
  BsplineSplitTrajectory() = default;
  UniformKnots knots_;
  std::vector<SE3d> control_;
  TimeRange range_;
  std::vector<StampedPose> source_poses_;
  SplineBuildNotes notes_;
  double max_rotation_step_rad_ = kMaxRotationStepRad;  // what the construction checked against
};

}  // namespace visim

#endif  // VISIM_TRAJECTORY_BSPLINE_SPLIT_H_
