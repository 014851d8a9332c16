// Model-specific checks: agreement with OpenCV and with the OpenVINS golden data, and the
// extreme cases of each lens (fold-over, 90 degrees and beyond, the optical axis, divergence).

#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "Eigen/LU"
#include "camera/camera_model.h"
#include "camera/camera_radtan.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "opencv2/calib3d.hpp"
#include "opencv2/core.hpp"
#include "plugins/registry.h"

namespace visim {
namespace {

std::unique_ptr<CameraModel> MakeCamera(const nlohmann::json& config) {
  auto camera = Registry<CameraModel>::Get().Create(config);
  VISIM_CHECK(camera.ok()) << camera.status().message();
  return std::move(camera).value();
}

const nlohmann::json kRadtanK3 = {
    {"type", "pinhole_radtan"},
    {"width", 752},
    {"height", 480},
    {"fx", 458.654},
    {"fy", 457.296},
    {"cx", 367.215},
    {"cy", 248.375},
    {"distortion", {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05, 0.0123}}};

// Points spanning the field of view at several depths, all with Z > 0.
std::vector<cv::Point3d> FrontPoints(double max_xy) {
  std::vector<cv::Point3d> out;
  for (int i = -12; i <= 12; ++i) {
    for (int j = -12; j <= 12; ++j) {
      for (double z : {0.3, 2.0, 40.0}) {
        out.emplace_back(max_xy * i / 12.0 * z, max_xy * j / 12.0 * z, z);
      }
    }
  }
  return out;
}

void ExpectMatchesOpenCv(const CameraModel& camera, const std::vector<cv::Point3d>& points,
                         const std::vector<cv::Point2d>& expected, int* compared) {
  for (size_t i = 0; i < points.size(); ++i) {
    Eigen::Vector2d uv;
    const Eigen::Vector3d p(points[i].x, points[i].y, points[i].z);
    if (!camera.Project(p, &uv)) continue;
    ++*compared;
    EXPECT_NEAR(uv.x(), expected[i].x, 1e-9) << p.transpose();
    EXPECT_NEAR(uv.y(), expected[i].y, 1e-9) << p.transpose();
  }
}

// pinhole_radtan is cv::projectPoints with (k1, k2, p1, p2[, k3]) to 1e-9 px on its valid region.
TEST(RadtanCamera, EqualsOpenCvProjectPoints) {
  for (const nlohmann::json& config : {nlohmann::json{{"type", "pinhole_radtan"}}, kRadtanK3}) {
    auto camera = MakeCamera(config);
    const std::vector<double> k = camera->intrinsics();
    const cv::Matx33d K(k[0], 0, k[2], 0, k[1], k[3], 0, 0, 1);
    std::vector<double> dist(k.begin() + 4, k.end());
    const std::vector<cv::Point3d> points = FrontPoints(1.5);
    std::vector<cv::Point2d> expected;
    cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, dist, expected);
    int compared = 0;
    ExpectMatchesOpenCv(*camera, points, expected, &compared);
    EXPECT_EQ(compared, static_cast<int>(points.size()));  // these lenses never fold
  }
}

// equidistant is cv::fisheye::projectPoints to 1e-9 px (OpenCV handles Z > 0 only).
TEST(EquidistantCamera, EqualsOpenCvFisheyeProjectPoints) {
  auto camera = MakeCamera({{"type", "equidistant"}});
  const std::vector<double> k = camera->intrinsics();
  const cv::Matx33d K(k[0], 0, k[2], 0, k[1], k[3], 0, 0, 1);
  const cv::Vec4d D(k[4], k[5], k[6], k[7]);
  const std::vector<cv::Point3d> points = FrontPoints(3.0);
  std::vector<cv::Point2d> expected;
  cv::fisheye::projectPoints(points, expected, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D);
  int compared = 0;
  ExpectMatchesOpenCv(*camera, points, expected, &compared);
  EXPECT_EQ(compared, static_cast<int>(points.size()));
}

struct GoldenRow {
  double x, y, u, v, x_back, y_back;
};

std::vector<GoldenRow> ReadGolden(const std::string& name) {
  std::ifstream in("camera/testdata/" + name);
  VISIM_CHECK(in.good()) << "cannot open " << name;
  std::string line;
  std::getline(in, line);  // header
  std::vector<GoldenRow> rows;
  while (std::getline(in, line)) {
    for (char& c : line) {
      if (c == ',') c = ' ';
    }
    std::istringstream fields(line);
    GoldenRow r;
    fields >> r.x >> r.y >> r.u >> r.v >> r.x_back >> r.y_back;
    VISIM_CHECK(!fields.fail()) << line;
    rows.push_back(r);
  }
  return rows;
}

// x rounded to float and back. Through a volatile: g++ 12 -O2 was seen to vectorise a pair of
// plain static_cast<float> round trips in this file into nothing, comparing unrounded inputs.
double RoundToFloat(double x) {
  volatile float f = static_cast<float>(x);
  return f;
}

// Half a float ulp at |value|: the rounding the golden's float outputs carry.
double HalfFloatUlp(double value) {
  const float f = static_cast<float>(std::abs(value));
  return 0.5 * (std::nextafter(f, std::numeric_limits<float>::infinity()) - f);
}

// OpenVINS's distort_d rounds its input to float and its pixel to float, and (a detail the
// golden README does not mention) sums r^2 = x^2 + y^2 in float before the double model. So the
// golden is our projection of the float input within half a float ulp of the pixel plus the
// effect of a float-rounded r^2 (relative error <= 1.5 * 2^-24, bounded here by 2^-22):
// |du/d(r^2)| * r^2 * 2^-22, with du/d(r^2) supplied per model at fixed x.
template <typename SensitivityFn>
void ExpectProjectionMatchesGolden(const CameraModel& camera, const std::vector<GoldenRow>& rows,
                                   SensitivityFn du_dr2) {
  ASSERT_EQ(rows.size(), 625u);
  double worst_excess = 0.0;
  for (const GoldenRow& r : rows) {
    const double x = RoundToFloat(r.x), y = RoundToFloat(r.y);
    Eigen::Vector2d uv;
    ASSERT_TRUE(camera.Project(Eigen::Vector3d(x, y, 1.0), &uv)) << r.x << " " << r.y;
    const double r2 = x * x + y * y;
    const Eigen::Vector2d sensitivity = du_dr2(x, y, r2).cwiseAbs() * r2 * std::ldexp(1.0, -22);
    EXPECT_LE(std::abs(uv.x() - r.u), HalfFloatUlp(r.u) + sensitivity.x() + 1e-9)
        << r.x << " " << r.y;
    EXPECT_LE(std::abs(uv.y() - r.v), HalfFloatUlp(r.v) + sensitivity.y() + 1e-9)
        << r.x << " " << r.y;
    worst_excess = std::max(worst_excess, std::abs(uv.x() - r.u) - HalfFloatUlp(r.u));
  }
  // The bound is not vacuous: without the float r^2 the data would not fit.
  EXPECT_GT(worst_excess, 1e-6);
}

TEST(RadtanCamera, MatchesOpenVinsGoldenProjection) {
  const double fx = 458.654, fy = 457.296, k1 = -0.28340811, k2 = 0.07395907, p1 = 0.00019359,
               p2 = 1.76187114e-05;
  ExpectProjectionMatchesGolden(*MakeCamera({{"type", "pinhole_radtan"}}),
                                ReadGolden("cam_radtan.csv"), [&](double x, double y, double r2) {
                                  return Eigen::Vector2d(fx * (x * (k1 + 2 * k2 * r2) + p2),
                                                         fy * (y * (k1 + 2 * k2 * r2) + p1));
                                });
}

TEST(EquidistantCamera, MatchesOpenVinsGoldenProjection) {
  const double f = 190.978;
  const double k[4] = {0.0034823894, 0.000715034845, -0.0020532361, 0.000202936736};
  auto g = [&](double r2) {  // theta_d / r as a function of r^2, for Z = 1
    const double r = std::sqrt(r2), t = std::atan(r), t2 = t * t;
    return t * (1 + t2 * (k[0] + t2 * (k[1] + t2 * (k[2] + t2 * k[3])))) / r;
  };
  ExpectProjectionMatchesGolden(*MakeCamera({{"type", "equidistant"}}), ReadGolden("cam_equi.csv"),
                                [&](double x, double y, double r2) {
                                  if (r2 < 1e-12) return Eigen::Vector2d(0, 0);
                                  const double h = 1e-6 * r2;
                                  const double dg = (g(r2 + h) - g(r2 - h)) / (2 * h);
                                  return Eigen::Vector2d(f * x * dg, f * y * dg);
                                });
}

// Back-projection. Our inverse is exact, so unprojecting the golden's float pixel returns the
// grid point up to the float rounding of that pixel (half an ulp, < 6.2e-5 px, over a focal
// length > 190 px and a local magnification >= 0.5 here: < 1e-6). OpenVINS's own result is
// compared where its README vouches for it: radtan through OpenCV's 5 fixed iterations only for
// r < 0.5 (error < 1.4e-6 there), equidistant everywhere (< 3.4e-7); plus its float output.
TEST(RadtanCamera, UnprojectionMatchesOpenVinsGoldenInsideImage) {
  auto camera = MakeCamera({{"type", "pinhole_radtan"}});
  int compared = 0;
  for (const GoldenRow& r : ReadGolden("cam_radtan.csv")) {
    const Eigen::Vector2d uv(r.u, r.v);
    if (!camera->InImage(uv)) continue;
    ++compared;
    Eigen::Vector3d b;
    ASSERT_TRUE(camera->Unproject(uv, &b));
    const double x = b.x() / b.z(), y = b.y() / b.z();
    EXPECT_NEAR(x, r.x, 1e-6);
    EXPECT_NEAR(y, r.y, 1e-6);
    if (std::hypot(r.x, r.y) < 0.5) {
      EXPECT_NEAR(x, r.x_back, 1.4e-6 + HalfFloatUlp(r.x_back));
      EXPECT_NEAR(y, r.y_back, 1.4e-6 + HalfFloatUlp(r.y_back));
    }
  }
  EXPECT_GT(compared, 200);
}

TEST(EquidistantCamera, UnprojectionMatchesOpenVinsGolden) {
  auto camera = MakeCamera({{"type", "equidistant"}});
  for (const GoldenRow& r : ReadGolden("cam_equi.csv")) {
    Eigen::Vector3d b;
    ASSERT_TRUE(camera->Unproject(Eigen::Vector2d(r.u, r.v), &b));
    const double x = b.x() / b.z(), y = b.y() / b.z();
    EXPECT_NEAR(x, r.x, 1e-6);
    EXPECT_NEAR(y, r.y, 1e-6);
    EXPECT_NEAR(x, r.x_back, 3.4e-7 + HalfFloatUlp(r.x_back));
    EXPECT_NEAR(y, r.y_back, 3.4e-7 + HalfFloatUlp(r.y_back));
  }
}

// ---- extreme cases ----

// With k1 = -0.6 the radial map r (1 - 0.6 r^2) peaks at r^2 = 1 / 1.8 (r = 0.745) and folds
// back: r = 0.9 would land on the same pixel as r = 0.55. The model must reject it.
TEST(RadtanCamera, StrongBarrelRejectsPointsPastTheFold) {
  auto camera = MakeCamera({{"type", "pinhole_radtan"}, {"distortion", {-0.6, 0.0, 0.0, 0.0}}});
  const double r_fold = std::sqrt(1.0 / 1.8);
  Eigen::Vector2d uv;
  EXPECT_TRUE(camera->Project(Eigen::Vector3d(0.999 * r_fold, 0, 1), &uv));
  EXPECT_FALSE(camera->Project(Eigen::Vector3d(1.001 * r_fold, 0, 1), &uv));
  EXPECT_FALSE(camera->Project(Eigen::Vector3d(0.9, 0, 1), &uv));
  EXPECT_FALSE(camera->Project(Eigen::Vector3d(0, 0.9 * 3, 3), &uv));
  // The folded point's pixel belongs to the valid point r = 0.55..., and unprojection returns that
  // one, not the folded branch.
  const double r_d = 0.9 * (1.0 - 0.6 * 0.81);
  Eigen::Vector3d b;
  ASSERT_TRUE(camera->Unproject(Eigen::Vector2d(367.215 + 458.654 * r_d, 248.375), &b));
  const double r = b.x() / b.z();
  EXPECT_LT(r, r_fold);
  EXPECT_NEAR(r * (1.0 - 0.6 * r * r), r_d, 1e-14);
}

// A pixel beyond the largest distorted radius (0.497 for k1 = -0.6) has no preimage: Newton
// cannot converge and unprojection must say so instead of returning garbage.
TEST(RadtanCamera, UnprojectionThatCannotConvergeReportsFailure) {
  auto camera = MakeCamera({{"type", "pinhole_radtan"}, {"distortion", {-0.6, 0.0, 0.0, 0.0}}});
  Eigen::Vector3d b;
  EXPECT_FALSE(camera->Unproject(Eigen::Vector2d(367.215 + 458.654 * 0.6, 248.375), &b));
  EXPECT_FALSE(
      camera->Unproject(Eigen::Vector2d(367.215 + 458.654 * 0.45, 248.375 + 457.296 * 0.45), &b));
}

// The radtan inverse as it was written on Eigen types (before its steps became templates shared
// with the lane version), kept to prove that the rewrite changed no bit of any map.
bool EigenRadtanUnproject(const std::vector<double>& in, double max_r2, const Eigen::Vector2d& uv,
                          Eigen::Vector3d* bearing) {
  const double fx = in[0], fy = in[1], cx = in[2], cy = in[3], k1 = in[4], k2 = in[5], p1 = in[6],
               p2 = in[7], k3 = in.size() > 8 ? in[8] : 0.0;
  const Eigen::Vector2d target((uv.x() - cx) / fx, (uv.y() - cy) / fy);
  const double tolerance = 1e-14 * (1.0 + target.norm());
  Eigen::Vector2d m = target;
  for (int iteration = 0; iteration < 50; ++iteration) {
    const double x = m.x(), y = m.y();
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
    const double d_radial = k1 + r2 * (2.0 * k2 + 3.0 * r2 * k3);
    const Eigen::Vector2d distorted(x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x),
                                    y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y);
    const Eigen::Vector2d residual = distorted - target;
    Eigen::Matrix2d J;
    J(0, 0) = radial + 2.0 * x * x * d_radial + 2.0 * p1 * y + 6.0 * p2 * x;
    J(0, 1) = 2.0 * x * y * d_radial + 2.0 * p1 * x + 2.0 * p2 * y;
    J(1, 0) = J(0, 1);
    J(1, 1) = radial + 2.0 * y * y * d_radial + 6.0 * p1 * y + 2.0 * p2 * x;
    if (residual.lpNorm<Eigen::Infinity>() <= tolerance) {
      if (std::abs(J.determinant()) > 1e-12) m -= J.inverse() * residual;
      if (!(m.squaredNorm() < max_r2)) return false;
      *bearing = Eigen::Vector3d(m.x(), m.y(), 1.0).normalized();
      return true;
    }
    if (!(std::abs(J.determinant()) > 1e-12)) return false;
    m -= J.inverse() * residual;
    if (!m.allFinite()) return false;
  }
  return false;
}

