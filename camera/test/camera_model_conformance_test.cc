// Generic checks every registered lens model must pass, built from its default config: this is
// what catches a plugin whose maths or registration is broken, including user plugins linked in.

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "Eigen/Geometry"
#include "camera/camera_model.h"
#include "geometry/camera_from_world.h"
#include "geometry/sphere_directions.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "plugins/registry.h"
#include "simd/isa.h"

namespace visim {
namespace {

// SphereDirections (geometry/sphere_directions.h) spreads directions over the whole sphere, so
// the validity boundary of every model (in front, past 90 degrees, near straight behind) is
// crossed.

class CameraModelConformance : public ::testing::TestWithParam<std::string> {
 protected:
  // Pixels within ten image sizes of the image: the region any camera can use. Far beyond it
  // (pinhole near 90 degrees, radtan at r = 8) pixels reach 1e6 px, where 1e-9 px is below one
  // double ulp and central differences lose their accuracy.
  bool NearImage(const Eigen::Vector2d& uv) const {
    const double w = camera_->width(), h = camera_->height();
    return uv.x() > -10 * w && uv.x() < 11 * w && uv.y() > -10 * h && uv.y() < 11 * h;
  }

  void SetUp() override {
    const auto* entry = Registry<CameraModel>::Get().Find(GetParam());
    ASSERT_NE(entry, nullptr);
    auto created = Registry<CameraModel>::Get().Create(entry->default_config);
    ASSERT_TRUE(created.ok()) << created.status();
    camera_ = std::move(created).value();
  }
  std::unique_ptr<CameraModel> camera_;
};

TEST(CameraModelRegistry, EveryBuiltInModelIsRegistered) {
  EXPECT_THAT(Registry<CameraModel>::Get().Names(),
              ::testing::IsSupersetOf(
                  {"double_sphere", "equidistant", "eucm", "pinhole", "pinhole_radtan"}));
}

// Pixel -> bearing -> pixel returns to the pixel within 1e-9 px wherever unprojection succeeds,
// and unprojection succeeds on the principal point and on most of the image.
TEST_P(CameraModelConformance, PixelRoundTripBelow1e9Px) {
  const int n = 61;
  int succeeded = 0;
  double worst = 0.0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector2d uv(camera_->width() * i / (n - 1.0), camera_->height() * j / (n - 1.0));
      Eigen::Vector3d bearing;
      if (!camera_->Unproject(uv, &bearing)) continue;
      ++succeeded;
      EXPECT_NEAR(bearing.norm(), 1.0, 1e-12);
      Eigen::Vector2d back;
      // Validity consistency: a bearing the model produced is one it accepts.
      ASSERT_TRUE(camera_->Project(bearing, &back)) << uv.transpose();
      worst = std::max(worst, (back - uv).norm());
      EXPECT_LT((back - uv).norm(), 1e-9) << uv.transpose();
    }
  }
  EXPECT_GT(succeeded, n * n / 2);
  RecordProperty("worst_px", std::to_string(worst));
  const Eigen::Vector2d center(camera_->width() / 2.0, camera_->height() / 2.0);
  Eigen::Vector3d bearing;
  EXPECT_TRUE(camera_->Unproject(center, &bearing));
}

// Point -> pixel -> bearing gives the point's direction back wherever projection is valid,
// over the whole sphere of directions and several depths.
TEST_P(CameraModelConformance, PointRoundTripOverValidRegion) {
  int valid = 0;
  for (const Eigen::Vector3d& d : SphereDirections(4000)) {
    for (double depth : {0.2, 3.0, 50.0}) {
      const Eigen::Vector3d p = depth * d;
      Eigen::Vector2d uv;
      if (!camera_->Project(p, &uv) || !NearImage(uv)) continue;
      ++valid;
      Eigen::Vector3d bearing;
      ASSERT_TRUE(camera_->Unproject(uv, &bearing)) << p.transpose() << " -> " << uv.transpose();
      // 1e-9 px at a focal length of ~500 px is 2e-12 rad; allow for the conditioning of wide
      // angles with 1e-10 rad.
      EXPECT_LT((bearing - d).norm(), 1e-10) << p.transpose();
      Eigen::Vector2d again;
      ASSERT_TRUE(camera_->Project(bearing, &again));
      EXPECT_LT((again - uv).norm(), 1e-9) << p.transpose();
    }
  }
  EXPECT_GT(valid, 3 * 4000 / 3);  // every model covers at least the front hemisphere
}

