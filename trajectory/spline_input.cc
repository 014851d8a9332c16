#include "trajectory/spline_input.h"

#include "absl/strings/str_format.h"
#include "base/status_macros.h"

namespace visim {

void ParamCodec<KnotSpacingChoice>::Read(const nlohmann::json& j, const std::string& path,
                                         const Field& field, KnotSpacingChoice* out,
                                         ConfigErrors* errors) {
  if (j.is_null()) {
    *out = KnotSpacingChoice();
    return;
  }
  if (j.is_string()) {
    if (j.get<std::string>() != "auto") {
      errors->Add(path, absl::StrCat("expected a number of seconds or \"auto\", got ", j.dump()));
      return;
    }
    *out = KnotSpacingChoice::Median();
    return;
  }
  double seconds = 0.0;
  const size_t before = errors->size();
  ParamCodec<double>::Read(j, path, field, &seconds, errors);
  if (errors->size() == before) *out = KnotSpacingChoice(seconds);
}

nlohmann::json ParamCodec<KnotSpacingChoice>::Write(const KnotSpacingChoice& v) {
  switch (v.rule) {
    case KnotSpacingChoice::Rule::kFixed:
      return v.fixed_s;
    case KnotSpacingChoice::Rule::kMedian:
      return "auto";
    default:
      return nullptr;
  }
}

void SplineBuildNotes::Describe(absl::Span<const StampedPose> poses, const UniformKnots& knots) {
  knot_spacing_s = knots.spacing_s();
  input_spacing = MeasureInputSpacing(poses);
  if (input_spacing.irregular()) {
    std::string warning = input_spacing.Warning(source);
    // OpenVINS's default spacing is the mean, which a gap stretches: say how far.
    constexpr double kStretched = 2.0;
    if (knot_choice.rule == KnotSpacingChoice::Rule::kMeanFloored &&
        knot_spacing_s > kStretched * input_spacing.median_s) {
      absl::StrAppendFormat(&warning,
                            "; the default knot spacing, the mean %.6f s, is %.1f times the median "
                            "(\"knot_spacing_s\": \"auto\" takes the median)",
                            knot_spacing_s, knot_spacing_s / input_spacing.median_s);
    }
    warnings.push_back(std::move(warning));
  }
  // Knots much finer than the poses have no data between them: an interpolated spline then
  // follows the poses' piecewise-geodesic interpolation, its acceleration a spike at each pose
  // that an IMU sampling slower than the knots misses.
  constexpr double kFinerThanPoses = 4.0;
  if (knot_spacing_s * kFinerThanPoses < input_spacing.median_s) {
    warnings.push_back(absl::StrFormat(
        "%sknots every %g s are %.0f times finer than the poses (a median %.6f s apart): "
        "between poses the spline has no data, and the motion it makes up there (straight "
        "lines with an acceleration spike at each pose, for the interpolated fit) is not the "
        "recording's; use a knot spacing near the poses' (\"auto\")",
        source.empty() ? "" : source + ": ", knot_spacing_s,
        input_spacing.median_s / knot_spacing_s, input_spacing.median_s));
  }
}

void SplineBuildNotes::MergeFileNotes(const SplineBuildNotes& file) {
  pose_file = file.pose_file;
  warnings.insert(warnings.begin(), file.warnings.begin(), file.warnings.end());
}

SplineSourceOptions SplineInputParams::SourceOptions() const {
  SplineSourceOptions options;
  options.knot_spacing_s = knot_spacing_s;
  options.max_rotation_step_rad = max_rotation_step_deg * M_PI / 180.0;
  options.source = file;
  return options;
}

nlohmann::json SplineBuildNotes::ToJson() const {
  return {
      {"knot_spacing_s", knot_spacing_s},
      {"knot_spacing_rule", knot_choice.RuleName()},
      {"input_spacing",
       {{"median_s", input_spacing.median_s},
        {"min_s", input_spacing.min_s},
        {"max_s", input_spacing.max_s},
        {"intervals", input_spacing.intervals},
        {"irregular_intervals", input_spacing.irregular_intervals}}},
      {"quaternions_renormalised", pose_file.renormalised_count},
      {"worst_quaternion_norm_error", pose_file.worst_norm_error},
      {"warnings", warnings},
  };
}

absl::StatusOr<std::vector<StampedPose>> ReadSplineInput(const SplineInputParams& params,
                                                         size_t min_poses, const std::string& why,
                                                         SplineBuildNotes* notes) {
  PoseFileOptions options;
  options.min_poses = min_poses;
  options.min_poses_reason = why;
  options.quaternion_norm_tolerance = params.quaternion_norm_tolerance;
  notes->source = params.file;
  notes->knot_choice = params.knot_spacing_s;
  VISIM_ASSIGN_OR_RETURN(std::vector<StampedPose> poses,
                         ReadPoseFile(params.file, params.format, options, &notes->pose_file));
  if (notes->pose_file.renormalised_count > 0) {
    notes->warnings.push_back(NormalisedQuaternionsWarning(params.file, notes->pose_file));
  }
  return poses;
}

absl::Status AtSource(const std::string& source, const absl::Status& status) {
  if (source.empty() || status.ok()) return status;
  return absl::Status(status.code(), absl::StrCat(source, ": ", status.message()));
}

absl::StatusOr<UniformKnots> KnotsForPoses(absl::Span<const StampedPose> poses,
                                           const SplineSourceOptions& options,
                                           int64_t default_multiple, SplineBuildNotes* notes) {
  VISIM_RETURN_IF_ERROR(
      CheckPoseRotationSteps(poses, options.max_rotation_step_rad, options.source));
  absl::StatusOr<UniformKnots> knots = ChooseKnots(poses, options.knot_spacing_s);
  if (!knots.ok()) return AtSource(options.source, knots.status());
  if (options.knot_spacing_s.rule == KnotSpacingChoice::Rule::kMeanFloored &&
      default_multiple != 1) {
    *knots =
        UniformKnots(knots->origin(), knots->numerator() * default_multiple, knots->denominator());
  }
  notes->source = options.source;
  notes->knot_choice = options.knot_spacing_s;
  notes->Describe(poses, *knots);
  const int64_t control_points = SampledControlPointCount(poses, *knots);
  if (control_points > kMaxSplineControlPoints) {
    return AtSource(
        options.source,
        absl::InvalidArgumentError(absl::StrFormat(
            "knots every %g s over %.6f s make %d control points, more than the %d a spline "
            "holds (about %.3g GB): raise knot_spacing_s (the poses are a median %.6f s apart)",
            knots->spacing_s(), NanosToSeconds(poses.back().t - poses.front().t), control_points,
            kMaxSplineControlPoints, kMaxSplineControlPoints * 202e-9,
            notes->input_spacing.median_s)));
  }
  return knots;
}

}  // namespace visim