// The same result and bits as the Eigen formulation, for three lenses (the default, a k3 lens and
// a strong barrel that folds), on 40000 pixels from three image sizes around the image.
TEST(RadtanCamera, UnprojectionKeepsTheBitsOfTheEigenFormulation) {
  for (const nlohmann::json& config :
       {nlohmann::json{{"type", "pinhole_radtan"}}, kRadtanK3,
        nlohmann::json{{"type", "pinhole_radtan"}, {"distortion", {-0.6, 0.0, 0.0, 0.0}}}}) {
    auto camera = MakeCamera(config);
    const auto* radtan = dynamic_cast<const RadtanCamera*>(camera.get());
    ASSERT_NE(radtan, nullptr);
    const std::vector<double> intrinsics = camera->intrinsics();
    int agreed_valid = 0;
    for (int i = 0; i < 40000; ++i) {
      const double a = i * 0.6180339887498949 - std::floor(i * 0.6180339887498949);
      const double b = i * 0.7548776662466927 - std::floor(i * 0.7548776662466927);
      const Eigen::Vector2d uv(camera->width() * (3.0 * a - 1.0),
                               camera->height() * (3.0 * b - 1.0));
      Eigen::Vector3d expected, got;
      const bool expected_ok = EigenRadtanUnproject(intrinsics, radtan->max_r2(), uv, &expected);
      ASSERT_EQ(camera->Unproject(uv, &got), expected_ok) << config << " at " << uv.transpose();
      if (!expected_ok) continue;
      ASSERT_EQ(got, expected) << config << " at " << uv.transpose();
      ++agreed_valid;
    }
    EXPECT_GT(agreed_valid, 1000) << config;  // the folding lens unprojects about 2000
  }
}

