#ifndef VISIM_FEATURES_CELL_SCAN_H_
#define VISIM_FEATURES_CELL_SCAN_H_

// The first, cheap pass of a visibility query over one grid cell: a conservative single-precision
// test of the cell's points against the frustum, eight or four points at a time.
//
// A cell keeps its points' offsets from the cell centre quantised to 16-bit integers, one array
// per axis (6 bytes a point; a step of 1/65000 of the cell size, so at most 0.8e-5 cell sizes
// off). The test transforms them into the camera frame in float (the step folded into the
// rotation) and checks the depth slab and the field-of-view pyramid, each widened by a margin
// larger than the quantisation and the float rounding together. So a point that passes the exact
// double-precision test always passes this one; the exact test, run only on the few that pass
// here, then decides. Results never depend on the quantisation or on float rounding.

#include <cstddef>
#include <cstdint>

#include "Eigen/Core"
#include "simd/isa.h"

namespace visim {

// The scan reads whole groups of this many points, the widest lane group: a cell's arrays hold a
// multiple of it (what lies beyond `count` is read, never reported).
constexpr size_t kCellScanLanes = 8;

// A point's offset from its cell centre, per axis, is stored as round(offset / step), with step
// this fraction of the cell size: offsets reach half a cell (and a rounding beyond, from the cell
// lookup), which stays inside +-32767 steps with room to spare.
constexpr double kCellLocalStepFraction = 1.0 / 65000.0;
// Rounded half away from zero by hand: std::lround is a library call, and Add() is the map
// generators' hot path.
inline int16_t QuantizeCellLocal(double offset, double inv_step) {
  const double steps = offset * inv_step;
  return static_cast<int16_t>(static_cast<int>(steps + (steps >= 0.0 ? 0.5 : -0.5)));
}

struct CellScanFrustum {
  float r[9];  // R_CG times the quantisation step, row major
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
// returns how many did. x, y, z hold the quantised offsets of `count` points, readable up to a
// multiple of kCellScanLanes, and `hits` has room for that padded count. Uses simd::ActiveIsa(): 8
// points at a time with AVX2, 4 with SSE2, else one at a time; every implementation makes the same
// decisions, and none uses fused multiply-adds (which would round differently).
size_t ScanCell(const CellScanFrustum& f, const int16_t* x, const int16_t* y, const int16_t* z,
                size_t count, uint32_t* hits);

// ScanCell with a given implementation, which must be available (for tests and benchmarks).
size_t ScanCellWith(simd::Isa isa, const CellScanFrustum& f, const int16_t* x, const int16_t* y,
                    const int16_t* z, size_t count, uint32_t* hits);

}  // namespace visim

#endif  // VISIM_FEATURES_CELL_SCAN_H_
