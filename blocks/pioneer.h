// The Pioneer 3-DX's constants that both the blocks (kinematics) and the world (its model of
// the robot) use. The world's full chassis description is sim/robot.h's ChassisDef, whose
// defaults are these; blocks see only what a behaviour may know about its robot.
#pragma once

namespace formica::pioneer3dx {

/// Wheel separation, from the paper (333.6 mm): the L of its equations 1-4.
inline constexpr double kWheelSeparation = 0.3336;

}  // namespace formica::pioneer3dx
