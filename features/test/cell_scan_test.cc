#include "features/cell_scan.h"

#include <vector>

#include "Eigen/Geometry"
#include "gtest/gtest.h"
#include "noise/random_stream.h"

namespace visim {
namespace {

// The exact rule the float pass must never be stricter than (VisibilityQuery's pass 2).
bool PassesExactly(const Eigen::Matrix3d& R_CG, const Eigen::Vector3d& centre_C,
                   const Eigen::Vector3d& local, double near, double far, double x_lo, double x_hi,
                   double y_lo, double y_hi) {
  const Eigen::Vector3d p = centre_C + R_CG * local;
  return p.z() >= near && p.z() <= far && p.x() <= x_hi * p.z() && p.x() >= x_lo * p.z() &&
         p.y() <= y_hi * p.z() && p.y() >= y_lo * p.z();
}

// Random cells around a camera: every vector scan makes exactly the portable scan's decisions, and
// neither rejects a point the exact double test accepts, even for points placed right on the
// frustum's faces (where float rounding decides).
TEST(CellScan, SimdEqualsPortableAndNeverRejectsAVisiblePoint) {
  RandomStream random(5, "cell_scan_test");
  const double near = 0.1, far = 7.0, x_lo = -0.9, x_hi = 0.8, y_lo = -0.6, y_hi = 0.55;
  size_t exact_total = 0, hits_total = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Eigen::Matrix3d R_CG =
        Eigen::AngleAxisd(
            random.Uniform(-3.1, 3.1),
            Eigen::Vector3d(random.Normal(), random.Normal(), random.Normal()).normalized())
            .toRotationMatrix();
    const double cell_size = random.Uniform(0.2, 8.0);
    const Eigen::Vector3d centre_C(random.Uniform(-8, 8), random.Uniform(-8, 8),
                                   random.Uniform(-2, 10));
    const size_t count = 1 + static_cast<size_t>(random.Uniform(0, 60));
    const size_t padded = (count + kCellScanLanes - 1) / kCellScanLanes * kCellScanLanes;
    // What lies past `count` is read and must never be reported: fill it with points at the
    // centre, which pass whenever the centre is in view.
    std::vector<int16_t> x(padded, 0), y(padded, 0), z(padded, 0);
    std::vector<Eigen::Vector3d> local(count);
    const double inv_step = 1.0 / (cell_size * kCellLocalStepFraction);
    for (size_t i = 0; i < count; ++i) {
      local[i] = Eigen::Vector3d(random.Uniform(-0.5, 0.5), random.Uniform(-0.5, 0.5),
                                 random.Uniform(-0.5, 0.5)) *
                 cell_size;
      if (i % 3 == 0) {
        // Put the point on a face: the depth limits, or a side plane through the centre.
        Eigen::Vector3d p = centre_C + R_CG * local[i];
        switch (i % 4) {
          case 0:
            p.z() = near;
            break;
          case 1:
            p.z() = far;
            break;
          case 2:
            p.x() = x_hi * p.z();
            break;
          default:
            p.y() = y_lo * p.z();
            break;
        }
        const Eigen::Vector3d on_face = R_CG.transpose() * (p - centre_C);
        // Only where the face crosses the cell: a cell holds offsets up to half its size.
        if (on_face.cwiseAbs().maxCoeff() <= 0.5 * cell_size) local[i] = on_face;
      }
      x[i] = QuantizeCellLocal(local[i].x(), inv_step);
      y[i] = QuantizeCellLocal(local[i].y(), inv_step);
      z[i] = QuantizeCellLocal(local[i].z(), inv_step);
    }
    CellScanFrustum f =
        CellScanFrustumFor(R_CG, cell_size, near, far, /*pyramid=*/true, x_lo, x_hi, y_lo, y_hi);
    SetCell(centre_C, &f);
    std::vector<uint32_t> portable(padded);
    portable.resize(ScanCellWith(simd::Isa::kPortable, f, x.data(), y.data(), z.data(), count,
                                 portable.data()));
    for (const simd::Isa isa : simd::AvailableIsas()) {
      std::vector<uint32_t> scanned(padded);
      scanned.resize(ScanCellWith(isa, f, x.data(), y.data(), z.data(), count, scanned.data()));
      ASSERT_EQ(scanned, portable) << "trial " << trial << " isa " << static_cast<int>(isa);
    }
    std::vector<uint32_t> best(padded);
    best.resize(ScanCell(f, x.data(), y.data(), z.data(), count, best.data()));
    ASSERT_EQ(best, portable) << "trial " << trial;
    std::vector<bool> hit(count, false);
    for (uint32_t i : portable) {
      ASSERT_LT(i, count);
      hit[i] = true;
    }
    for (size_t i = 0; i < count; ++i) {
      const bool exact = PassesExactly(R_CG, centre_C, local[i], near, far, x_lo, x_hi, y_lo, y_hi);
      if (exact) {
        EXPECT_TRUE(hit[i]) << "trial " << trial << " point " << i;
      }
      if (i % 3 != 0) {  // the points not put on a face
        exact_total += exact;
        hits_total += hit[i];
      }
    }
  }
  EXPECT_GT(exact_total, 3000u);
  // Conservative, yet a filter: away from the faces, the margins (rounding and quantisation) let
  // through hardly any point the rule rejects.
  EXPECT_LE(hits_total, exact_total + exact_total / 1000);
}

// Without the pyramid (a lens too wide for one), only the depth slab is tested.
TEST(CellScan, SlabOnly) {
  CellScanFrustum f = CellScanFrustumFor(Eigen::Matrix3d::Identity(), 1.0, 0.55, 2.0,
                                         /*pyramid=*/false, 0, 0, 0, 0);
  SetCell(Eigen::Vector3d(0, 0, 1), &f);
  // z = 1 + local z: 0.6 in, 0.5 out, 1.5 in, off to the side (no pyramid) but in depth: in. The
  // lanes past the 4 points hold a point in view that must not be reported.
  const double inv_step = 1.0 / kCellLocalStepFraction;
  std::vector<int16_t> x(kCellScanLanes, 0), y(kCellScanLanes, 0), z(kCellScanLanes, 0);
  const double offsets[4][3] = {{0, 0, -0.4}, {0, 0, -0.5}, {0, 0, 0.5}, {0.5, -0.5, 0.4}};
  for (int i = 0; i < 4; ++i) {
    x[i] = QuantizeCellLocal(offsets[i][0], inv_step);
    y[i] = QuantizeCellLocal(offsets[i][1], inv_step);
    z[i] = QuantizeCellLocal(offsets[i][2], inv_step);
  }
  for (const simd::Isa isa : simd::AvailableIsas()) {
    std::vector<uint32_t> hits(kCellScanLanes);
    hits.resize(ScanCellWith(isa, f, x.data(), y.data(), z.data(), 4, hits.data()));
    EXPECT_EQ(hits, (std::vector<uint32_t>{0, 2, 3})) << "isa " << static_cast<int>(isa);
  }
}

}  // namespace
}  // namespace visim
