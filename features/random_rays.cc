#include "features/random_rays.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "features/visibility.h"
#include "noise/random_stream.h"
#include "plugins/registry.h"

namespace visim {
namespace {

// Redraws allowed per point before a camera is declared unable to produce points.
constexpr int kMaxDrawsPerPoint = 1000;
// Smallest Z of a unit bearing accepted for a new point (about 84 degrees off axis).
constexpr double kMinBearingZ = 0.1;

}  // namespace

void RandomRaysParams::Validate(const std::string& path, ConfigErrors* errors) const {
  if (!(max_depth >= min_depth)) {
    errors->Add(JoinPath(path, "max_depth"),
                absl::StrCat("must be >= min_depth (", min_depth, "), got ", max_depth));
  }
}

absl::StatusOr<std::unique_ptr<RandomRaysGenerator>> RandomRaysGenerator::Create(
    const Params& params) {
  return std::unique_ptr<RandomRaysGenerator>(new RandomRaysGenerator(params));
}

namespace {

// Decides where one camera's stepping may stop once it is past the simulated span. A point drawn
// at a step lies within the generator's reach (VisibilityQuery::MaxRange at its max_depth) of the
// camera there, and the scene observes only points within the observer's reach (MaxRange at the
// camera's observed_max_depth); so a step farther than the sum of the two (plus twice the largest
// move between two steps) from every camera position of the span cannot add a point the span
// sees. Stepping stops at the first such step: what the trajectory draws after it (a later loop
// back into the span's area) is left out, as the random stream is sequential and would need every
// step in between.
class SpanReach {
 public:
  SpanReach(const TimeRange& simulated, TimeNs step, double range)
      : simulated_(simulated), step_(step), range_(range) {}

  // Feeds the camera position of each step, in order; false once stepping can stop.
  bool Continue(TimeNs t, const Eigen::Vector3d& p_GC) {
    if (simulated_.end < simulated_.begin || !std::isfinite(range_)) return true;
    // The steps bracketing the span are samples of it too (the span's own ends lie between them).
    if (t + step_ > simulated_.begin && t - step_ < simulated_.end) {
      if (!samples_.empty()) max_move_ = std::max(max_move_, (p_GC - samples_.back()).norm());
      samples_.push_back(p_GC);
      return true;
    }
    if (t <= simulated_.begin) return true;
    const double reach = range_ + 2.0 * max_move_;
    for (const Eigen::Vector3d& p : samples_) {
      if ((p - p_GC).squaredNorm() <= reach * reach) return true;
    }
    return false;
  }

 private:
  TimeRange simulated_;
  TimeNs step_;
  double range_;
  std::vector<Eigen::Vector3d> samples_;
  double max_move_ = 0.0;
};

// A usable ray: the lens unprojects the pixel, and the bearing is within about 84 degrees of
// the optical axis.
bool UsableRay(bool unprojected, const Eigen::Vector3d& bearing) {
  return unprojected && bearing.z() >= kMinBearingZ * bearing.norm();
}

// One step's new points drawn at once. The per-point order of the stream is u, v (again while
// the ray is unusable), depth; Draw assumes no redraw, which holds for nearly every pixel of a
// lens's own image.
struct RayBatch {
  std::vector<Eigen::Vector2d> pixels;
  std::vector<double> depths;
  std::vector<Eigen::Vector3d> bearings;
  std::vector<uint8_t> valid;
  // Steps drawn as a batch, and steps whose batch had an unusable ray (then drawn point by
  // point). Where fallbacks are common (a wide fisheye's image has many unusable pixels), the
  // batch is given up: it would be drawn twice for nothing.
  int batched = 0;
  int fallbacks = 0;

