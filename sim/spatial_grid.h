// A uniform grid over footprints, rebuilt from scratch whenever bodies have moved. The
// laser and the clearance metric ask it for the few footprints near a point instead of
// testing every body, so a scan costs the same with 4 robots as with 1024 at equal density.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "sim/geometry2d.h"

namespace formica::sim {

class SpatialGrid {
 public:
  /// Bins every footprint by its bounding box. Cells grow beyond `cell_size` if the items
  /// are so spread out that the grid would need more than a few million cells.
  void build(std::span<const Footprint> items, double cell_size);

  /// Calls visit(index) once for every item whose bounding box may overlap [lo, hi]
  /// (lo.x <= hi.x, lo.z <= hi.z), in a fixed order for a given build.
  template <class Visit>
  void query(Vec2 lo, Vec2 hi, Visit&& visit) const;

  size_t item_count() const { return boxes_.size(); }
  size_t memory_bytes() const;

 private:
  struct Box {
    Vec2 lo, hi;
  };
  // Items spanning more than this many cells (long walls) skip the grid and are visited by
  // every query, instead of being copied into hundreds of cells.
  static constexpr int kMaxCellsPerItem = 64;

  bool overlaps(uint32_t item, Vec2 lo, Vec2 hi) const {
    const Box& b = boxes_[item];
    return b.lo.x <= hi.x && b.hi.x >= lo.x && b.lo.z <= hi.z && b.hi.z >= lo.z;
  }
  bool first_visit(uint32_t item) const {
    if (stamps_[item] == query_stamp_) return false;
    stamps_[item] = query_stamp_;
    return true;
  }

  std::vector<Box> boxes_;
  std::vector<uint32_t> cell_start_;  // CSR: items of cell c are items_[start[c], start[c+1])
  std::vector<uint32_t> items_;
  std::vector<uint32_t> big_;
  std::vector<uint32_t> fill_;  // scratch of build(), kept to avoid reallocating
  Vec2 origin_;
  double cell_ = 1;
  int nx_ = 0;
  int nz_ = 0;
  // Duplicate suppression for items in several cells: an item is visited when its stamp
  // differs from the query's. Mutable because queries are logically const.
  mutable std::vector<uint32_t> stamps_;
  mutable uint32_t query_stamp_ = 0;
};

template <class Visit>
void SpatialGrid::query(Vec2 lo, Vec2 hi, Visit&& visit) const {
  if (boxes_.empty()) return;
  if (++query_stamp_ == 0) {
    std::fill(stamps_.begin(), stamps_.end(), 0);
    query_stamp_ = 1;
  }
  for (uint32_t item : big_) {
    if (overlaps(item, lo, hi)) visit(item);
  }
  if (nx_ == 0) return;
  const auto cell_of = [this](double v, double o, int n) {
    const double c = (v - o) / cell_;
    if (c < 0) return 0;
    if (c >= n) return n - 1;
    return static_cast<int>(c);
  };
  if (hi.x < origin_.x || hi.z < origin_.z || lo.x > origin_.x + nx_ * cell_ ||
      lo.z > origin_.z + nz_ * cell_) {
    return;
  }
  const int x0 = cell_of(lo.x, origin_.x, nx_), x1 = cell_of(hi.x, origin_.x, nx_);
  const int z0 = cell_of(lo.z, origin_.z, nz_), z1 = cell_of(hi.z, origin_.z, nz_);
  for (int cz = z0; cz <= z1; ++cz) {
    for (int cx = x0; cx <= x1; ++cx) {
      const size_t c = static_cast<size_t>(cz) * nx_ + cx;
      for (uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
        const uint32_t item = items_[k];
        if (first_visit(item) && overlaps(item, lo, hi)) visit(item);
      }
    }
  }
}

}  // namespace formica::sim
