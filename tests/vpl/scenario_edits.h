// Edits the VPL behaviour tests make to an imported scenario before running it
// (tests/vpl/behaviour_test.cpp, tests/vpl/services_test.cpp).
#pragma once

#include <nlohmann/json.hpp>

namespace formica::vpl::testing {

/// A crate pushed against the robot's front bumper at 1 s and carried off at 1.5 s.
inline void push_a_crate_against_the_bumper(nlohmann::json& s) {
  s["world"]["obstacles"].push_back({{"name", "crate"},
                                     {"shape", "box"},
                                     {"length", 0.3},
                                     {"width", 1.0},
                                     {"height", 0.5},
                                     {"pose", {{"x", 0.0}, {"z", 2.0}}}});
  s["events"] = nlohmann::json::array({{{"at", 1.0},
                                        {"do", "move_obstacle"},
                                        {"obstacle", "crate"},
                                        {"pose", {{"x", 0.0}, {"z", 0.36}}}},
                                       {{"at", 1.5},
                                        {"do", "move_obstacle"},
                                        {"obstacle", "crate"},
                                        {"pose", {{"x", 0.0}, {"z", 3.0}}}}});
}

}  // namespace formica::vpl::testing