// The Jacobian equals central differences (step 1e-6 of the point's distance; the difference's
// own error is ~1e-8 relative) wherever the model is valid around the point.
TEST_P(CameraModelConformance, JacobianMatchesCentralDifferences) {
  int checked = 0;
  for (const Eigen::Vector3d& d : SphereDirections(1500)) {
    for (double depth : {0.5, 4.0}) {
      const Eigen::Vector3d p = depth * d;
      Eigen::Vector2d uv;
      Eigen::Matrix<double, 2, 3> J;
      if (!camera_->Project(p, &uv, &J) || !NearImage(uv)) continue;
      Eigen::Vector2d uv_plain;
      ASSERT_TRUE(camera_->Project(p, &uv_plain));
      EXPECT_EQ(uv, uv_plain);
      const double h = 1e-6 * depth;
      Eigen::Matrix<double, 2, 3> numeric;
      bool all_valid = true;
      for (int k = 0; k < 3 && all_valid; ++k) {
        Eigen::Vector2d plus, minus;
        all_valid = camera_->Project(p + h * Eigen::Vector3d::Unit(k), &plus) &&
                    camera_->Project(p - h * Eigen::Vector3d::Unit(k), &minus);
        numeric.col(k) = (plus - minus) / (2.0 * h);
      }
      if (!all_valid) continue;
      ++checked;
      const double scale = std::max(1.0, J.cwiseAbs().maxCoeff());
      EXPECT_LT((J - numeric).cwiseAbs().maxCoeff(), 1e-6 * scale)
          << "at " << p.transpose() << "\nJ =\n"
          << J << "\nnumeric =\n"
          << numeric;
    }
  }
  EXPECT_GT(checked, 1000);
}

// The batch projection is exactly Project() plus the image bounds, bit for bit, with every
// instruction set (3001 points: whole lane groups and a remainder).
TEST_P(CameraModelConformance, BatchMatchesSingleProjection) {
  std::vector<Eigen::Vector3d> points;
  for (const Eigen::Vector3d& d : SphereDirections(3001)) points.push_back(2.0 * d);
  for (const simd::Isa isa : simd::AvailableIsas()) {
    simd::ScopedIsaCap cap(isa);
    std::vector<Eigen::Vector2d> uv(points.size());
    std::vector<uint8_t> valid(points.size());
    camera_->ProjectBatch(points, uv.data(), valid.data());
    int in_image = 0;
    for (size_t i = 0; i < points.size(); ++i) {
      Eigen::Vector2d single;
      const bool ok = camera_->Project(points[i], &single) && camera_->InImage(single);
      ASSERT_EQ(static_cast<bool>(valid[i]), ok)
          << points[i].transpose() << " isa " << static_cast<int>(isa);
      if (ok) {
        ASSERT_EQ(uv[i], single) << " isa " << static_cast<int>(isa);
        ++in_image;
      }
    }
    EXPECT_GT(in_image, 0);
  }
}

// The batch unprojection is exactly Unproject(), bit for bit, with every instruction set, on
// pixels from three image sizes around the image (where iterative inverses fail, and lanes of
// one group end differently) and on the image itself; 4001 pixels, so groups and a remainder.
TEST_P(CameraModelConformance, BatchUnprojectMatchesSingleUnproject) {
  const double w = camera_->width(), h = camera_->height();
  std::vector<Eigen::Vector2d> pixels;
  for (int i = 0; i < 4001; ++i) {
    const double a = (i * 0.6180339887498949) - std::floor(i * 0.6180339887498949);
    const double b = (i * 0.7548776662466927) - std::floor(i * 0.7548776662466927);
    const double spread = i % 2 == 0 ? 1.0 : 5.0;  // on the image, or far around it
    pixels.emplace_back(w * (0.5 + spread * (a - 0.5)), h * (0.5 + spread * (b - 0.5)));
  }
  for (const simd::Isa isa : simd::AvailableIsas()) {
    simd::ScopedIsaCap cap(isa);
    std::vector<Eigen::Vector3d> bearing(pixels.size());
    std::vector<uint8_t> valid(pixels.size());
    camera_->UnprojectBatch(pixels, bearing.data(), valid.data());
    int unprojected = 0;
    for (size_t i = 0; i < pixels.size(); ++i) {
      Eigen::Vector3d single;
      const bool ok = camera_->Unproject(pixels[i], &single);
      ASSERT_EQ(static_cast<bool>(valid[i]), ok)
          << pixels[i].transpose() << " isa " << static_cast<int>(isa);
      if (ok) {
        ASSERT_EQ(bearing[i], single) << pixels[i].transpose() << " isa " << static_cast<int>(isa);
        ++unprojected;
      }
    }
    EXPECT_GT(unprojected, 2000);
  }
}

