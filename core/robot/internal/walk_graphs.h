#pragma once
/// @file
/// The two overlap graphs a robot's FindExgSet walks run over (the `graph` id in a walk message).

namespace cuvtrack::robot::internal {

/// The owned cells of epoch t − 1: the walk that finds the suppliers E_i(C̃_i^t).
inline constexpr int kPreviousCells = 0;
/// The owned cells of epoch t: the walk that finds the scan holders E_i(F_i).
inline constexpr int kCurrentCells = 1;

}  // namespace cuvtrack::robot::internal
