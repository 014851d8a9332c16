// The input guards every spline plugin shares (trajectory/spline_input.h, control_points.h):
// aliasing refused with file:line, irregular spacing warned, the knot spacing visible and
// selectable as "auto", and quaternion norms accepted up to a chosen tolerance.

#include "trajectory/spline_input.h"

#include <zlib.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "absl/strings/str_format.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "plugins/registry.h"
#include "trajectory/bspline_se3.h"
#include "trajectory/bspline_split.h"
#include "trajectory/control_points.h"

namespace visim {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

std::string TempPath(const std::string& name) {
  const char* dir = std::getenv("TEST_TMPDIR");
  return std::string(dir ? dir : ".") + "/" + name;
}

// A TUM file: a header line, then one pose per line at `times_s`, yawing by `yaw_rad[i]`
// (absolute), moving 1 m/s along x; the quaternion is scaled by `norm[i]`.
std::string WriteTum(const std::string& name, const std::vector<double>& times_s,
                     const std::vector<double>& yaw_rad, const std::vector<double>& norm = {}) {
  const std::string path = TempPath(name);
  std::ofstream out(path);
  out << "# t x y z qx qy qz qw\n";
  for (size_t i = 0; i < times_s.size(); ++i) {
    const double s = norm.empty() ? 1.0 : norm[i];
    out << absl::StrFormat("%.9f %.9f 0 0 0 0 %.17g %.17g\n", times_s[i], times_s[i],
                           s * std::sin(0.5 * yaw_rad[i]), s * std::cos(0.5 * yaw_rad[i]));
  }
  return path;
}

std::vector<double> Uniform(int n, double dt) {
  std::vector<double> t(n);
  for (int i = 0; i < n; ++i) t[i] = i * dt;
  return t;
}

absl::StatusOr<std::unique_ptr<Trajectory>> Make(const nlohmann::json& config) {
  return Registry<Trajectory>::Get().Create(config, "trajectory");
}

// A 200-degree step between two poses 50 ms apart (line 12 of the file) looks like 160 degrees
// the other way: every spline type refuses it with file:line and the step size.
// The default reads 120 in the resolved config and is the spline's own bound, to the bit.
TEST(SplineInputTest, DefaultRotationBoundIsTheSplinesBound) {
  const SplineInputParams params;
  EXPECT_EQ(params.max_rotation_step_deg, 120.0);
  EXPECT_EQ(params.SourceOptions().max_rotation_step_rad, kMaxRotationStepRad);
}

TEST(SplineInputTest, TwoHundredDegreeStepIsRefusedByEverySplineType) {
  std::vector<double> yaw(30, 0.0);
  for (int i = 11; i < 30; ++i) yaw[i] = 200.0 * M_PI / 180.0;
  const std::string path = WriteTum("step200.txt", Uniform(30, 0.05), yaw);
  const std::vector<nlohmann::json> configs = {
      {{"type", "bspline_se3"}, {"file", path}},
      {{"type", "bspline_se3"}, {"file", path}, {"fit", "least_squares"}},
      {{"type", "bspline_split"}, {"file", path}, {"order", 4}},
      {{"type", "bspline_split"}, {"file", path}, {"order", 5}},
      {{"type", "bspline_split"}, {"file", path}, {"order", 6}},
  };
  for (const nlohmann::json& config : configs) {
    auto traj = Make(config);
    ASSERT_FALSE(traj.ok()) << config.dump();
    EXPECT_EQ(traj.status().code(), absl::StatusCode::kInvalidArgument);
    const std::string message(traj.status().message());
    EXPECT_THAT(message, HasSubstr(path + ":13: the rotation from the previous pose (line 12"))
        << config.dump();
    EXPECT_THAT(message, HasSubstr("is 160.0 deg, above the 120 deg bound"));
    EXPECT_THAT(message, HasSubstr("200.0 deg the other way"));
    EXPECT_THAT(message, HasSubstr("finer rate"));
  }
}

// Steps just below the bound pass; raising the bound lets a deliberate fast spin through.
TEST(SplineInputTest, BoundEdgeAndOverride) {
  std::vector<double> yaw(30);
  for (int i = 0; i < 30; ++i) yaw[i] = i * 119.9 * M_PI / 180.0;
  const std::string path = WriteTum("spin1199.txt", Uniform(30, 0.05), yaw);
  auto accepted = Make({{"type", "bspline_split"}, {"file", path}});
  EXPECT_TRUE(accepted.ok()) << accepted.status();
  for (int i = 0; i < 30; ++i) yaw[i] = i * 120.1 * M_PI / 180.0;
  const std::string fast = WriteTum("spin1201.txt", Uniform(30, 0.05), yaw);
  auto refused = Make({{"type", "bspline_split"}, {"file", fast}});
  ASSERT_FALSE(refused.ok());
  EXPECT_THAT(std::string(refused.status().message()), HasSubstr(fast + ":3:"));
  auto raised = Make({{"type", "bspline_split"}, {"file", fast}, {"max_rotation_step_deg", 150}});
  EXPECT_TRUE(raised.ok()) << raised.status();
  // Near pi: 179.9 deg is refused even with the bound at its largest allowed value.
  for (int i = 0; i < 30; ++i) yaw[i] = i * 179.9 * M_PI / 180.0;
  const std::string near_pi = WriteTum("spin1799.txt", Uniform(30, 0.05), yaw);
  auto at_pi = Make({{"type", "bspline_se3"}, {"file", near_pi}, {"max_rotation_step_deg", 179}});
  ASSERT_FALSE(at_pi.ok());
  EXPECT_THAT(std::string(at_pi.status().message()), HasSubstr("179.9 deg, above the 179 deg"));
  // A step that one decimal would print as the bound itself gets the digits to show it is over.
  for (int i = 0; i < 30; ++i) yaw[i] = i * 179.92 * M_PI / 180.0;
  const std::string over = WriteTum("spin17992.txt", Uniform(30, 0.05), yaw);
  auto just_over =
      Make({{"type", "bspline_se3"}, {"file", over}, {"max_rotation_step_deg", 179.9}});
  ASSERT_FALSE(just_over.ok());
  EXPECT_THAT(std::string(just_over.status().message()),
              HasSubstr("179.92 deg, above the 179.9 deg bound"));
}

// CheckPoseRotationSteps screens steps with a quaternion dot product before the exact measure:
// the verdict at the bound must still be the exact one, and quaternions that are not of unit
// length (poses from memory) must not slip through the screen.
TEST(SplineInputTest, PoseStepScreenKeepsTheExactVerdict) {
  const double bound = 0.7;
  const auto pair = [](double angle, double scale) {
    std::vector<StampedPose> poses(2);
    poses[1].t = 50000000;
    poses[1].q_GI = ExpQuaternion(Eigen::Vector3d(0.3, -0.2, 0.9).normalized() * angle);
    poses[1].q_GI.coeffs() *= scale;
    return poses;
  };
  const double exact_bound = RotationAngleBetween(pair(bound, 1.0)[0].q_GI.toRotationMatrix(),
                                                  pair(bound, 1.0)[1].q_GI.toRotationMatrix());
  for (const double angle : {bound - 1e-3, bound - 2e-6, bound - 1e-9}) {
    EXPECT_TRUE(CheckPoseRotationSteps(pair(angle, 1.0), exact_bound, "").ok()) << angle;
  }
  EXPECT_TRUE(CheckPoseRotationSteps(pair(bound, 1.0), exact_bound, "").ok());
  EXPECT_FALSE(CheckPoseRotationSteps(pair(bound, 1.0), std::nextafter(exact_bound, 0.0), "").ok());
  for (const double angle : {bound + 1e-9, bound + 1e-3, 3.0}) {
    EXPECT_FALSE(CheckPoseRotationSteps(pair(angle, 1.0), exact_bound, "").ok()) << angle;
  }
  // Twice unit length: the dot product is four times the cosine, far above any screen.
  EXPECT_FALSE(CheckPoseRotationSteps(pair(bound + 0.2, 2.0), exact_bound, "").ok());
  // A bound just above the margin and norms off by 1e-12 (a review's case): the inflated dot
  // product passes the screen's threshold, so such quaternions must not count as unit.
  std::vector<StampedPose> near_unit(2);
  const double scale = std::sqrt(1.0 + 9.99e-13);
  near_unit[0].q_GI.coeffs() << 0.0, 0.0, 0.0, scale;  // x, y, z, w
  near_unit[1].q_GI.coeffs() << std::sin(1.4e-6) * scale, 0.0, 0.0, std::cos(1.4e-6) * scale;
  EXPECT_FALSE(CheckPoseRotationSteps(near_unit, 1.5e-6, "").ok());
}

// Poses with steps of 80 degrees are fine, but knots at three times their spacing put 240
// degrees between control points: refused as a control-point step, naming the line near it and
// suggesting a smaller knot spacing.
TEST(SplineInputTest, ControlPointStepFromCoarseKnotsIsRefused) {
  std::vector<double> yaw(40);
  for (int i = 0; i < 40; ++i) yaw[i] = i * 80.0 * M_PI / 180.0;
  const std::string path = WriteTum("spin80.txt", Uniform(40, 0.05), yaw);
  auto fine = Make({{"type", "bspline_se3"}, {"file", path}});
  EXPECT_TRUE(fine.ok()) << fine.status();
  auto coarse = Make({{"type", "bspline_se3"}, {"file", path}, {"knot_spacing_s", 0.1}});
  ASSERT_FALSE(coarse.ok());
  const std::string message(coarse.status().message());
  EXPECT_THAT(message, HasSubstr(path + ":4: control points 0 and 1"));
  EXPECT_THAT(message, HasSubstr("160.0 deg, above the 120 deg bound"));
  EXPECT_THAT(message, HasSubstr("smaller knot_spacing_s"));
}

// Input spacing between 20 and 200 ms: the spline warns (naming the worst line) and reports the
// spacing it chose; uniform input gives no warning.
TEST(SplineInputTest, IrregularSpacingIsWarned) {
  std::vector<double> t = {0.0};
  for (int i = 1; i < 60; ++i) t.push_back(t.back() + (i % 7 == 3 ? 0.2 : 0.02));
  const std::string path = WriteTum("irregular.txt", t, std::vector<double>(t.size(), 0.0));
  auto traj = Make({{"type", "bspline_split"}, {"file", path}, {"knot_spacing_s", "auto"}});
  ASSERT_TRUE(traj.ok()) << traj.status();
  const nlohmann::json report = (*traj)->BuildReport();
  ASSERT_EQ(report["warnings"].size(), 1u) << report.dump(2);
  const std::string warning = report["warnings"][0];
  EXPECT_THAT(warning, HasSubstr(path + ":5: irregular input spacing: 9 of 59 pose intervals"));
  EXPECT_THAT(warning, HasSubstr("median 0.020000 s"));
  EXPECT_THAT(warning, HasSubstr("max 0.200000 s"));
  EXPECT_EQ(report["knot_spacing_rule"], "median");
  EXPECT_NEAR(report["knot_spacing_s"].get<double>(), 0.02, 1e-12);
  EXPECT_EQ(report["input_spacing"]["irregular_intervals"], 9);

  const std::string uniform =
      WriteTum("uniform.txt", Uniform(60, 0.05), std::vector<double>(60, 0.0));
  auto regular = Make({{"type", "bspline_se3"}, {"file", uniform}});
  ASSERT_TRUE(regular.ok());
  const nlohmann::json quiet = (*regular)->BuildReport();
  EXPECT_TRUE(quiet["warnings"].empty());
  EXPECT_EQ(quiet["knot_spacing_rule"], "mean_floored");
  EXPECT_NEAR(quiet["knot_spacing_s"].get<double>(), 0.05, 1e-12);
}

// Knots much finer than the poses are warned about (the spline makes up the motion between
// poses); near the poses' spacing they are not. Far finer, they are refused before the control
// points take more memory than the machine has (1e-8 s over 3 s is 3e8 control points, 60 GB).
TEST(SplineInputTest, KnotsFarFinerThanThePosesAreWarnedAndPastTheLimitRefused) {
  const std::string path =
      WriteTum("fine_knots.txt", Uniform(60, 0.05), std::vector<double>(60, 0.0));
  for (const char* type : {"bspline_se3", "bspline_split"}) {
    auto fine = Make({{"type", type}, {"file", path}, {"knot_spacing_s", 0.005}});
    ASSERT_TRUE(fine.ok()) << type << ": " << fine.status();
    const nlohmann::json report = (*fine)->BuildReport();
    ASSERT_EQ(report["warnings"].size(), 1u) << type << ": " << report.dump(2);
    EXPECT_THAT(report["warnings"][0].get<std::string>(),
                HasSubstr("knots every 0.005 s are 10 times finer than the poses"));
    auto near = Make({{"type", type}, {"file", path}, {"knot_spacing_s", 0.02}});
    ASSERT_TRUE(near.ok()) << type << ": " << near.status();
    EXPECT_TRUE((*near)->BuildReport()["warnings"].empty()) << type;
  }
  for (const char* type : {"bspline_se3", "bspline_split"}) {
    auto huge = Make({{"type", type}, {"file", path}, {"knot_spacing_s", 1e-8}});
    ASSERT_FALSE(huge.ok());
    EXPECT_EQ(huge.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(huge.status().message(), HasSubstr(path + ": knots every 1e-08 s"));
    EXPECT_THAT(huge.status().message(), HasSubstr("raise knot_spacing_s"));
  }
}

// A gap stretches OpenVINS's default (mean) spacing: the warning says how far, and what takes the
// median instead.
TEST(SplineInputTest, AGapThatStretchesTheDefaultSpacingIsNamed) {
  std::vector<double> t = {0.0};
  for (int i = 1; i < 60; ++i) t.push_back(t.back() + (i == 30 ? 10.0 : 0.05));
  const std::string path = WriteTum("gap.txt", t, std::vector<double>(t.size(), 0.0));
  auto traj = Make({{"type", "bspline_se3"}, {"file", path}});
  ASSERT_TRUE(traj.ok()) << traj.status();
  const nlohmann::json report = (*traj)->BuildReport();
  ASSERT_EQ(report["warnings"].size(), 1u) << report.dump(2);
  EXPECT_THAT(report["warnings"][0].get<std::string>(),
              HasSubstr("the default knot spacing, the mean 0.218644 s, is 4.4 times the median"));
  auto median = Make({{"type", "bspline_se3"}, {"file", path}, {"knot_spacing_s", "auto"}});
  ASSERT_TRUE(median.ok()) << median.status();
  EXPECT_THAT((*median)->BuildReport()["warnings"][0].get<std::string>(),
              Not(HasSubstr("default knot spacing")));
}

// A pose file may be given gzipped, as file.gz beside a missing file (what a ground truth written
// with "compression": "gzip" leaves): the scene's file check takes it, as the reader does.
TEST(SplineInputTest, AGzippedPoseFileStandsInForAMissingOne) {
  const std::string plain = WriteTum("zipped.txt", Uniform(60, 0.05), std::vector<double>(60, 0.0));
  std::ifstream in(plain);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  gzFile file = gzopen((plain + ".gz").c_str(), "wb");
  ASSERT_NE(file, nullptr);
  ASSERT_EQ(gzwrite(file, text.data(), static_cast<unsigned>(text.size())),
            static_cast<int>(text.size()));
  ASSERT_EQ(gzclose(file), Z_OK);
  std::remove(plain.c_str());
  auto zipped = Make({{"type", "bspline_se3"}, {"file", plain}});
  ASSERT_TRUE(zipped.ok()) << zipped.status();
  auto missing = Make({{"type", "bspline_se3"}, {"file", plain + ".nothere"}});
  ASSERT_FALSE(missing.ok());
  EXPECT_THAT(missing.status().message(), HasSubstr("(nor " + plain + ".nothere.gz)"));
}

// Whole-ns spacings are reported as their decimals, not as the product with an inexact 1e-9
// (0.043067217 s, not 0.043067217000000005), whatever the file's times.
TEST(SplineInputTest, SpacingsAreReportedAsTheirDecimals) {
  std::vector<StampedPose> poses(5);
  const TimeNs steps[] = {43067217, 50000000, 50000000, 2696000000};
  for (size_t i = 1; i < poses.size(); ++i) poses[i].t = poses[i - 1].t + steps[i - 1];
  const InputSpacing spacing = MeasureInputSpacing(poses);
  EXPECT_EQ(spacing.min_s, 0.043067217);
  EXPECT_EQ(spacing.max_s, 2.696);
  EXPECT_EQ(spacing.median_s, 0.05);
  EXPECT_EQ(spacing.worst_interval_s, 2.696);
  EXPECT_EQ(nlohmann::json(spacing.min_s).dump(), "0.043067217");
  EXPECT_EQ(NanosToReportSeconds(37300000000), 37.3);
  EXPECT_NE(NanosToSeconds(37300000000), 37.3);  // the product the simulation keeps
}

// "auto" is the median interval: exact, also for an even count (the mean of the middle two).
TEST(SplineInputTest, AutoKnotSpacingIsTheMedian) {
  std::vector<StampedPose> poses(5);
  const TimeNs stamps[5] = {0, 10, 30, 61, 100};  // intervals 10, 20, 31, 39
  for (int i = 0; i < 5; ++i) poses[i].t = stamps[i];
  auto knots = ChooseKnots(poses, KnotSpacingChoice::Median());
  ASSERT_TRUE(knots.ok());
  EXPECT_EQ(knots->numerator(), 51);
  EXPECT_EQ(knots->denominator(), 2);
  poses.pop_back();  // 10, 20, 31
  knots = ChooseKnots(poses, KnotSpacingChoice::Median());
  ASSERT_TRUE(knots.ok());
  EXPECT_EQ(knots->numerator(), 20);
  EXPECT_EQ(knots->denominator(), 1);
  // The mean rule keeps OpenVINS's floor; the median has none.
  EXPECT_EQ(ChooseKnots(poses, KnotSpacingChoice())->numerator(), 50000000);
}

TEST(SplineInputTest, KnotSpacingKeyReadsNumberAutoOrNothing) {
  for (const auto& [value, expected] : std::vector<std::pair<nlohmann::json, nlohmann::json>>{
           {0.1, 0.1}, {"auto", "auto"}, {nullptr, nullptr}}) {
    nlohmann::json config = {{"file", "x.txt"}};
    if (!value.is_null()) config["knot_spacing_s"] = value;
    auto params = ReadParams<SplineInputParams>(config);
    ASSERT_TRUE(params.ok()) << params.status();
    const nlohmann::json written = WriteParams(*params);
    EXPECT_EQ(written.contains("knot_spacing_s") ? written["knot_spacing_s"] : nlohmann::json(),
              expected);
  }
  for (const nlohmann::json& bad :
       {nlohmann::json("fast"), nlohmann::json(-1.0), nlohmann::json(true)}) {
    auto params = ReadParams<SplineInputParams>({{"file", "x.txt"}, {"knot_spacing_s", bad}});
    ASSERT_FALSE(params.ok()) << bad.dump();
    EXPECT_THAT(std::string(params.status().message()), HasSubstr("knot_spacing_s"));
  }
}

// VINS-Mono-like output: |q| off unit by up to 2.4e-3. Refused by default (today's strictness),
// accepted and normalised with quaternion_norm_tolerance = 1e-2, with a warning naming the
// worst line.
TEST(SplineInputTest, VinsMonoLikeNormsAcceptedWithTheTolerance) {
  std::vector<double> norm(40, 1.0);
  for (int i = 0; i < 40; ++i) norm[i] = 1.0 + ((i * 37) % 25 - 12) * 1.1e-4;  // up to 1.3e-3
  norm[17] = 1.0024;
  std::vector<double> yaw(40);
  for (int i = 0; i < 40; ++i) yaw[i] = 0.01 * i;
  const std::string path = WriteTum("vins.txt", Uniform(40, 0.05), yaw, norm);
  auto strict = Make({{"type", "bspline_se3"}, {"file", path}});
  ASSERT_FALSE(strict.ok());
  EXPECT_THAT(std::string(strict.status().message()), HasSubstr(", more than the tolerance 0.001"));
  EXPECT_THAT(std::string(strict.status().message()), HasSubstr("quaternion_norm_tolerance"));
  for (const char* type : {"bspline_se3", "bspline_split"}) {
    auto tolerant = Make({{"type", type}, {"file", path}, {"quaternion_norm_tolerance", 1e-2}});
    ASSERT_TRUE(tolerant.ok()) << tolerant.status();
    const nlohmann::json report = (*tolerant)->BuildReport();
    ASSERT_EQ(report["warnings"].size(), 1u) << report.dump(2);
    const std::string warning = report["warnings"][0];
    EXPECT_THAT(warning, HasSubstr(path + ":19: "));  // pose 17 is on line 19
    EXPECT_THAT(warning, HasSubstr("were normalised"));
    EXPECT_NEAR(report["worst_quaternion_norm_error"].get<double>(), 2.4e-3, 1e-12);
    EXPECT_GT(report["quaternions_renormalised"].get<int>(), 5);
    // The normalised rotations are unit.
    for (const StampedPose& p : (*tolerant)->SourcePoses()) {
      EXPECT_NEAR(p.q_GI.norm(), 1.0, 1e-15);
    }
  }
  // Beyond the tolerance is still an error naming the line.
  norm[25] = 1.02;
  const std::string worse = WriteTum("vins_bad.txt", Uniform(40, 0.05), yaw, norm);
  auto refused =
      Make({{"type", "bspline_se3"}, {"file", worse}, {"quaternion_norm_tolerance", 1e-2}});
  ASSERT_FALSE(refused.ok());
  EXPECT_THAT(std::string(refused.status().message()), HasSubstr(worse + ":27: quaternion norm"));
}

}  // namespace
}  // namespace visim
