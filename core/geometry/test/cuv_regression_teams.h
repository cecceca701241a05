#pragma once
/// @file
/// The teams of README findings 23 and 24, shared by the unit tests (the float neighbours) and
/// properties/exact (the exact certificate of every cell).

#include <vector>

#include "core/geometry/types.h"

namespace cuvtrack::geometry::test {

/// An environment polygon and a team in it.
struct RegressionTeam {
  Polygon environment;
  std::vector<RobotEstimate> robots;
};

/// Finding 23: two robots packed 1.5e-6 m apart at a corner of E, seen from robot 7 (index 0)
/// 2.5 m away; CUV neighbours of robot 7: {1, 4}.
inline RegressionTeam PackedPairFarAway() {
  return {{{-5.4234154128035961, 19.232105944063338}, {-4.0260223582249672, 17.790528983359227},
           {0.5477929645879327, 15.256131779423159}, {5.466483757898347, 14.599123180763025},
           {6.3075164925241074, 15.178210034631302}, {5.402644988973444, 17.592805766176067},
           {4.1672422129178814, 18.669737773450343}, {2.7726876239610343, 19.587021899810811},
           {-1.8108859513681805, 21.438164568241707}, {-5.5278723241660321, 21.255076075471862}},
          {{7, {-3.3180871618045855, 19.453638924431367}, 0.14031177617404433},
           {4, {-1.8108863911267445, 21.438164503665565}, 5.0683001540322548e-07},
           {1, {-1.8108849979583068, 21.438163894690678}, 1.9265476081214885e-07}}};
}

/// Finding 24: four robots within 1e-4 m of a corner of a 70 m environment; CUV neighbours of
/// robot 4 (index 0): {1, 7, 10}.
inline RegressionTeam CrossingJustInsideACorner() {
  return {{{-27.983394066183369, -0.59951575418162051}, {-36.115407643780856, -9.2356222178723897},
           {-15.33189242682003, -35.946484928315243}, {4.7655955059623469, -33.636538351306356},
           {18.537776447584122, -27.515583687311722}, {32.268878862886964, -3.5437231301401155},
           {15.781284728354809, 9.1041294241545501}},
          {{4, {15.78127345260102, 9.10409148650003}, 0},
           {1, {15.781292124681924, 9.1040572263866348}, 3.9017969900043403e-14},
           {7, {15.781250786074052, 9.1041093571961014}, 2.5372642131436133e-14},
           {10, {15.781226879286129, 9.1041008579926146}, 2.5372642131436133e-14}}};
}

}  // namespace cuvtrack::geometry::test
