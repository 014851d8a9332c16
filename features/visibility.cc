#include "features/visibility.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "base/prefetch.h"
#include "base/status_macros.h"
#include "features/cell_scan.h"
#include "geometry/sphere_directions.h"

namespace visim {
namespace {

// Beyond this angle off axis a pyramid bound is useless (its far face grows without limit).
const double kMinBoundedCosine = std::cos(85.0 * M_PI / 180.0);
// Each query's construction samples its lens along this many directions spread evenly over the
// unit sphere (about one degree apart).
constexpr int kLensSamplingDirections = 40000;

// Candidates projected per batch: large enough to amortise the virtual call, small enough that a
// count stops soon after it has seen enough.
constexpr size_t kProjectionChunk = 64;

// `limits`, once checked (both constructors take them).
VisibilityLimits Checked(VisibilityLimits limits) {
  VISIM_CHECK(limits.min_depth > 0.0 && limits.max_depth >= limits.min_depth)
      << "depth limits [" << limits.min_depth << ", " << limits.max_depth << "]";
  return limits;
}

}  // namespace

VisibilityQuery::VisibilityQuery(const CameraModel* camera, VisibilityLimits limits)
    : camera_(camera), limits_(Checked(limits)) {
  VISIM_CHECK(camera != nullptr);
  ComputeFieldOfViewBounds();
}

VisibilityQuery::VisibilityQuery(const VisibilityQuery& like, VisibilityLimits limits)
    : camera_(like.camera_),
      limits_(Checked(limits)),
      bounded_(like.bounded_),
      x_min_(like.x_min_),
      x_max_(like.x_max_),
      y_min_(like.y_min_),
      y_max_(like.y_max_) {
  for (int i = 0; i < 4; ++i) side_normals_[i] = like.side_normals_[i];
}

void VisibilityQuery::ReserveBuffers(size_t points) {
  // Their sizes are capacities (see Run and ProjectCandidates): grown, never shrunk.
  if (candidate_p_G_.size() < points) {
    candidate_p_G_.resize(points);
    candidate_index_.resize(points);
  }
  if (candidate_uv_.size() < points) {
    candidate_uv_.resize(points);
    candidate_valid_.resize(points);
  }
}

double VisibilityQuery::MaxRange() const {
  if (!bounded_) return std::numeric_limits<double>::infinity();
  const double sx = std::max(std::abs(x_min_), std::abs(x_max_));
  const double sy = std::max(std::abs(y_min_), std::abs(y_max_));
  return limits_.max_depth * std::sqrt(1.0 + sx * sx + sy * sy);
}

void VisibilityQuery::ComputeFieldOfViewBounds() {
  // Bearings that can be visible, found two ways so neither misses a part of the field of view:
  // unprojected pixels of a dense grid over the image (the image border is where the extremes
  // usually are), and directions over the sphere whose projection is valid and in the image
  // (this catches a lens whose valid region ends inside the image, e.g. a radtan fold). The
  // extents are folded in as the bearings come, with no list of them: a fisheye's sphere
  // samples are nearly all valid, and collecting 40000 of them cost more than the rest.
  x_min_ = y_min_ = std::numeric_limits<double>::infinity();
  x_max_ = y_max_ = -std::numeric_limits<double>::infinity();
  bool any = false, beyond_bound = false;
  auto include = [&](const Eigen::Vector3d& b) {
    any = true;
    if (b.z() < kMinBoundedCosine) {
      beyond_bound = true;
      return;
    }
    const double x = b.x() / b.z(), y = b.y() / b.z();
    x_min_ = std::min(x_min_, x);
    x_max_ = std::max(x_max_, x);
    y_min_ = std::min(y_min_, y);
    y_max_ = std::max(y_max_, y);
  };
  const double w = camera_->width(), h = camera_->height();
  auto add_pixel = [&](double u, double v) {
    Eigen::Vector3d b;
    if (camera_->Unproject(Eigen::Vector2d(u, v), &b)) include(b.normalized());
  };
  const int border = 256;  // samples per image edge, where the extremes of x/z and y/z usually are
  for (int i = 0; i <= border && !beyond_bound; ++i) {
    const double s = static_cast<double>(i) / border;
    add_pixel(s * w, 0.0);
    add_pixel(s * w, h);
    add_pixel(0.0, s * h);
    add_pixel(w, s * h);
  }
  const int n = 17;  // and a coarse interior grid, for lenses whose extremes lie inside
  for (int i = 1; i < n - 1 && !beyond_bound; ++i) {
    for (int j = 1; j < n - 1; ++j) add_pixel(w * i / (n - 1.0), h * j / (n - 1.0));
  }
  // The directions a chunk at a time, on the stack: neither they (0.9 MB) nor their pixels are
  // kept, as memory first touched costs a page fault and the kernel's zeroing.
  constexpr int kChunk = 512;
  Eigen::Vector3d directions[kChunk];
  Eigen::Vector2d uv[kChunk];
  uint8_t valid[kChunk];
  SphereSpiral spiral(kLensSamplingDirections);
  for (int begin = 0; begin < kLensSamplingDirections && !beyond_bound; begin += kChunk) {
    const int count = std::min(kChunk, kLensSamplingDirections - begin);
    for (int i = 0; i < count; ++i) directions[i] = spiral.Next();
    const absl::Span<const Eigen::Vector3d> chunk(directions, count);
    camera_->ProjectBatch(chunk, uv, valid);
    for (int i = 0; i < count; ++i) {
      if (valid[i]) include(chunk[i]);
    }
  }

  bounded_ = any && !beyond_bound;
  if (!bounded_) return;
  // The border samples are 1/256 of an edge and the direction samples ~1 degree apart; a 3%
  // margin plus 0.01 covers what lies between them many times over.
  const double mx = 0.03 * (x_max_ - x_min_) + 0.01;
  const double my = 0.03 * (y_max_ - y_min_) + 0.01;
  x_min_ -= mx;
  x_max_ += mx;
  y_min_ -= my;
  y_max_ += my;
  side_normals_[0] = Eigen::Vector3d(1.0, 0.0, -x_max_).normalized();
  side_normals_[1] = Eigen::Vector3d(-1.0, 0.0, x_min_).normalized();
  side_normals_[2] = Eigen::Vector3d(0.0, 1.0, -y_max_).normalized();
  side_normals_[3] = Eigen::Vector3d(0.0, -1.0, y_min_).normalized();
}

template <typename CellVisitor>
void VisibilityQuery::VisitCells(const FeatureMap& map, const Eigen::Matrix3d& R_CG,
                                 const Eigen::Vector3d& p_GC, CellVisitor&& visit) {
  const double near = limits_.min_depth, far = limits_.max_depth;
  // The frustum's planes in G, n . p + d <= 0 inside, with the half-extent of a cell box along
  // each normal: a cell is skipped when its box lies wholly outside one plane. Computing them once
  // per query keeps the per-cell test at a few multiply-adds, with no rotation.
  const Eigen::Matrix3d R_GC = R_CG.transpose();
  struct Plane {
    Eigen::Vector3d n;
    double d;
    double half_extent;
  };
  Plane planes[6];
  int num_planes = 0;
  const double half = 0.5 * map.cell_size();
  auto add_plane = [&](const Eigen::Vector3d& n_C, double offset_C) {
    // Plane n_C . p_C + offset_C <= 0, with p_C = R_CG (p_G - p_GC).
    Plane& p = planes[num_planes++];
    p.n = R_GC * n_C;
    p.d = offset_C - p.n.dot(p_GC);
    p.half_extent = half * p.n.cwiseAbs().sum();
  };
  add_plane(-Eigen::Vector3d::UnitZ(), near);
  add_plane(Eigen::Vector3d::UnitZ(), -far);
  if (bounded_) {
    for (const Eigen::Vector3d& n : side_normals_) add_plane(n, 0.0);
  }
  auto cell_may_intersect = [&](const Eigen::Vector3i& cell) {
    const Eigen::Vector3d c = map.CellCenter(cell);
    for (int i = 0; i < num_planes; ++i) {
      if (planes[i].n.dot(c) + planes[i].d > planes[i].half_extent) return false;
    }
    return true;
  };
  bool go_on = true;  // for the whole-map walks, which cannot return early
  if (!bounded_) {
    map.ForEachCell([&](const FeatureMap::Cell& cell) {
      if (go_on && cell_may_intersect(cell.cell)) go_on = visit(cell);
    });
    return;
  }
  // World box around the frustum's eight corners.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (double z : {near, far}) {
    for (double x : {x_min_, x_max_}) {
      for (double y : {y_min_, y_max_}) {
        const Eigen::Vector3d corner = R_GC * Eigen::Vector3d(x * z, y * z, z) + p_GC;
        lo = lo.cwiseMin(corner);
        hi = hi.cwiseMax(corner);
      }
    }
  }
  // The box in the grid's cells (counted from its origin cell), found in doubles and cut to the
  // grid's reach, outside which no cell lies: a far depth limit puts its corners past the range of
  // int (1e12 m is 2e11 cells of 5 m).
  const double reach = FeatureMap::kCellReach;
  const Eigen::Vector3d cells_lo =
      ((lo / map.cell_size()).array().floor() - map.origin_cell().array()).max(-reach).min(reach);
  const Eigen::Vector3d cells_hi =
      ((hi / map.cell_size()).array().floor() - map.origin_cell().array()).max(-reach).min(reach);
  const Eigen::Vector3d extent = cells_hi - cells_lo + Eigen::Vector3d::Ones();
  // A small map has fewer cells than the box: walk the map's cells instead.
  if (!(extent.prod() <= static_cast<double>(map.num_cells()))) {
    map.ForEachCell([&](const FeatureMap::Cell& cell) {
      const Eigen::Vector3d c = cell.cell.cast<double>();
      if (go_on && (c.array() >= cells_lo.array()).all() && (c.array() <= cells_hi.array()).all() &&
          cell_may_intersect(cell.cell)) {
        go_on = visit(cell);
      }
    });
    return;
  }
  const Eigen::Vector3i c_lo = cells_lo.cast<int>(), c_hi = cells_hi.cast<int>();
  // The non-empty cells of the box, in grid order. Consecutive frames usually have the same box
  // (10 Hz frames move ~0.1 m; cells are metres across), so the hash lookups are kept from the
  // last query while the box and the map's contents are unchanged.
  if (box_cells_stamp_ != map.stamp() || box_lo_ != c_lo || box_hi_ != c_hi) {
    box_cells_.clear();
    Eigen::Vector3i cell;
    for (cell.x() = c_lo.x(); cell.x() <= c_hi.x(); ++cell.x()) {
      for (cell.y() = c_lo.y(); cell.y() <= c_hi.y(); ++cell.y()) {
        for (cell.z() = c_lo.z(); cell.z() <= c_hi.z(); ++cell.z()) {
          const FeatureMap::Cell* found = map.FindCell(cell);
          if (found != nullptr) box_cells_.push_back(found);
        }
      }
    }
    box_cells_stamp_ = map.stamp();
    box_lo_ = c_lo;
    box_hi_ = c_hi;
  }
  for (const FeatureMap::Cell* cell : box_cells_) {
    if (cell_may_intersect(cell->cell) && !visit(*cell)) return;
  }
}

