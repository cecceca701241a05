#pragma once
/// @file
/// The TurtleBot3 Burger's numbers the node and the simulator share (plain C++17, no types).

namespace cuvtrack::tb3 {

/// Its LiDAR (base_scan) sits 3.2 cm behind base_footprint, facing forward.
inline constexpr double kBurgerScanOffsetX = -0.032;

}  // namespace cuvtrack::tb3