TEST(EquidistantCamera, UnprojectionThatCannotConvergeReportsFailure) {
  // theta_d = theta (1 - 0.2 theta^2) peaks at theta^2 = 1 / 0.6, theta_d = 0.861.
  auto camera = MakeCamera({{"type", "equidistant"}, {"distortion", {-0.2, 0.0, 0.0, 0.0}}});
  Eigen::Vector3d b;
  EXPECT_FALSE(camera->Unproject(Eigen::Vector2d(254.932 + 190.978 * 0.95, 256.897), &b));
  Eigen::Vector2d uv;
  EXPECT_FALSE(camera->Project(Eigen::Vector3d(std::sin(1.4), 0, std::cos(1.4)), &uv));
  EXPECT_TRUE(camera->Project(Eigen::Vector3d(std::sin(1.2), 0, std::cos(1.2)), &uv));
}

// The fisheye uses atan2(r, Z): 90 degrees (Z = 0) and 120 degrees (Z < 0) project, off the
// image plane's normalised coordinates, and unproject back to the same direction.
TEST(EquidistantCamera, ProjectsAtAndBeyondNinetyDegrees) {
  auto camera = MakeCamera({{"type", "equidistant"}});
  for (double degrees : {90.0, 120.0}) {
    for (double azimuth : {0.0, 0.7, 2.5, -1.9}) {
      const double t = degrees * M_PI / 180.0;
      const Eigen::Vector3d d(std::sin(t) * std::cos(azimuth), std::sin(t) * std::sin(azimuth),
                              std::cos(t));
      Eigen::Vector2d uv;
      Eigen::Matrix<double, 2, 3> J;
      ASSERT_TRUE(camera->Project(3.0 * d, &uv, &J)) << degrees;
      EXPECT_TRUE(J.allFinite());
      // theta_d of the golden lens at this angle, along the azimuth.
      const double k[4] = {0.0034823894, 0.000715034845, -0.0020532361, 0.000202936736};
      const double t2 = t * t;
      const double theta_d = t * (1 + t2 * (k[0] + t2 * (k[1] + t2 * (k[2] + t2 * k[3]))));
      EXPECT_NEAR(uv.x(), 254.932 + 190.978 * theta_d * std::cos(azimuth), 1e-9);
      EXPECT_NEAR(uv.y(), 256.897 + 190.978 * theta_d * std::sin(azimuth), 1e-9);
      Eigen::Vector3d b;
      ASSERT_TRUE(camera->Unproject(uv, &b));
      EXPECT_LT((b - d).norm(), 1e-12) << degrees;
    }
  }
  // Z = 0 exactly, off-axis: a 90 degree point.
  Eigen::Vector2d uv;
  EXPECT_TRUE(camera->Project(Eigen::Vector3d(0.3, 0.4, 0.0), &uv));
  // Straight behind has no defined pixel.
  EXPECT_FALSE(camera->Project(Eigen::Vector3d(0, 0, -1), &uv));
  EXPECT_FALSE(camera->Project(Eigen::Vector3d(1e-12, 0, -1), &uv));
}