// The fused world-frame projection is exactly CameraFromWorld, the depth limits and Project()
// plus the image bounds, bit for bit, with every instruction set: for points around a rotated,
// offset camera, and for points right at and one ulp beyond both depth limits (through the
// identity transform, which leaves finite coordinates unchanged).
TEST_P(CameraModelConformance, ProjectFromWorldMatchesTransformAndProject) {
  const double min_z = 0.1, max_z = 7.0;
  const Eigen::Matrix3d R_CW =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, -1.0, 0.4).normalized()).toRotationMatrix();
  const Eigen::Vector3d p_WC(2.0, -1.5, 0.7);
  const CameraFromWorld posed = CameraFromWorld::Of(R_CW, p_WC);
  const CameraFromWorld identity =
      CameraFromWorld::Of(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3d> around, at_limits;
  int k = 0;
  for (const Eigen::Vector3d& d : SphereDirections(3001)) {
    around.push_back(R_CW.transpose() * ((0.05 + 8.0 * ((k++ % 97) / 96.0)) * d) + p_WC);
  }
  for (const double z : {min_z, max_z}) {
    for (const double dz : {-1.0, 0.0, 1.0}) {
      const double zz = dz < 0 ? std::nextafter(z, 0.0) : dz > 0 ? std::nextafter(z, 1e9) : z;
      for (const double x : {-0.3, 0.0, 0.2}) at_limits.emplace_back(x * zz, 0.1 * zz, zz);
    }
  }
  for (const simd::Isa isa : simd::AvailableIsas()) {
    simd::ScopedIsaCap cap(isa);
    for (const auto& [to_camera, points] :
         {std::make_pair(posed, &around), std::make_pair(identity, &at_limits)}) {
      std::vector<const Eigen::Vector3d*> p_W;
      for (const Eigen::Vector3d& p : *points) p_W.push_back(&p);
      std::vector<Eigen::Vector2d> uv(p_W.size());
      std::vector<uint8_t> valid(p_W.size());
      camera_->ProjectFromWorld(to_camera, p_W.data(), p_W.size(), min_z, max_z, uv.data(),
                                valid.data());
      int kept = 0;
      for (size_t i = 0; i < p_W.size(); ++i) {
        const Eigen::Vector3d p_C = to_camera(*p_W[i]);
        Eigen::Vector2d single;
        const bool ok = p_C.z() >= min_z && p_C.z() <= max_z && camera_->Project(p_C, &single) &&
                        camera_->InImage(single);
        ASSERT_EQ(static_cast<bool>(valid[i]), ok)
            << p_C.transpose() << " isa " << static_cast<int>(isa);
        if (ok) {
          ASSERT_EQ(uv[i], single) << " isa " << static_cast<int>(isa);
          ++kept;
        }
      }
      EXPECT_GT(kept, 0);
    }
  }
}

// A lens written straight on CameraModel (as a user plugin may be) gets ProjectFromWorld from its
// ProjectBatch: the same transform, depth limits and pixels, over more than one chunk.
class PlainPinhole : public CameraModel {
 public:
  PlainPinhole() : CameraModel(640, 480) {}
  bool Project(const Eigen::Vector3d& p, Eigen::Vector2d* uv,
               Eigen::Matrix<double, 2, 3>* J) const override {
    if (!(p.z() > 0) || J != nullptr) return false;
    *uv = Eigen::Vector2d(400 * p.x() / p.z() + 320, 400 * p.y() / p.z() + 240);
    return true;
  }
  bool Unproject(const Eigen::Vector2d&, Eigen::Vector3d*) const override { return false; }
  void ProjectBatch(absl::Span<const Eigen::Vector3d> p, Eigen::Vector2d* uv,
                    uint8_t* valid) const override {
    for (size_t i = 0; i < p.size(); ++i)
      valid[i] = Project(p[i], &uv[i], nullptr) && InImage(uv[i]);
  }
  std::vector<double> intrinsics() const override { return {400, 400, 320, 240}; }
  const char* type() const override { return "plain_pinhole"; }
};

