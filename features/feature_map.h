#ifndef VISIM_FEATURES_FEATURE_MAP_H_
#define VISIM_FEATURES_FEATURE_MAP_H_

// The 3D point map: points with ids, plus a uniform hash grid over space so that a camera query
// touches only the cells near its frustum (cost proportional to the points near the camera, not
// to the map size).

#include <cstdint>
#include <limits>
#include <vector>

#include "Eigen/Core"
#include "absl/container/flat_hash_map.h"
#include "absl/status/status.h"
#include "base/chunked_array.h"

namespace visim {

// The largest feature id a run writes: the files hold ids as int64 (features.csv, pointcloud0),
// as pandas, numpy and most estimators read them, so a larger one would come out negative.
inline constexpr uint64_t kMaxFeatureId = std::numeric_limits<int64_t>::max();

class FeatureMap {
 public:
  // The default edge of a grid cell [m]. A query pays per cell it visits (a hash lookup and a
  // setup) and per point in those cells (a 4- or 8-wide float test, cell_scan.h); with OpenVINS's
  // 5-7 m depths, 5 m cells cost least (camera_benchmark: tum_corridor and the udel-scale drive are
  // both fastest near 5 m, and the per-frame cost stays flat as the map grows).
  static constexpr double kDefaultCellSize = 5.0;

  // `cell_size` [m] is the edge of a grid cell.
  explicit FeatureMap(double cell_size = kDefaultCellSize);

  FeatureMap(FeatureMap&& other) noexcept;
  FeatureMap& operator=(FeatureMap&& other) noexcept;

  // Adds a point. AlreadyExists if `id` is taken, OutOfRange if it is above kMaxFeatureId or the
  // point is not finite or lies beyond the grid's reach: +-2^20 cells on each axis around the
  // cell of the map's first point (5243 km with 5 m cells), so a map far from the origin (UTM or
  // Earth-centred coordinates) fits as well as one beside it.
  absl::Status Add(uint64_t id, const Eigen::Vector3d& p_G);

  size_t size() const { return positions_.size(); }
  bool empty() const { return positions_.empty(); }
  // By dense index 0..size()-1 (insertion order). A position's address is stable: the map never
  // moves a point it holds.
  const Eigen::Vector3d& position(size_t index) const { return positions_[index]; }
  uint64_t id(size_t index) const { return ids_are_indices_ ? index : ids_[index]; }
  // Index of `id`, or -1.
  int64_t IndexOf(uint64_t id) const;
  // The largest id, or 0 for an empty map (ids made unique per camera offset by max_id() + 1).
  uint64_t max_id() const { return max_id_; }
  double cell_size() const { return cell_size_; }
  size_t num_cells() const { return cells_.size(); }
  // Names this map's current contents: unique in the process, and new after every change, so a
  // query can keep cell pointers from an earlier query while the stamp is unchanged. An instance
  // number, new for every constructed or emptied map (a process-wide atomic counter), and a
  // version counted up by every Add() (a plain increment: Add() is the map generators' hot path).
  struct Stamp {
    uint64_t instance = 0;  // 0: no map
    uint64_t version = 0;
    bool operator==(const Stamp& o) const { return instance == o.instance && version == o.version; }
    bool operator!=(const Stamp& o) const { return !(*this == o); }
  };
  Stamp stamp() const { return stamp_; }

