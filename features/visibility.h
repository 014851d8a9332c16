#ifndef VISIM_FEATURES_VISIBILITY_H_
#define VISIM_FEATURES_VISIBILITY_H_

// Which map points a camera sees from a pose: the one visibility rule shared by map generation
// and by observation extraction.
//
// A point is visible when, in the camera frame C, its depth Z is in [min_depth, max_depth] and
// the lens gives it a valid projection inside the image (OpenVINS's simulator rule; depth is Z,
// as there).
//
// How it stays fast: at construction the camera's field of view is bounded by a pyramid
// x/z in [x_min, x_max], y/z in [y_min, y_max] (found by sampling the lens both ways, with a
// margin). A query visits only the grid cells of the map inside the world box around that
// pyramid and rejects cells whose box is outside one of its six planes (the non-empty cells of
// the box are kept for the next query while the box and the map are unchanged). The points of a
// cell then go through two passes: a conservative 8- or 4-wide single-precision test against the
// slab and the pyramid (cell_scan.h), and, for the third or so that pass, the exact rule itself:
// the double-precision transform (geometry/camera_from_world.h), the depth limits and the lens's
// projection, fused in one lens kernel per batch of candidates (CameraModel::ProjectFromWorld, one
// virtual call). The pyramid only bounds the image, so it is not tested exactly. A lens whose
// in-image field of view reaches 85 degrees off axis (a fisheye past 170 degrees) has no useful
// pyramid; then every cell is tested against the depth slab only (correct, but O(map)).

#include <cstdint>
#include <vector>

#include "Eigen/Core"
#include "absl/types/span.h"
#include "camera/camera_model.h"
#include "features/feature_map.h"
#include "features/line_of_sight.h"
#include "geometry/camera_from_world.h"

namespace visim {

struct VisibilityLimits {
  double min_depth = 0.1;  // [m], Z in the camera frame
  double max_depth = 7.0;  // [m]
  // Where set, Find() also drops points it cannot see past the world's surfaces (not owned).
  // CountVisibleUpTo() ignores it: map generators count before there is a world to hide in.
  const LineOfSight* line_of_sight = nullptr;
};

struct VisiblePoint {
  uint32_t index;  // into the FeatureMap
  // Its true pixel. Not 16-byte aligned, so a point is 24 bytes, not 32: a query's results are
  // written by one core and read by another (FrameLookahead), and every line is a transfer.
  Eigen::Matrix<double, 2, 1, Eigen::DontAlign> uv;
};
static_assert(sizeof(VisiblePoint) == 24, "VisiblePoint is meant to pack into 24 bytes");

class VisibilityQuery {
 public:
  // `camera` must outlive the query.
  VisibilityQuery(const CameraModel* camera, VisibilityLimits limits);
  // A query of `like`'s camera with `limits`: its field-of-view bounds copied (they depend on the
  // lens alone and take a few milliseconds to sample), its buffers its own. Another thread may use
  // the new query while `like` is used.
  VisibilityQuery(const VisibilityQuery& like, VisibilityLimits limits);

  // Every point of `map` visible from the camera pose (R_GC, p_GC), in a deterministic order
  // (cells in grid order, points in insertion order within a cell). The span is valid until the
  // next call; buffers are reused, so steady-state queries do not allocate.
  absl::Span<const VisiblePoint> Find(const FeatureMap& map, const Eigen::Matrix3d& R_GC,
                                      const Eigen::Vector3d& p_GC);

  // Find() with the result in the first N elements of *buffer, N returned: the query builds it
  // in buffer's memory and keeps buffer's old memory for the next query, so nothing is copied.
  // buffer's size is a capacity, grown and never shrunk, so that a buffer used again is neither
  // reallocated nor value-initialised. For a result handed to another thread.
  size_t FindInto(const FeatureMap& map, const Eigen::Matrix3d& R_GC, const Eigen::Vector3d& p_GC,
                  std::vector<VisiblePoint>* buffer);

  // min(number of points Find() would return, enough), stopping the search as soon as it has seen
  // `enough` (what a map generator asks: are there at least this many?).
  size_t CountVisibleUpTo(const FeatureMap& map, const Eigen::Matrix3d& R_GC,
                          const Eigen::Vector3d& p_GC, size_t enough);

