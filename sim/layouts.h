// Random layouts of the paper's formation (issue 15): the leader and its three followers on
// ground they were not tuned to, as a scenario file with the invariants as its "expect".
// The property test (tests/sim/layouts_test.cpp) runs fixed seeds of these; `formica
// layouts` writes them as files for `formica test` (docs/cli.md, docs/paper.md).
//
//   auto text = random_layout(7, {}).dump(2);   // seed 7, diagrams beside diagrams/scenarios
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

namespace formica::sim {

/// What a layout may vary, with the ranges as defaults.
struct LayoutOptions {
  std::string leader_diagram = "../leader.diagram.json";  // as the file names it
  std::string follower_diagram = "../follower.diagram.json";
  double max_start_offset = 1.5;    // m, a follower from its slot, any heading
  double min_passage = 0.9;         // m, free width between the blocks
  double max_passage = 2.5;         // m
  double max_passage_offset = 0.5;  // m, from the leader's line, either side
  double leader_margin = 0.1;       // m kept on each side of the leader's body
  double min_speed = 0.3;           // of full forward stick
  double max_speed = 0.9;           // of full forward stick
  double min_turn = 0.05;           // turn stick of the operator's gentle turn, either way
  double max_turn = 0.2;            // (radius: 1 m / stick, so 5 m at the tightest)
};

/// The scenario (formica-scenario/1) of one random layout: the leader at the origin heading
/// +Z at a random speed, the followers up to max_start_offset from their slots of the
/// square, one or two passages ahead on the leader's line, a gentle turn after them, and an
/// "expect" section with the invariants (0 collisions, everybody within 6 m of the leader
/// at the end, nobody stopped for more than 10 s while the leader moves, the formation
/// error under 0.35 m within 10 s of each re-formed square). The same seed gives the same text.
nlohmann::ordered_json random_layout(uint64_t seed, const LayoutOptions& options);

}  // namespace formica::sim
