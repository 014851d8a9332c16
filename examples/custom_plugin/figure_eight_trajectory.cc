// An example of a user plugin that lives outside visim's built-in set: a figure-eight
// trajectory with a constant yaw rate. It is registered by the one VISIM_REGISTER_PLUGIN line at
// the bottom; linking its cc_library (alwayslink = 1) into a simulator makes
// {"type": "figure_eight"} selectable from a scene's JSON. See README.md, "Adding a plugin".

#include <cmath>
#include <memory>

#include "Eigen/Geometry"
#include "absl/status/statusor.h"
#include "plugins/registry.h"
#include "trajectory/trajectory.h"

namespace visim_example {

struct FigureEightParams {
  double half_width_m = 3.0;    // x amplitude; the loop is half as wide in y
  double period_s = 20.0;       // time for one full figure eight
  double height_m = 1.5;        // constant z
  double yaw_rate_rad_s = 0.1;  // constant rotation about z
  double duration_s = 60.0;

  template <typename V>
  void Fields(V& v) {
    v("half_width_m", half_width_m, visim::Field().Positive().Doc("x amplitude [m]"));
    v("period_s", period_s, visim::Field().Positive());
    v("height_m", height_m);
    v("yaw_rate_rad_s", yaw_rate_rad_s);
    v("duration_s", duration_s, visim::Field().Positive().Max(visim::kMaxSeconds));
  }
};

// p(t) = (A sin(wt), A/2 sin(2wt), h); R(t) = Rz(yaw_rate * t). Closed-form derivatives.
class FigureEightTrajectory : public visim::Trajectory {
 public:
  using Params = FigureEightParams;

  static absl::StatusOr<std::unique_ptr<FigureEightTrajectory>> Create(const Params& params) {
    return std::unique_ptr<FigureEightTrajectory>(new FigureEightTrajectory(params));
  }

  visim::TimeRange valid_range() const override {
    return {0, visim::SecondsToNanos(params_.duration_s)};
  }

  bool Evaluate(visim::TimeNs t_ns, visim::Derivatives order,
                visim::Kinematics* out) const override {
    if (!valid_range().Contains(t_ns)) return false;
    const double t = visim::NanosToSeconds(t_ns);
    const double w = 2.0 * M_PI / params_.period_s;
    const double a = params_.half_width_m;
    const double s1 = std::sin(w * t), c1 = std::cos(w * t);
    const double s2 = std::sin(2 * w * t), c2 = std::cos(2 * w * t);
    out->R_GI = Eigen::AngleAxisd(params_.yaw_rate_rad_s * t, Eigen::Vector3d::UnitZ()).matrix();
    out->p_GI = {a * s1, 0.5 * a * s2, params_.height_m};
    if (order >= visim::Derivatives::kVelocity) {
      out->w_I = {0.0, 0.0, params_.yaw_rate_rad_s};
      out->v_G = {a * w * c1, a * w * c2, 0.0};
    }
    if (order >= visim::Derivatives::kAcceleration) {
      out->alpha_I.setZero();
      out->a_G = {-a * w * w * s1, -2.0 * a * w * w * s2, 0.0};
    }
    return true;
  }

 private:
  explicit FigureEightTrajectory(const Params& params) : params_(params) {}
  Params params_;
};

}  // namespace visim_example

VISIM_REGISTER_PLUGIN(visim::Trajectory, visim_example::FigureEightTrajectory, "figure_eight",
                      "example user plugin: figure-eight path with a constant yaw rate");