  // The same by testing every point (a reference for tests).
  std::vector<VisiblePoint> FindBruteForce(const FeatureMap& map, const Eigen::Matrix3d& R_GC,
                                           const Eigen::Vector3d& p_GC) const;

  const VisibilityLimits& limits() const { return limits_; }

  // Sizes the query's candidate buffers for `points` now, on the calling thread, instead of as
  // queries need them: memory comes from the malloc arena of the thread that allocates it, so a
  // query that will run on another thread is given its memory by its creator (FrameLookahead,
  // which also reserves the result buffers it hands to FindInto). Larger queries still grow them.
  void ReserveBuffers(size_t points);
  void set_line_of_sight(const LineOfSight* line_of_sight) {
    limits_.line_of_sight = line_of_sight;
  }
  const CameraModel& camera() const { return *camera_; }
  // False for lenses too wide for the pyramid (see above).
  bool bounded() const { return bounded_; }
  // The farthest a visible point can be from the camera centre: max_depth along the pyramid's
  // widest corner ray. Infinite for an unbounded lens.
  double MaxRange() const;
  // The work of the last query (a count stops early, so it may have done less than Find()):
  // points that passed the float pass and were tested exactly (depth, projection),
  size_t last_candidates() const { return num_candidates_; }
  // and points read from the visited cells by the float pass.
  size_t last_scanned() const { return last_scanned_; }

 private:
  void ComputeFieldOfViewBounds();
  // Calls visit(const FeatureMap::Cell&) for every cell that may meet the frustum, in grid order,
  // until it returns false.
  template <typename CellVisitor>
  void VisitCells(const FeatureMap& map, const Eigen::Matrix3d& R_CG, const Eigen::Vector3d& p_GC,
                  CellVisitor&& visit);
  // Find() into visible_, stopping once it holds at least `enough` points.
  void Run(const FeatureMap& map, const Eigen::Matrix3d& R_GC, const Eigen::Vector3d& p_GC,
           size_t enough);
  // Tests candidates [begin, end) exactly (depth and projection) and appends the visible ones to
  // visible_.
  void ProjectCandidates(size_t begin, size_t end);
  // Drops the points of visible_ hidden behind the world's surfaces, keeping the order.
  void RemoveHidden(const FeatureMap& map, const Eigen::Vector3d& p_GC);

  const CameraModel* camera_;
  VisibilityLimits limits_;
  bool bounded_ = false;
  double x_min_ = 0, x_max_ = 0, y_min_ = 0, y_max_ = 0;  // normalised extents, with margin
  // Outward unit normals of the four side planes (through the camera centre), in C.
  Eigen::Vector3d side_normals_[4];

  // The non-empty cells of the last query's world box (VisitCells), valid while the map's stamp is
  // box_cells_stamp_ (instance 0 at first: no map has it).
  FeatureMap::Stamp box_cells_stamp_;
  Eigen::Vector3i box_lo_, box_hi_;
  std::vector<const FeatureMap::Cell*> box_cells_;

  size_t last_scanned_ = 0;
  size_t num_candidates_ = 0;
  uint32_t
      scan_hits_[FeatureMap::CellBlock::kCapacity];  // offsets in a block passing the float pass
  CameraFromWorld to_camera_;                        // of the current query
  // The points passing the float pass: where their position is stored (in a cell), map index.
  std::vector<const Eigen::Vector3d*> candidate_p_G_;
  std::vector<uint32_t> candidate_index_;
  std::vector<Eigen::Vector2d> candidate_uv_;
  std::vector<uint8_t> candidate_valid_;
  std::vector<VisiblePoint> visible_;  // capacity buffer: the result is its first num_visible_
  size_t num_visible_ = 0;
  // RemoveHidden's scratch: the visible points' positions and whether each is in sight.
  std::vector<Eigen::Vector3d> sight_points_;
  std::vector<uint8_t> sight_clear_;
};

}  // namespace visim

#endif  // VISIM_FEATURES_VISIBILITY_H_