// Models that need the point in front reject Z = 0 and Z < 0.
TEST(PinholeCameras, RejectPointsNotInFront) {
  for (const char* type : {"pinhole", "pinhole_radtan"}) {
    auto camera = MakeCamera({{"type", type}});
    Eigen::Vector2d uv;
    EXPECT_FALSE(camera->Project(Eigen::Vector3d(0.3, 0.1, 0.0), &uv)) << type;
    EXPECT_FALSE(camera->Project(Eigen::Vector3d(0.3, 0.1, -2.0), &uv)) << type;
    EXPECT_TRUE(camera->Project(Eigen::Vector3d(0.3, 0.1, 1e-3), &uv)) << type;
  }
}

// Exactly on the optical axis: the equidistant model's theta / r is 0 / 0 there; it must give
// the principal point and the pinhole Jacobian (fx / Z, fy / Z), not NaN.
TEST(EquidistantCamera, ExactlyOnTheOpticalAxis) {
  auto camera = MakeCamera({{"type", "equidistant"}});
  Eigen::Vector2d uv;
  Eigen::Matrix<double, 2, 3> J;
  ASSERT_TRUE(camera->Project(Eigen::Vector3d(0, 0, 2.0), &uv, &J));
  EXPECT_EQ(uv, Eigen::Vector2d(254.932, 256.897));
  Eigen::Matrix<double, 2, 3> expected;
  expected << 190.978 / 2.0, 0, 0, 0, 190.978 / 2.0, 0;
  EXPECT_LT((J - expected).cwiseAbs().maxCoeff(), 1e-12) << J;
  // Just off the axis, on either side of the small-angle branch (1e-8 rad), values agree.
  for (double r : {0.99e-8, 1.01e-8, 1e-6}) {
    ASSERT_TRUE(camera->Project(Eigen::Vector3d(r, 0, 1.0), &uv, &J));
    EXPECT_NEAR(uv.x(), 254.932 + 190.978 * r, 1e-12);
    EXPECT_NEAR(J(0, 0), 190.978, 1e-6);
  }
}