  // Grid cell of a point. Cells are counted from the cell of the map's first point (origin_cell).
  Eigen::Vector3i CellOf(const Eigen::Vector3d& p_G) const;
  // Centre of a cell.
  Eigen::Vector3d CellCenter(const Eigen::Vector3i& cell) const {
    return (cell.cast<double>() + origin_cell_ + Eigen::Vector3d::Constant(0.5)) * cell_size_;
  }
  // The cell of the map's first point, in cells from the world's origin (whole numbers; zero for
  // an empty map): grid cell c covers world cell c + origin_cell().
  const Eigen::Vector3d& origin_cell() const { return origin_cell_; }
  // Up to kCapacity points of one cell, in the order they were added: the input of a query's
  // conservative first pass (cell_scan.h), which streams through the quantised offsets; only the
  // few points they let through are looked up in the map (by index) for the exact test. 10 bytes
  // a point, in blocks of a shared pool instead of a growing array per cell: a cell wastes at
  // most one block's unused part, and the map never copies a cell's points to grow it.
  struct CellBlock {
    static constexpr size_t kCapacity = 32;  // a multiple of kCellScanLanes
    uint32_t size = 0;
    uint32_t index[kCapacity] = {};  // map indices
    // (position - CellCenter) / step, rounded (QuantizeCellLocal), one array per axis.
    int16_t local[3][kCapacity] = {};
  };
  // A non-empty grid cell: its blocks, in the order they were filled (a block never moves).
  struct Cell {
    Eigen::Vector3i cell;
    uint32_t size = 0;        // points
    uint32_t last_block = 0;  // the block being filled, in the map's pool
    std::vector<const CellBlock*> blocks;
  };
  // The cell, or null if it holds no point; valid until the next Add().
  const Cell* FindCell(const Eigen::Vector3i& cell) const;
  // Indices of the points in `cell`, in the order they were added (empty if none).
  std::vector<uint32_t> PointsInCell(const Eigen::Vector3i& cell) const;

  // Visits every non-empty cell: visit(const Cell&).
  template <typename Visitor>
  void ForEachCell(Visitor&& visit) const {
    for (const Cell& c : cells_) visit(c);
  }

  // Every cell's coordinates lie in [-kCellReach, kCellReach) (Add refuses points beyond).
  // Cell coordinates are relative to origin_cell().
  static constexpr int kCellReach = 1 << 20;

 private:
  static constexpr int kCellBits = 21;
  static_assert(kCellReach == 1 << (kCellBits - 1), "the keys hold every cell in reach");
  static int64_t Key(const Eigen::Vector3i& cell);

  static Stamp NewStamp();
  // Empties the map (a moved-from map ends up so).
  void Clear();

  double cell_size_;
  double inv_cell_size_;
  // Set by the first Add (whole numbers of cells): the grid's 21-bit cell keys then reach 2^20
  // cells around the map, wherever in the world it lies.
  Eigen::Vector3d origin_cell_ = Eigen::Vector3d::Zero();
  Stamp stamp_;
  // Chunked, not vectors: a map of a long drive holds millions of points, added one at a time; a
  // vector would copy them at every doubling and keep up to twice their size.
  ChunkedArray<Eigen::Vector3d> positions_;
  // While every id equals its index (generators number their points 0, 1, 2, ...) no id is
  // stored: id(i) is i. The first other id fills ids_ with the indices so far.
  bool ids_are_indices_ = true;
  ChunkedArray<uint64_t> ids_;
  // While every id has been larger than the one before, the ids are sorted: a duplicate is
  // impossible and IndexOf() is a binary search, so no hash map is kept. The first id out of
  // order builds index_of_id_, used from then on.
  bool ids_ascending_ = true;
  uint64_t max_id_ = 0;
  absl::flat_hash_map<uint64_t, uint32_t> index_of_id_;
  absl::flat_hash_map<int64_t, uint32_t> cell_of_key_;  // key -> index into cells_
  std::vector<Cell> cells_;
  // In the heap, not in huge-page slabs like positions_: each array in slabs costs up to a huge
  // page of resident memory beyond its end, and the largest maps (num_pts 1000 on a long drive)
  // have no room for a second one under their memory bar; positions_, the larger array, saves
  // the most page faults.
  ChunkedArray<CellBlock, 8, /*kUseSlabs=*/false> blocks_;
  double inv_local_step_;  // 1 / (cell_size_ * kCellLocalStepFraction)
};

}  // namespace visim

#endif  // VISIM_FEATURES_FEATURE_MAP_H_
