// Issue 15's property test: the paper's leader and follower diagrams on 50 random layouts
// they were not tuned to (sim/layouts.h; fixed seeds 1 to 50): followers out of their
// slots, passages off the leader's line, one or two of them, leader speeds from 0.3 to 0.9
// of full, a gentle turn. Each layout's "expect" holds the invariants (0 collisions,
// everybody within 6 m of the leader at the end, nobody stopped for more than 10 s while
// the leader moves, the formation error under 0.35 m within 10 s of each square), checked by
// the one check `formica test` runs. One test a layout, so that ctest runs them in parallel.
// docs/paper.md, "Layouts it was not tuned to", has the pass rate over 500 seeds.
#include "sim/layouts.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "blocks/library.h"
#include "sim/expectations.h"
#include "sim/runner.h"
#include "sim/scenario.h"
#include "support/paths.h"

namespace formica::sim {
namespace {

// As if the file lay beside the shipped scenarios, whose diagrams it names.
std::string layout_path(uint64_t seed) {
  return (formica::testing::source_dir() / "diagrams" / "scenarios" /
          ("layout-" + std::to_string(seed) + ".scenario.json"))
      .string();
}

TEST(Layouts, TheSameSeedGivesTheSameLayoutAndAnotherSeedAnother) {
  EXPECT_EQ(random_layout(7, {}).dump(), random_layout(7, {}).dump());
  EXPECT_NE(random_layout(7, {}).dump(), random_layout(8, {}).dump());
}

TEST(Layouts, KeepTheIssuesRangesAndTheLeadersMargin) {
  for (uint64_t seed = 1; seed <= 200; ++seed) {
    const auto s = random_layout(seed, {});
    const auto& robots = s["robots"];
    ASSERT_EQ(robots.size(), 4u);
    const double slots[4][2] = {{0, 0}, {1.2, 0}, {0, -1.2}, {1.2, -1.2}};
    for (size_t i = 1; i < 4; ++i) {
      const double dx = robots[i]["start"]["x"].get<double>() - slots[i][0];
      const double dz = robots[i]["start"]["z"].get<double>() - slots[i][1];
      EXPECT_LE(std::hypot(dx, dz), 1.5 + 0.01) << "seed " << seed;
    }
    const double speed = s["operator"]["timeline"][1]["axes"]["forward"].get<double>();
    EXPECT_GE(speed, 0.3);
    EXPECT_LE(speed, 0.9);
    const auto& obstacles = s["world"]["obstacles"];
    ASSERT_TRUE(obstacles.size() == 2 || obstacles.size() == 4) << "seed " << seed;
    for (size_t i = 0; i < obstacles.size(); i += 2) {
      const double right = obstacles[i]["pose"]["x"].get<double>() + 0.5;     // inner edge
      const double left = obstacles[i + 1]["pose"]["x"].get<double>() - 0.5;  // inner edge
      EXPECT_GE(left - right, 0.9 - 1e-9) << "seed " << seed;
      EXPECT_LE(left - right, 2.5 + 1e-9) << "seed " << seed;
      EXPECT_LE(std::abs((left + right) / 2), 0.5 + 1e-9) << "seed " << seed;
      // The leader, 0.381 m wide, driven straight along x = 0, keeps 0.1 m on each side.
      EXPECT_GE(left, 0.1905 + 0.1 - 1e-9) << "seed " << seed;
      EXPECT_LE(right, -(0.1905 + 0.1) + 1e-9) << "seed " << seed;
    }
  }
}

class LayoutRun : public ::testing::TestWithParam<uint64_t> {};

TEST_P(LayoutRun, MeetsTheInvariants) {
  const uint64_t seed = GetParam();
  Diagnostics diags;
  auto spec = load_scenario_text(random_layout(seed, {}).dump(2), layout_path(seed), diags);
  ASSERT_TRUE(spec && !diags.has_errors()) << format_diagnostics(diags);
  ASSERT_TRUE(spec->expect.max_stopped && spec->expect.formation_recovers);
  ScenarioRunner runner(*spec, standard_library(), diags);
  ASSERT_TRUE(runner.ok()) << format_diagnostics(diags);
  ExpectationSink measure(*spec);
  runner.add_sink(measure);
  runner.run();
  runner.finish();
  const auto results = check_expectations(spec->expect, measure.measures());
  ASSERT_EQ(results.size(), 5u);  // the four invariants and max_faults
  for (const ExpectationResult& r : results) {
    EXPECT_TRUE(r.passed) << "seed " << seed << ": " << r.text() << " (" << r.message
                          << "); formica layouts --seed " << seed
                          << " --count 1 --out DIR writes it";
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, LayoutRun, ::testing::Range<uint64_t>(1, 51));

}  // namespace
}  // namespace formica::sim