absl::Span<const VisiblePoint> VisibilityQuery::Find(const FeatureMap& map,
                                                     const Eigen::Matrix3d& R_GC,
                                                     const Eigen::Vector3d& p_GC) {
  Run(map, R_GC, p_GC, std::numeric_limits<size_t>::max());
  if (limits_.line_of_sight != nullptr) RemoveHidden(map, p_GC);
  return absl::MakeConstSpan(visible_.data(), num_visible_);
}

size_t VisibilityQuery::FindInto(const FeatureMap& map, const Eigen::Matrix3d& R_GC,
                                 const Eigen::Vector3d& p_GC, std::vector<VisiblePoint>* buffer) {
  // visible_'s size is a capacity as well (ProjectCandidates grows it): take buffer's memory as
  // visible_, then hand it back with the result in front. Shrinking it to the result would make
  // the next query in this buffer value-initialise it again as it grows.
  visible_.swap(*buffer);
  Find(map, R_GC, p_GC);
  visible_.swap(*buffer);
  return num_visible_;
}

void VisibilityQuery::RemoveHidden(const FeatureMap& map, const Eigen::Vector3d& p_GC) {
  sight_points_.resize(num_visible_);
  for (size_t i = 0; i < num_visible_; ++i) sight_points_[i] = map.position(visible_[i].index);
  limits_.line_of_sight->Test(absl::MakeConstSpan(&p_GC, 1), sight_points_, &sight_clear_);
  size_t kept = 0;
  for (size_t i = 0; i < num_visible_; ++i) {
    if (sight_clear_[i] != 0) visible_[kept++] = visible_[i];
  }
  num_visible_ = kept;
}

