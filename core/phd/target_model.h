#pragma once
/// @file
/// Target models of the PHD prediction, eq. (10a): motion f(x | ξ), survival p_s, birth b(x).

#include <span>
#include <utility>
#include <vector>

#include "core/phd/particle_grid.h"

namespace cuvtrack::phd {

/// Motion model f(x | ξ).
enum class MotionKind {
  /// f(x | ξ) = δ(x − ξ): targets do not move.
  kStatic,
  /// Random walk with maximum speed: a normalized kernel over the grid offsets o with
  /// ‖o‖ ≤ v_max Δt (see MotionKernel).
  kRandomWalk,
};

/// Weight profile of the random-walk kernel over its offsets.
enum class KernelProfile {
  /// K(o) ∝ 1 for every admissible offset.
  kUniform,
  /// K(o) ∝ exp(−‖o‖² / (2σ²)), σ = gaussian_sigma_fraction · v_max Δt, truncated at
  /// ‖o‖ ≤ v_max Δt.
  kTruncatedGaussian,
};

/// Birth PHD b(x).
enum class BirthKind {
  /// b ≡ 0.
  kNone,
  /// b spread evenly over all particles: b_id = β / N.
  kUniform,
  /// b spread evenly over the M particles whose centres lie within `boundary_width` of the
  /// grid boundary: b_id = β / M there, 0 elsewhere (targets enter through the boundary).
  kBoundary,
};

/// Parameters of the target models. The defaults are the dynamic-target case;
/// StaticTargetParams() gives the static case of Sec. 5.2.1.
struct TargetModelParams {
  /// Motion model. Default random walk (ours: the paper defers to Dames 2020).
  MotionKind motion = MotionKind::kRandomWalk;
  /// Maximum target speed v_max in m/s. Default 1 m/s (paper, Sec. 5.2.2).
  double max_speed = 1.0;
  /// Filter step Δt in s. Default 1 s (ours, docs/design.md §6 for estimation runs).
  double time_step = 1.0;
  /// Kernel profile. Default uniform (ours).
  KernelProfile profile = KernelProfile::kUniform;
  /// σ / (v_max Δt) of the truncated Gaussian profile. Default 0.5 (ours).
  double gaussian_sigma_fraction = 0.5;
  /// Survival probability p_s, constant over the field. Default 0.99 (ours; docs/design.md §6:
  /// "slightly below 1" for dynamic targets).
  double survival = 0.99;
  /// Birth model. Default along the boundary (ours, docs/design.md §6).
  BirthKind birth = BirthKind::kBoundary;
  /// Expected number of births per step β = Σ_id b_id. Default 0.01 (ours).
  double birth_rate = 0.01;
  /// Width of the boundary band for BirthKind::kBoundary, in m. Default 1 m (ours: the outer
  /// ring of 1 m cells).
  double boundary_width = 1.0;
};

/// Static targets (Sec. 5.2.1): no motion, p_s = 1, no births.
[[nodiscard]] TargetModelParams StaticTargetParams();

/// Dynamic targets (Sec. 5.2.2): the TargetModelParams defaults.
[[nodiscard]] TargetModelParams DynamicTargetParams();

/// One offset of the motion kernel in grid cells, with its probability K(o).
struct KernelOffset {
  /// Offset along x in cells.
  int dx = 0;
  /// Offset along y in cells.
  int dy = 0;
  /// K(o), with Σ_o K(o) = 1.
  double weight = 0.0;
};

/// The prediction (10a) on the grid:
///   v̄_i = b_i + Σ_o K(o) · p_s · v_{i−o},
/// summed over the kernel offsets o in their fixed canonical order (dy, then dx ascending),
/// sources i − o outside the grid contributing nothing.
///
/// The kernel is a proper probability kernel on the unbounded grid, Σ_o K(o) = 1, over the
/// offsets o = (dx, dy) h with ‖o‖ ≤ v_max Δt (1 + 10⁻⁹), so a target moves at most the
/// maximum travel per step. Mass that a kernel sends off the grid is lost (the targets left
/// the environment); no mass enters from outside except through the birth PHD. With the paper's
/// v_max Δt = 1 m on a 1 m grid the kernel has the five offsets (0, 0), (±1, 0), (0, ±1).
class TargetModel {
 public:
  /// @throws std::invalid_argument naming the parameter for v_max < 0, Δt ≤ 0, p_s ∉ [0, 1],
  /// β < 0, a boundary width < 0, σ fraction ≤ 0, or non-finite values.
  TargetModel(const TargetModelParams& params, const ParticleGrid& grid);

  /// The parameters.
  [[nodiscard]] const TargetModelParams& params() const { return params_; }
  /// Kernel offsets in canonical order; a single (0, 0, 1) for static targets.
  [[nodiscard]] std::span<const KernelOffset> kernel() const { return kernel_; }
  /// Largest |dx| or |dy| of the kernel: the support radius in cells.
  [[nodiscard]] int kernel_radius_cells() const { return kernel_radius_; }
  /// Maximum travel per step v_max Δt in m (0 for static targets).
  [[nodiscard]] double max_travel() const;
  /// Birth weights b_id, indexed by particle id.
  [[nodiscard]] std::span<const double> birth() const { return birth_; }

  /// v̄_id = b_id + Σ_o K(o) p_s prior(id − o) for one particle, `prior(source_id)` giving
  /// v^{t−1} at the in-grid sources; the same arithmetic in the same order wherever it is
  /// called, so a distributed prediction reproduces the centralized one bit for bit.
  template <class Prior>
  [[nodiscard]] double PredictAt(int id, Prior&& prior) const {
    const int column = grid_.Column(id);
    const int row = grid_.Row(id);
    double sum = 0.0;
    for (const KernelOffset& o : kernel_) {
      const int source_column = column - o.dx;
      const int source_row = row - o.dy;
      if (grid_.InGrid(source_column, source_row)) {
        sum += o.weight * (params_.survival * prior(grid_.Id(source_column, source_row)));
      }
    }
    return birth_[static_cast<std::size_t>(id)] + sum;
  }

  /// v̄ = PredictAt(id, prior) for the ids of the columns columns[k].first … columns[k].second
  /// of the rows first_row + k, ascending, written to `out` in that order, `prior` given on
  /// `window` (it must hold every in-grid source of these ids). Interior particles (all sources
  /// in the grid) by slot offsets: the same terms in the same order as PredictAt, so the same
  /// bits. Predict runs it on the whole grid; agent::PhdAgent on its cell.
  void PredictRows(int first_row, std::span<const std::pair<int, int>> columns, const GridWindow& window,
                   std::span<const double> prior, double* out) const;

  /// (10a) for every particle: v̄ = Predict(v^{t−1}).
  /// @throws std::invalid_argument ("prior") if the size is not the grid's.
  [[nodiscard]] std::vector<double> Predict(std::span<const double> prior) const;

 private:
  TargetModelParams params_;
  ParticleGrid grid_;
  std::vector<KernelOffset> kernel_;
  int kernel_radius_ = 0;
  std::vector<double> birth_;
};

}  // namespace cuvtrack::phd
