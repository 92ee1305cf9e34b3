// Plane geometry of footprints and the spatial grid.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sim/geometry2d.h"
#include "sim/random.h"
#include "sim/spatial_grid.h"

namespace formica::sim {
namespace {

TEST(Geometry, RayAgainstAnAxisAlignedBox) {
  const Footprint f = Footprint::box({0, 5}, 0, 2, 4);  // z in [4, 6], x in [-2, 2]
  EXPECT_DOUBLE_EQ(*ray_cast(f, {0, 0}, {0, 1}, 10), 4.0);
  EXPECT_FALSE(ray_cast(f, {0, 0}, {0, 1}, 3.9));
  EXPECT_FALSE(ray_cast(f, {0, 0}, {0, -1}, 10));
  EXPECT_FALSE(ray_cast(f, {3, 0}, {0, 1}, 10));
  EXPECT_DOUBLE_EQ(*ray_cast(f, {0, 5}, {1, 0}, 10), 0.0);  // from inside
  const double s = std::sqrt(0.5);
  EXPECT_NEAR(*ray_cast(f, {-4, 0}, {s, s}, 10), 4 * std::sqrt(2.0), 1e-12);
}

TEST(Geometry, RayAgainstARotatedBoxAndACircle) {
  // A unit square turned 45 degrees: its corner points at the origin from z = 3 - sqrt(0.5).
  const Footprint f = Footprint::box({0, 3}, std::numbers::pi / 4, 1, 1);
  EXPECT_NEAR(*ray_cast(f, {0, 0}, {0, 1}, 10), 3 - std::sqrt(0.5), 1e-12);
  const Footprint c = Footprint::circle({1, 1}, 0.5);
  EXPECT_NEAR(*ray_cast(c, {1, -2}, {0, 1}, 10), 2.5, 1e-12);
  EXPECT_FALSE(ray_cast(c, {1.6, -2}, {0, 1}, 10));
  EXPECT_DOUBLE_EQ(*ray_cast(c, {1, 1.2}, {0, 1}, 10), 0.0);
}

TEST(Geometry, DistancesBetweenFootprints) {
  const Footprint a = Footprint::box({0, 0}, 0, 2, 2);
  const Footprint b = Footprint::box({5, 0}, 0, 2, 2);
  EXPECT_DOUBLE_EQ(distance(a, b), 3.0);
  const Footprint diag = Footprint::box({3, 3}, 0, 2, 2);
  EXPECT_NEAR(distance(a, diag), std::sqrt(2.0), 1e-12);
  const Footprint turned = Footprint::box({0, 2.5}, std::numbers::pi / 4, 1, 1);
  EXPECT_NEAR(distance(a, turned), 1.5 - std::sqrt(0.5), 1e-12);
  EXPECT_EQ(distance(a, Footprint::box({1.5, 0}, 0.3, 2, 2)), 0.0);
  EXPECT_DOUBLE_EQ(distance(a, Footprint::circle({0, 4}, 1)), 2.0);
  EXPECT_DOUBLE_EQ(distance(Footprint::circle({0, 0}, 1), Footprint::circle({0, 4}, 1)), 2.0);
}

TEST(SpatialGrid, QueriesFindExactlyTheOverlappingItems) {
  Rng rng(1);
  std::vector<Footprint> items;
  for (int i = 0; i < 500; ++i) {
    items.push_back(Footprint::box({100 * rng.uniform(), 100 * rng.uniform()}, 6 * rng.uniform(),
                                   0.5 + rng.uniform(), 0.3));
  }
  items.push_back(Footprint::box({50, 50}, 0, 300, 0.2));  // long wall: the big list
  SpatialGrid grid;
  grid.build(items, 2.0);
  for (int q = 0; q < 50; ++q) {
    const Vec2 c{100 * rng.uniform(), 100 * rng.uniform()};
    const Vec2 lo = c - Vec2{5, 5}, hi = c + Vec2{5, 5};
    std::vector<uint32_t> found;
    grid.query(lo, hi, [&](uint32_t k) { found.push_back(k); });
    std::sort(found.begin(), found.end());
    EXPECT_TRUE(std::adjacent_find(found.begin(), found.end()) == found.end());
    // Everything that truly comes near the box must be found.
    for (uint32_t k = 0; k < items.size(); ++k) {
      const bool near = distance(items[k], Footprint::box(c, 0, 10, 10)) == 0;
      if (near) {
        EXPECT_TRUE(std::binary_search(found.begin(), found.end(), k)) << k;
      }
    }
  }
}

TEST(Random, NormalDeviatesAreReproducibleAndStandard) {
  Rng a(7), b(7);
  double sum = 0, sq = 0;
  for (int i = 0; i < 20000; ++i) {
    const double x = a.normal();
    EXPECT_EQ(x, b.normal());
    sum += x;
    sq += x * x;
  }
  EXPECT_NEAR(sum / 20000, 0, 0.03);
  EXPECT_NEAR(std::sqrt(sq / 20000), 1, 0.02);
  EXPECT_NE(derive_seed(1, 0, ServiceId::Gps), derive_seed(1, 1, ServiceId::Gps));
  EXPECT_NE(derive_seed(1, 0, ServiceId::Gps), derive_seed(1, 0, ServiceId::Laser));
}

TEST(Angles, WrapToTheHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(wrap_angle(std::numbers::pi), std::numbers::pi);
  EXPECT_DOUBLE_EQ(wrap_angle(-std::numbers::pi), std::numbers::pi);
  EXPECT_NEAR(wrap_angle(3 * std::numbers::pi / 2), -std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(heading_of(direction(0.7)), 0.7, 1e-12);
  EXPECT_NEAR(left_of(direction(0)).x, 1, 1e-12);
}

}  // namespace
}  // namespace formica::sim
