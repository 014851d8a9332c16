#include "features/feature_map.h"

#include <algorithm>
#include <atomic>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "features/cell_scan.h"

namespace visim {

static_assert(FeatureMap::CellBlock::kCapacity % kCellScanLanes == 0,
              "the cell scan reads whole lane groups of a block");

FeatureMap::FeatureMap(double cell_size)
    : cell_size_(cell_size),
      inv_cell_size_(1.0 / cell_size),
      stamp_(NewStamp()),
      inv_local_step_(1.0 / (cell_size * kCellLocalStepFraction)) {
  VISIM_CHECK(cell_size > 0.0 && std::isfinite(cell_size)) << "cell size " << cell_size;
}

// A moved map keeps its stamp (its cells did not move in memory); the source is left empty, with
// a new one.
FeatureMap::FeatureMap(FeatureMap&& other) noexcept : FeatureMap(other.cell_size_) {
  *this = std::move(other);
}

FeatureMap& FeatureMap::operator=(FeatureMap&& other) noexcept {
  if (this == &other) return *this;
  cell_size_ = other.cell_size_;
  inv_cell_size_ = other.inv_cell_size_;
  origin_cell_ = other.origin_cell_;
  stamp_ = other.stamp_;
  positions_ = std::move(other.positions_);
  ids_are_indices_ = other.ids_are_indices_;
  ids_ = std::move(other.ids_);
  ids_ascending_ = other.ids_ascending_;
  max_id_ = other.max_id_;
  index_of_id_ = std::move(other.index_of_id_);
  cell_of_key_ = std::move(other.cell_of_key_);
  cells_ = std::move(other.cells_);
  blocks_ = std::move(other.blocks_);
  inv_local_step_ = other.inv_local_step_;
  other.Clear();
  return *this;
}

void FeatureMap::Clear() {
  origin_cell_.setZero();
  positions_.clear();
  ids_are_indices_ = true;
  ids_.clear();
  ids_ascending_ = true;
  max_id_ = 0;
  index_of_id_.clear();
  cell_of_key_.clear();
  cells_.clear();
  blocks_.clear();
  stamp_ = NewStamp();
}

FeatureMap::Stamp FeatureMap::NewStamp() {
  static std::atomic<uint64_t> next{1};
  return Stamp{next.fetch_add(1, std::memory_order_relaxed), 0};
}

Eigen::Vector3i FeatureMap::CellOf(const Eigen::Vector3d& p_G) const {
  return ((p_G * inv_cell_size_).array().floor() - origin_cell_.array()).cast<int>();
}

int64_t FeatureMap::Key(const Eigen::Vector3i& cell) {
  constexpr int64_t kMask = (int64_t{1} << kCellBits) - 1;
  return ((static_cast<int64_t>(cell.x()) & kMask) << (2 * kCellBits)) |
         ((static_cast<int64_t>(cell.y()) & kMask) << kCellBits) |
         (static_cast<int64_t>(cell.z()) & kMask);
}

absl::Status FeatureMap::Add(uint64_t id, const Eigen::Vector3d& p_G) {
  if (id > kMaxFeatureId) {
    return absl::OutOfRangeError(absl::StrCat("map point id ", id, " is above ", kMaxFeatureId,
                                              " (2^63 - 1), the largest id the outputs hold"));
  }
  if (!p_G.allFinite()) {
    return absl::OutOfRangeError(absl::StrCat("map point ", id, " at (", p_G.x(), ", ", p_G.y(),
                                              ", ", p_G.z(), ") is not finite"));
  }
  // Whole cells from the world's origin; a double holds them exactly, and an int the grid's.
  const Eigen::Vector3d world_cell = (p_G * inv_cell_size_).array().floor();
  constexpr double kMaxWorldCell = 1 << 30;
  if (positions_.size() == 0) {
    if (world_cell.cwiseAbs().maxCoeff() > kMaxWorldCell) {
      return absl::OutOfRangeError(absl::StrCat(
          "map point ", id, " at (", p_G.x(), ", ", p_G.y(), ", ", p_G.z(), ") is beyond +-",
          kMaxWorldCell * cell_size_, " m from the world's origin (2^30 grid cells of ", cell_size_,
          " m): a larger feature_map.cell_size reaches farther"));
    }
    origin_cell_ = world_cell;
  }
  const double reach = kCellReach;
  const Eigen::Vector3d cell_from_first = world_cell - origin_cell_;
  if (!(cell_from_first.maxCoeff() < reach && cell_from_first.minCoeff() >= -reach)) {
    return absl::OutOfRangeError(absl::StrCat(
        "map point ", id, " at (", p_G.x(), ", ", p_G.y(), ", ", p_G.z(), ") is more than ",
        reach * cell_size_, " m along an axis from the map's first point (", position(0).x(), ", ",
        position(0).y(), ", ", position(0).z(), "; 2^20 grid cells of ", cell_size_,
        " m): a larger feature_map.cell_size reaches farther"));
  }
  if (positions_.size() >= std::numeric_limits<uint32_t>::max()) {
    return absl::ResourceExhaustedError("feature map is full (2^32 - 1 points)");
  }
  const uint32_t index = static_cast<uint32_t>(positions_.size());
  if (ids_ascending_ && index > 0 && id <= this->id(index - 1)) {
    // The first id out of order: from now on ids are looked up in a hash map.
    if (IndexOf(id) >= 0) {
      return absl::AlreadyExistsError(absl::StrCat("map point id ", id, " is used twice"));
    }
    index_of_id_.reserve(index + 1);
    for (uint32_t i = 0; i < index; ++i) index_of_id_.emplace(this->id(i), i);
    ids_ascending_ = false;
  }
  if (!ids_ascending_ && !index_of_id_.emplace(id, index).second) {
    return absl::AlreadyExistsError(absl::StrCat("map point id ", id, " is used twice"));
  }
  if (ids_are_indices_ && id != index) {
    for (uint32_t i = 0; i < index; ++i) ids_.push_back(i);
    ids_are_indices_ = false;
  }
  ++stamp_.version;
  positions_.push_back(p_G);
  if (!ids_are_indices_) ids_.push_back(id);
  max_id_ = std::max(max_id_, id);
  const Eigen::Vector3i cell = cell_from_first.cast<int>();  // CellOf(p_G)
  auto [it, inserted] = cell_of_key_.emplace(Key(cell), static_cast<uint32_t>(cells_.size()));
  if (inserted) cells_.push_back(Cell{cell, 0, 0, {}});
  Cell& c = cells_[it->second];
  if (c.blocks.empty() || blocks_[c.last_block].size == CellBlock::kCapacity) {
    c.last_block = static_cast<uint32_t>(blocks_.size());
    blocks_.push_back(CellBlock{});
    c.blocks.push_back(&blocks_[c.last_block]);
  }
  CellBlock& b = blocks_[c.last_block];
  const Eigen::Vector3d local = p_G - CellCenter(cell);
  b.index[b.size] = index;
  for (int axis = 0; axis < 3; ++axis) {
    b.local[axis][b.size] = QuantizeCellLocal(local(axis), inv_local_step_);
  }
  ++b.size;
  ++c.size;
  return absl::OkStatus();
}

int64_t FeatureMap::IndexOf(uint64_t id) const {
  if (ids_ascending_) {
    // Binary search for the first index whose id is >= `id`.
    size_t lo = 0, hi = size();
    while (lo < hi) {
      const size_t mid = lo + (hi - lo) / 2;
      if (this->id(mid) < id) {
        lo = mid + 1;
      } else {
        hi = mid;
      }
    }
    return lo < size() && this->id(lo) == id ? static_cast<int64_t>(lo) : -1;
  }
  auto it = index_of_id_.find(id);
  return it == index_of_id_.end() ? -1 : static_cast<int64_t>(it->second);
}

std::vector<uint32_t> FeatureMap::PointsInCell(const Eigen::Vector3i& cell) const {
  std::vector<uint32_t> indices;
  if (const Cell* c = FindCell(cell); c != nullptr) {
    for (const CellBlock* b : c->blocks)
      indices.insert(indices.end(), b->index, b->index + b->size);
  }
  return indices;
}

const FeatureMap::Cell* FeatureMap::FindCell(const Eigen::Vector3i& cell) const {
  auto it = cell_of_key_.find(Key(cell));
  return it == cell_of_key_.end() ? nullptr : &cells_[it->second];
}

}  // namespace visim