  // True with bearings[0..n) and depths[0..n) when all n rays are usable; else `random` is as
  // it was on entry.
  bool Draw(int n, double width, double height, const RandomRaysParams& params,
            const CameraModel& camera, RandomStream* random) {
    if (fallbacks >= 8 && fallbacks * 4 > batched) return false;
    const RandomStream start = *random;
    pixels.resize(n);
    depths.resize(n);
    bearings.resize(n);
    valid.resize(n);
    for (int j = 0; j < n; ++j) {
      const double u = random->Uniform(0.0, width);
      const double v = random->Uniform(0.0, height);
      pixels[j] = Eigen::Vector2d(u, v);
      depths[j] = random->Uniform(params.min_depth, params.max_depth);
    }
    camera.UnprojectBatch(pixels, bearings.data(), valid.data());
    for (int j = 0; j < n; ++j) {
      if (!UsableRay(valid[j], bearings[j])) {
        *random = start;
        ++fallbacks;
        return false;
      }
    }
    ++batched;
    return true;
  }
};

}  // namespace

absl::StatusOr<FeatureMap> RandomRaysGenerator::Generate(
    const MapGenerationContext& context) const {
  VISIM_CHECK(context.trajectory != nullptr);
  FeatureMap map(params_.cell_size);
  RandomStream random(context.seed, "feature_map/random_rays");
  const TimeRange range = context.trajectory->valid_range();
  const TimeNs step = SecondsToNanos(params_.step_s);
  if (step <= 0) return absl::InvalidArgumentError("random_rays step_s rounds to 0 ns");
  uint64_t next_id = 0;
  for (size_t c = 0; c < context.cameras.size(); ++c) {
    const MapGenerationCamera& cam = context.cameras[c];
    VISIM_CHECK(cam.camera != nullptr);
    VISIM_CHECK(cam.field_of_view == nullptr || &cam.field_of_view->camera() == cam.camera);
    const VisibilityLimits limits{0.1, params_.max_depth};
    VisibilityQuery query = cam.field_of_view != nullptr
                                ? VisibilityQuery(*cam.field_of_view, limits)
                                : VisibilityQuery(cam.camera, limits);
    // MaxRange scales with the depth limit.
    const double observed_range = query.MaxRange() * (cam.observed_max_depth / params_.max_depth);
    const TimeRange whole{0, -1};
    SpanReach span(params_.extent == "simulated" ? context.simulated : whole, step,
                   query.MaxRange() + observed_range);
    const double width = cam.camera->width(), height = cam.camera->height();
    RayBatch batch;
    Kinematics k;
    // Knot-like integer stepping: t_k = begin + k * step, never an accumulated sum.
    for (int64_t i = 0;; ++i) {
      const TimeNs t = range.begin + i * step;
      if (t > range.end || !context.trajectory->Evaluate(t, Derivatives::kPose, &k)) break;
      const Eigen::Matrix3d R_GC = k.R_GI * cam.R_IC;
      const Eigen::Vector3d p_GC = k.p_GI + k.R_GI * cam.p_IC;
      if (!span.Continue(t, p_GC)) break;
      const int visible =
          static_cast<int>(query.CountVisibleUpTo(map, R_GC, p_GC, params_.num_pts));
      const int needed = params_.num_pts - visible;
      // Fast path: draw every new point's u, v and depth as if no pixel were redrawn, and
      // unproject them as one batch (the lens's lanes). If any pixel would have been redrawn, the
      // stream goes back and the step is drawn one point at a time, so the map is the same.
      if (needed > 0 && batch.Draw(needed, width, height, params_, *cam.camera, &random)) {
        for (int j = 0; j < needed; ++j) {
          const Eigen::Vector3d p_C = batch.bearings[j] * (batch.depths[j] / batch.bearings[j].z());
          VISIM_RETURN_IF_ERROR(map.Add(next_id++, R_GC * p_C + p_GC));
        }
      } else {
        for (int added = 0; added < needed; ++added) {
          Eigen::Vector3d bearing;
          for (int draws = 0;; ++draws) {
            if (draws == kMaxDrawsPerPoint) {
              return absl::FailedPreconditionError(absl::StrCat(
                  "random_rays: camera ", c, " (cameras.cameras[", c,
                  "].model) gave no usable "
                  "ray in ",
                  kMaxDrawsPerPoint,
                  " random pixels of its image: check that "
                  "model's intrinsics and distortion (its lens cannot unproject its own image)"));
            }
            const double u = random.Uniform(0.0, width);
            const double v = random.Uniform(0.0, height);
            if (UsableRay(cam.camera->Unproject(Eigen::Vector2d(u, v), &bearing), bearing)) break;
          }
          const double depth = random.Uniform(params_.min_depth, params_.max_depth);
          const Eigen::Vector3d p_C = bearing * (depth / bearing.z());
          VISIM_RETURN_IF_ERROR(map.Add(next_id++, R_GC * p_C + p_GC));
        }
      }
      if (map.size() > kMaxMapPoints) {
        return absl::InvalidArgumentError(absl::StrCat(
            "random_rays: the map grew beyond ", kMaxMapPoints, " points (about ",
            kMaxMapPoints * kBytesPerMapPoint / 1e9, " GB) at ", NanosToSeconds(t - range.begin),
            " s of ", NanosToSeconds(range.end - range.begin),
            " s: lower num_pts, raise step_s or shorten the trajectory"));
      }
    }
  }
  return map;
}

}  // namespace visim

VISIM_REGISTER_PLUGIN(visim::FeatureMapGenerator, visim::RandomRaysGenerator, "random_rays",
                      "OpenVINS's map: points on random pixel rays wherever a camera sees too few");