size_t VisibilityQuery::CountVisibleUpTo(const FeatureMap& map, const Eigen::Matrix3d& R_GC,
                                         const Eigen::Vector3d& p_GC, size_t enough) {
  Run(map, R_GC, p_GC, enough);
  return std::min(num_visible_, enough);
}

void VisibilityQuery::Run(const FeatureMap& map, const Eigen::Matrix3d& R_GC,
                          const Eigen::Vector3d& p_GC, size_t enough) {
  const Eigen::Matrix3d R_CG = R_GC.transpose();
  to_camera_ = CameraFromWorld::Of(R_CG, p_GC);
  const double near = limits_.min_depth, far = limits_.max_depth;
  last_scanned_ = 0;
  num_visible_ = 0;
  size_t n = 0;          // candidates (points that passed the float pass) so far
  size_t projected = 0;  // [projected, n) await the exact test
  CellScanFrustum frustum = CellScanFrustumFor(R_CG, map.cell_size(), near, far, bounded_, x_min_,
                                               x_max_, y_min_, y_max_);
  VisitCells(map, R_CG, p_GC, [&](const FeatureMap::Cell& cell) {
    last_scanned_ += cell.size;
    // Pass 1, float and conservative: which points may be inside (cell_scan.h).
    SetCell(R_CG * (map.CellCenter(cell.cell) - p_GC), &frustum);
    uint32_t* hits = scan_hits_;
    for (const FeatureMap::CellBlock* block_in_pool : cell.blocks) {
      const FeatureMap::CellBlock& block = *block_in_pool;
      if (candidate_p_G_.size() < n + block.size) {
        // Room for the block's hits at most. Grown, never shrunk or cleared: resizing per query
        // would value-initialise every element.
        const size_t grown = std::max(2 * candidate_p_G_.size(), n + block.size);
        candidate_p_G_.resize(grown);
        candidate_index_.resize(grown);
      }
      const size_t num_hits =
          ScanCell(frustum, block.local[0], block.local[1], block.local[2], block.size, hits);
      const Eigen::Vector3d** out_p = candidate_p_G_.data() + n;
      uint32_t* out_i = candidate_index_.data() + n;
      for (size_t h = 0; h < num_hits; ++h) {
        const uint32_t index = block.index[hits[h]];
        out_p[h] = &map.position(index);
        out_i[h] = index;
      }
      n += num_hits;
    }
    // Pass 2, exact: the depth test and the projection, fused in the lens's kernel, a chunk at a
    // time: in long flat loops (cells hold few points each), and so that a count can stop soon
    // after it has seen `enough`.
    if (n - projected >= kProjectionChunk) {
      ProjectCandidates(projected, n);
      projected = n;
    }
    return num_visible_ < enough;
  });
  if (projected < n) ProjectCandidates(projected, n);
  num_candidates_ = n;
}

