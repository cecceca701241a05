#include "core/geometry/angles.h"

#include <cmath>
#include <numbers>

namespace cuvtrack::geometry {

double LibraryRemainderTwoPi(double angle) { return std::remainder(angle, 2.0 * std::numbers::pi); }

}  // namespace cuvtrack::geometry
