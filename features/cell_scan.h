#ifndef VISIM_FEATURES_CELL_SCAN_H_
#define VISIM_FEATURES_CELL_SCAN_H_

// The first, cheap pass of a visibility query over one grid cell: a conservative single-precision
// test of the cell's points against the frustum, eight or four points at a time.
//
// A cell keeps its points' offsets from the cell centre as floats, one array per axis (12 bytes a
// point, and an offset is at most a cell across, so float keeps it to ~1e-7 m). The test
// transforms them into the camera frame in float and checks the depth slab and the field-of-view
// pyramid, each widened by a margin far larger than the float rounding. So a point that passes
// the exact double-precision test always passes this one; the exact test, run only on the few
// that pass here, then decides. Results never depend on float rounding.

#include <cstddef>
#include <cstdint>

#include "Eigen/Core"
#include "simd/isa.h"

namespace visim {

// A cell's float arrays are padded with NaN to a multiple of this many points, the widest lane
// group (NaN fails every comparison, so padding never passes).
constexpr size_t kCellScanLanes = 8;

struct CellScanFrustum {
  float r[9];  // R_CG, row major
  float o[3];  // the cell centre in the camera frame: R_CG (centre_G - p_GC)
  // Accept z in [z_lo, z_hi], and, when `pyramid`, x - x_hi z <= margin, x_lo z - x <= margin,
  // y - y_hi z <= margin and y_lo z - y <= margin.
  float z_lo, z_hi;
  float x_lo, x_hi, y_lo, y_hi;
  float pyramid_margin;
  bool pyramid;
  // The exact limits, kept to widen them per cell.
  double min_depth, max_depth, max_slope, cell_size;
};

// The frustum of one query: the camera frame pose, the exact depth limits and (when `pyramid`)
// pyramid slopes. SetCell() then fills in the cell.
CellScanFrustum CellScanFrustumFor(const Eigen::Matrix3d& R_CG, double cell_size, double min_depth,
                                   double max_depth, bool pyramid, double x_lo, double x_hi,
                                   double y_lo, double y_hi);

// Sets the cell centre (in C) and the margins that make the float test conservative for every
// point within one cell size of it.
void SetCell(const Eigen::Vector3d& centre_C, CellScanFrustum* f);

// Writes the index (< count) of every point that passes, in increasing order, to `hits`, and
// returns how many did. x, y, z hold `count` points padded to a multiple of kCellScanLanes, and
// `hits` has room for that padded count. Uses simd::ActiveIsa(): 8 points at a time with AVX2,
// 4 with SSE2, else one at a time; every implementation makes the same decisions, and none uses
// fused multiply-adds (which would round differently).
size_t ScanCell(const CellScanFrustum& f, const float* x, const float* y, const float* z,
                size_t count, uint32_t* hits);

// ScanCell with a given implementation, which must be available (for tests and benchmarks).
size_t ScanCellWith(simd::Isa isa, const CellScanFrustum& f, const float* x, const float* y,
                    const float* z, size_t count, uint32_t* hits);

}  // namespace visim

#endif  // VISIM_FEATURES_CELL_SCAN_H_