void VisibilityQuery::ProjectCandidates(size_t begin, size_t end) {
  if (candidate_uv_.size() < end) {
    candidate_uv_.resize(end);
    candidate_valid_.resize(end);
  }
  if (visible_.size() < num_visible_ + (end - begin)) visible_.resize(num_visible_ + end - begin);
  // The results go to visible_ after the projection: its lines, last read by the thread that
  // consumed an earlier frame from this buffer (FrameLookahead), are asked for now, to arrive
  // while the lens kernel runs (stores meeting them one by one cost the worker ~15 % of a run).
  PrefetchForWriting(visible_.data() + num_visible_, (end - begin) * sizeof(VisiblePoint));
  camera_->ProjectFromWorld(to_camera_, candidate_p_G_.data() + begin, end - begin,
                            limits_.min_depth, limits_.max_depth, candidate_uv_.data() + begin,
                            candidate_valid_.data() + begin);
  // Branch-free compaction (about a fifth of the candidates fail, at random): every candidate is
  // written, and kept only when valid.
  VisiblePoint* out = visible_.data();
  const uint32_t* index = candidate_index_.data();
  const Eigen::Vector2d* uv = candidate_uv_.data();
  const uint8_t* valid = candidate_valid_.data();
  size_t m = num_visible_;
  for (size_t i = begin; i < end; ++i) {
    out[m] = VisiblePoint{index[i], uv[i]};
    m += valid[i] != 0;
  }
  num_visible_ = m;
}

std::vector<VisiblePoint> VisibilityQuery::FindBruteForce(const FeatureMap& map,
                                                          const Eigen::Matrix3d& R_GC,
                                                          const Eigen::Vector3d& p_GC) const {
  std::vector<VisiblePoint> out;
  // The independent reference: the scalar transform and one ProjectBatch call per point.
  const CameraFromWorld to_camera = CameraFromWorld::Of(R_GC.transpose(), p_GC);
  for (size_t i = 0; i < map.size(); ++i) {
    const Eigen::Vector3d p_C = to_camera(map.position(i));
    if (p_C.z() < limits_.min_depth || p_C.z() > limits_.max_depth) continue;
    Eigen::Vector2d uv;
    uint8_t valid = 0;
    camera_->ProjectBatch(absl::MakeConstSpan(&p_C, 1), &uv, &valid);
    if (valid) out.push_back(VisiblePoint{static_cast<uint32_t>(i), uv});
  }
  return out;
}

}  // namespace visim
