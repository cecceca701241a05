#include "core/phd/random.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace cuvtrack::phd {
namespace {

constexpr double kTwoToMinus53 = 1.0 / 9007199254740992.0;
constexpr double kPoissonBlock = 10.0;
constexpr double kMaxPoissonMean = 1e6;

// One Poisson(λ) draw with small λ: smallest k with u < Σ_{i≤k} P(i).
int PoissonSmall(std::mt19937_64& rng, double mean) {
  const double u = UniformUnit(rng);
  double probability = std::exp(-mean);
  double cumulative = probability;
  int k = 0;
  while (u >= cumulative && probability > 0.0) {
    ++k;
    probability *= mean / k;
    cumulative += probability;
  }
  return k;
}

}  // namespace

double UniformUnit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * kTwoToMinus53; }

double UniformReal(std::mt19937_64& rng, double a, double b) { return a + (b - a) * UniformUnit(rng); }

geometry::Vec2 UniformInBox(std::mt19937_64& rng, const geometry::Vec2& lo, const geometry::Vec2& hi) {
  const double x = UniformReal(rng, lo.x(), hi.x());
  const double y = UniformReal(rng, lo.y(), hi.y());
  return {x, y};
}

double StandardNormal(std::mt19937_64& rng) {
  const double u1 = 1.0 - UniformUnit(rng);
  const double u2 = UniformUnit(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

int Poisson(std::mt19937_64& rng, double mean) {
  if (!(mean >= 0.0 && mean <= kMaxPoissonMean)) {
    throw std::invalid_argument("Poisson: mean must be finite and in [0, 1e6]");
  }
  if (mean == 0.0) return 0;
  const int blocks = static_cast<int>(std::ceil(mean / kPoissonBlock));
  const double block_mean = mean / blocks;
  int count = 0;
  for (int b = 0; b < blocks; ++b) count += PoissonSmall(rng, block_mean);
  return count;
}

}  // namespace cuvtrack::phd