TEST(DoubleSphereCamera, RejectsPointsOutsideItsValidCone) {
  auto camera = MakeCamera({{"type", "double_sphere"}});
  Eigen::Vector2d uv;
  EXPECT_TRUE(camera->Project(Eigen::Vector3d(1, 0, 0), &uv));  // 90 degrees: inside its cone
  EXPECT_FALSE(camera->Project(Eigen::Vector3d(0, 0, -1), &uv));
}

TEST(EucmCamera, AlphaZeroIsThePinhole) {
  auto eucm = MakeCamera({{"type", "eucm"}, {"distortion", {0.0, 1.0}}});
  auto pinhole = MakeCamera({{"type", "pinhole"},
                             {"fx", 460.76484651566468},
                             {"fy", 459.4051018049483},
                             {"cx", 365.8937161309615},
                             {"cy", 249.33499869752445}});
  for (const cv::Point3d& p : FrontPoints(1.0)) {
    Eigen::Vector2d a, b;
    ASSERT_TRUE(eucm->Project(Eigen::Vector3d(p.x, p.y, p.z), &a));
    ASSERT_TRUE(pinhole->Project(Eigen::Vector3d(p.x, p.y, p.z), &b));
    EXPECT_LT((a - b).norm(), 1e-9);
  }
}

