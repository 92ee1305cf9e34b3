#include "sim/spatial_grid.h"

#include <algorithm>
#include <cmath>

namespace formica::sim {

namespace {

// Enough for a 4 km square at 2 m cells; a larger spread coarsens the cells instead.
constexpr double kMaxCells = 4.0e6;

}  // namespace

void SpatialGrid::build(std::span<const Footprint> items, double cell_size) {
  boxes_.resize(items.size());
  stamps_.assign(items.size(), 0);
  query_stamp_ = 0;
  big_.clear();
  items_.clear();
  nx_ = nz_ = 0;
  if (items.empty()) return;

  Vec2 lo{INFINITY, INFINITY}, hi{-INFINITY, -INFINITY};
  for (size_t i = 0; i < items.size(); ++i) {
    const Footprint& f = items[i];
    Vec2 ext{f.radius, f.radius};
    if (f.shape == Footprint::Shape::Box) {
      const Vec2 v = left_of(f.axis);
      ext = {f.half_length * std::abs(f.axis.x) + f.half_width * std::abs(v.x),
             f.half_length * std::abs(f.axis.z) + f.half_width * std::abs(v.z)};
    }
    boxes_[i] = {f.center - ext, f.center + ext};
    lo = {std::min(lo.x, boxes_[i].lo.x), std::min(lo.z, boxes_[i].lo.z)};
    hi = {std::max(hi.x, boxes_[i].hi.x), std::max(hi.z, boxes_[i].hi.z)};
  }

  cell_ = cell_size;
  const double w = hi.x - lo.x, h = hi.z - lo.z;
  while ((std::floor(w / cell_) + 1) * (std::floor(h / cell_) + 1) > kMaxCells) cell_ *= 2;
  origin_ = lo;
  nx_ = static_cast<int>(w / cell_) + 1;
  nz_ = static_cast<int>(h / cell_) + 1;

  const auto range = [this](const Box& b, int& x0, int& x1, int& z0, int& z1) {
    x0 = static_cast<int>((b.lo.x - origin_.x) / cell_);
    x1 = std::min(nx_ - 1, static_cast<int>((b.hi.x - origin_.x) / cell_));
    z0 = static_cast<int>((b.lo.z - origin_.z) / cell_);
    z1 = std::min(nz_ - 1, static_cast<int>((b.hi.z - origin_.z) / cell_));
  };

  // Counting sort into compressed rows: one pass to count, one to place.
  cell_start_.assign(static_cast<size_t>(nx_) * nz_ + 1, 0);
  for (uint32_t i = 0; i < boxes_.size(); ++i) {
    int x0, x1, z0, z1;
    range(boxes_[i], x0, x1, z0, z1);
    if ((x1 - x0 + 1) * (z1 - z0 + 1) > kMaxCellsPerItem) {
      big_.push_back(i);
      continue;
    }
    for (int cz = z0; cz <= z1; ++cz) {
      for (int cx = x0; cx <= x1; ++cx) ++cell_start_[static_cast<size_t>(cz) * nx_ + cx + 1];
    }
  }
  for (size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  items_.resize(cell_start_.back());
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  size_t next_big = 0;
  for (uint32_t i = 0; i < boxes_.size(); ++i) {
    if (next_big < big_.size() && big_[next_big] == i) {
      ++next_big;
      continue;
    }
    int x0, x1, z0, z1;
    range(boxes_[i], x0, x1, z0, z1);
    for (int cz = z0; cz <= z1; ++cz) {
      for (int cx = x0; cx <= x1; ++cx) items_[fill_[static_cast<size_t>(cz) * nx_ + cx]++] = i;
    }
  }
}

size_t SpatialGrid::memory_bytes() const {
  return boxes_.capacity() * sizeof(Box) +
         (cell_start_.capacity() + items_.capacity() + big_.capacity() + stamps_.capacity()) *
             sizeof(uint32_t);
}

}  // namespace formica::sim