TEST(CameraModelDefaults, ProjectFromWorldComesFromProjectBatch) {
  const PlainPinhole lens;
  const CameraFromWorld to_camera =
      CameraFromWorld::Of(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()).toRotationMatrix(),
                          Eigen::Vector3d(1, 2, 3));
  // Directions around the camera centre at distances 0.3 .. 7.5 m: some nearer than the
  // nearest depth, some farther than the farthest.
  std::vector<Eigen::Vector3d> points;
  int k = 0;
  for (const Eigen::Vector3d& d : SphereDirections(1000)) {
    points.push_back(Eigen::Vector3d(1, 2, 3) + (0.3 + 1.2 * (k++ % 7)) * d);
  }
  std::vector<const Eigen::Vector3d*> p_W;
  for (const Eigen::Vector3d& p : points) p_W.push_back(&p);
  std::vector<Eigen::Vector2d> uv(p_W.size());
  std::vector<uint8_t> valid(p_W.size());
  lens.ProjectFromWorld(to_camera, p_W.data(), p_W.size(), 0.5, 6.0, uv.data(), valid.data());
  int kept = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d p_C = to_camera(points[i]);
    Eigen::Vector2d single;
    const bool ok = p_C.z() >= 0.5 && p_C.z() <= 6.0 && lens.Project(p_C, &single, nullptr) &&
                    lens.InImage(single);
    ASSERT_EQ(static_cast<bool>(valid[i]), ok) << i;
    if (ok) {
      EXPECT_EQ(uv[i], single);
      ++kept;
    }
  }
  EXPECT_GT(kept, 10);
}

// On the optical axis every model maps to the principal point with a finite Jacobian, and the
// principal point unprojects to the axis.
TEST_P(CameraModelConformance, OpticalAxisMapsToPrincipalPoint) {
  const std::vector<double> k = camera_->intrinsics();
  Eigen::Vector2d uv;
  Eigen::Matrix<double, 2, 3> J;
  ASSERT_TRUE(camera_->Project(Eigen::Vector3d(0, 0, 2.5), &uv, &J));
  EXPECT_NEAR(uv.x(), k[2], 1e-12);
  EXPECT_NEAR(uv.y(), k[3], 1e-12);
  EXPECT_TRUE(J.allFinite()) << J;
  Eigen::Vector3d bearing;
  ASSERT_TRUE(camera_->Unproject(Eigen::Vector2d(k[2], k[3]), &bearing));
  EXPECT_LT((bearing - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
}

TEST_P(CameraModelConformance, OriginIsNeverValid) {
  Eigen::Vector2d uv;
  EXPECT_FALSE(camera_->Project(Eigen::Vector3d::Zero(), &uv));
}

TEST_P(CameraModelConformance, ReportsItsRegisteredType) { EXPECT_EQ(camera_->type(), GetParam()); }

// The calibration writers and the perturbation refuse a lens that leaves these out.
TEST_P(CameraModelConformance, NamesItselfAndDeclaresItsPerturbableIntrinsics) {
  const LensNames names = camera_->names();
  EXPECT_FALSE(names.kalibr_camera_model.empty());
  EXPECT_FALSE(names.kalibr_distortion_model.empty());
  EXPECT_FALSE(names.euroc_distortion_model.empty());
  const size_t distortion = camera_->intrinsics().size() - 4;
  EXPECT_LE(static_cast<size_t>(names.kalibr_leading_intrinsics), distortion);
  const std::vector<LensIntrinsic> intrinsics = camera_->perturbable_intrinsics();
  EXPECT_EQ(intrinsics.size(), camera_->intrinsics().size());
  for (const LensIntrinsic& intrinsic : intrinsics) EXPECT_FALSE(intrinsic.key.empty());
}

TEST(CameraModelDefaults, ALensNamesNothingUnlessItSaysSo) {
  const PlainPinhole lens;
  EXPECT_TRUE(lens.names().kalibr_camera_model.empty());
  EXPECT_TRUE(lens.perturbable_intrinsics().empty());
}

INSTANTIATE_TEST_SUITE_P(AllRegistered, CameraModelConformance,
                         ::testing::ValuesIn(Registry<CameraModel>::Get().Names()),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace visim