// ---- config errors ----

TEST(CameraModelConfig, WrongDistortionLengthNamesThePath) {
  auto camera = Registry<CameraModel>::Get().Create(
      {{"type", "equidistant"}, {"distortion", {0.1, 0.2}}}, "cameras[1].model");
  ASSERT_FALSE(camera.ok());
  EXPECT_NE(camera.status().message().find("cameras[1].model.distortion"), std::string::npos)
      << camera.status();
}

TEST(CameraModelConfig, OutOfRangeDistortionElementNamesItsIndex) {
  auto camera = Registry<CameraModel>::Get().Create(
      {{"type", "double_sphere"}, {"distortion", {0.1, 1.5}}}, "cam");
  ASSERT_FALSE(camera.ok());
  EXPECT_NE(camera.status().message().find("cam.distortion[1]"), std::string::npos)
      << camera.status();
}

TEST(CameraModelConfig, NonPositiveFocalLengthIsRejected) {
  auto camera = Registry<CameraModel>::Get().Create({{"type", "pinhole"}, {"fx", 0.0}}, "cam");
  ASSERT_FALSE(camera.ok());
  EXPECT_NE(camera.status().message().find("cam.fx"), std::string::npos) << camera.status();
}

// Intrinsics no camera has, which overflow or collapse the lens arithmetic, are config errors.
TEST(CameraModelConfig, AbsurdIntrinsicsAreRejectedWithTheirPaths) {
  for (const auto& [key, value] : std::vector<std::pair<std::string, double>>{
           {"fx", 1e-300}, {"fy", 1e300}, {"width", 2e9}, {"height", 200000}}) {
    auto camera = Registry<CameraModel>::Get().Create({{"type", "pinhole"}, {key, value}}, "cam");
    ASSERT_FALSE(camera.ok()) << key;
    EXPECT_NE(camera.status().message().find("cam." + key), std::string::npos) << camera.status();
  }
  EXPECT_TRUE(Registry<CameraModel>::Get()
                  .Create({{"type", "pinhole"}, {"fx", 1e6}, {"fy", 1e6}, {"width", 8000}}, "cam")
                  .ok());
}

}  // namespace
}  // namespace visim
