#pragma once
/// @file
/// The teams of findings 23, 24, 25 and 34 (docs/findings.md), shared by the unit tests (the float cells),
/// properties (the sampling oracles) and properties/exact (the exact certificate of every cell).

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

/// Finding 25: five robots within 2e-5 m of a corner of a 24 m triangle. Robot 13's
/// (index 3) wall crossing of robot 4's branch lies within the tolerance of robot 1's branch,
/// which meets the wall at a shallow angle, and 8e-7 m (3.4 × the tolerance) along the wall from
/// the corner of U_i; it used to be kept.
inline RegressionTeam ShallowCorner() {
  const double rho = 1.0684089574347708e-06;
  return {{{11.223737854211747, 23.602064928511808}, {-2.349018032626903, 3.9088155081629061},
           {7.3087619436696505, -0.28938730328636275}},
          {{7, {-2.3490154341977041, 3.9088184511866322}, rho},
           {10, {6.6304273313717488, 2.4040863740070346}, rho},
           {4, {-2.3489972501042402, 3.9088218998688111}, rho},
           {13, {-2.349007447757173, 3.9088228332696655}, rho},
           {1, {-2.3489996935630075, 3.9088223929297405}, rho}}};
}

/// Finding 34: two robots 1e-9 m from touching (ρ = 4.49 m), both 1e-8 m below the top wall of
/// a 9.7 m × 2 m box, robot 0 2e-6 m from its right wall. Robot 0's needle bite crosses the top
/// wall 5e-8 m right of it and the right wall 6.1e-8 m below it; written about robot 1 (index
/// 0), the wall quadratics lost both crossings and C_1 was cut along a diagonal of the box.
inline RegressionTeam NeedleIntoACorner() {
  const double rho = 4.4933745025890692;
  return {{{-13.743561593268424, -50}, {-3.9999880876674343, -50}, {-3.9999880876674343, -48},
           {-13.743561593268424, -48}},
          {{1, {-12.986739079879721, -48.000000012004143}, rho}, {0, {-3.9999900737015803, -48.000000009946717}, rho}}};
}

/// ρ = 0 and robots 17 and 36 6e-6 m apart at a corner, 6 m from robot 37 (index 4): the corner
/// of C_37 on robot 23's bisector is kept from robot 36's crossing, 6.2e-7 m (the tolerance) from
/// robot 17's; with the dilation C_37 is 2.37 × the tolerance from V_37, within (1 + √2).
inline RegressionTeam NearlyParallelBisectors() {
  return {{{-50, -50}, {-1.9699517204662342, -50}, {-1.9699517204662342, -11.276082302263497},
           {-50, -11.276082302263497}},
          {{13, {-34.39951797499739, -50}, 0.0},
           {17, {-49.999999839511275, -11.276101221010668}, 0.0},
           {23, {-43.469591615808696, -14.837990287294794}, 0.0},
           {36, {-49.99999922498284, -11.276094992492647}, 0.0},
           {37, {-46.47515629570727, -16.049111333124955}, 0.0},
           {40, {-49.999999951969954, -49.99988359789679}, 0.0}}};
}

}  // namespace cuvtrack::geometry::test
