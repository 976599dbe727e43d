#pragma once
/// \file gradients.hpp
/// System `gradients` — after the depth solve, at x^{n+1} (seed Algorithm 5, eq. 13; scheme.md §9.4, §10):
///   α_i = −Σ_j m_j r W'(r, h_i) − Σ_images m^M r W'(r, h_i)      (final h, gather form)
///   M_i = −Σ_j V_j ∇_iW(x_ij, h_i) ⊗ x_ij,  L_i = M_i⁻¹             (fluid-only correction matrix)
///   ∇φ_i = L_i Σ_j V_j (φ_j − φ_i) ∇_iW(x_ij, h_i),  φ ∈ {u, v, d},  V_j = m_j/ρ_j,  r < κh_i
///   with numerics.pressure = "surface_gradient" also φ = η = d + b (b the bed at the fluid particle), the
///   surface gradient of the well-balanced pressure term (internal_forces.hpp): zero for a flat surface at any
///   particle arrangement, a shoreline or a wall included, since L_i makes the sum exact for linear fields; where
///   L_i falls back to I (too few neighbours) ∇̃η is the bed gradient (a lone particle's surface follows the bed);
///   an open-boundary buffer particle o enters with η_o = d_o + b_o, its bed taken on the plane of particle i's
///   bed, b_o = b_i + ∇b_i · (x_o − x_i) (buffer particles carry no bed of their own; exact on a planar bed, and
///   second order in r_io on a curved one, where bed_interpolation's ∇b_i is itself a kernel average)
/// One fused pass over the fluid-fluid list (α, M and the three gradients read the same neighbours).
///
/// Reads:  fluid/position_x, position_y, mass, density, depth, smoothing_length, velocity_x, velocity_y,
///         reference_mass, reference_smoothing_length; virtual/* (with walls; bed_gradient_x, _y with walls and
///         bed particles: images follow the bed along the wall); open_boundary/* (with open
///         boundaries); neighbours/fluid_fluid, fluid_virtual, fluid_open_boundary; solver/settings; with the
///         surface gradient fluid/bed_elevation, bed_gradient_x, bed_gradient_y.
/// Writes: fluid/alpha, grad_depth_{x,y}, grad_u_{x,y}, grad_v_{x,y}; with the surface gradient
///         grad_surface_{x,y}; correction_matrix where the fluid set
///         has that column (each L_i is applied as it is computed and no system reads it back, so the solver
///         stores it only for an output that writes it: 32 B per particle otherwise saved); the work-array pool
///         engine/scratch (V = m/ρ of every row, real slot 2, while it runs).
/// Phase:  gradients.   Timing group: C(t).
/// Choice (scheme.md §10 [!]): L and the gradients are always built, whichever density solver or splitting
/// setting is used (the splitting build of the code leaves L = 0, so MUSCL is inert there). Images enter α
/// only, as in the code. Open-boundary buffer particles (V_o = m_o/(ρw d_o)) enter α, M and the sums like
/// fluid neighbours, so a particle at the inlet has a full support; the code adds them to the gradients
/// uncorrected and leaves them out of L, which skews L there (scheme.md §10, §21.5).

#include "engine/system.hpp"

namespace swsph::systems {

/// The gradients system.
class gradients final : public engine::system {
 public:
  /// `walls`: whether a virtual set exists; `open`: whether an open-boundary buffer set exists; `bed`: bed
  /// particles exist, so the images follow the bed along the wall (reads bed_gradient_*; virtual_images.hpp);
  /// `surface`: also the surface gradient ∇̃η (numerics.pressure = "surface_gradient").
  explicit gradients(bool walls, bool open = false, bool bed = false, bool surface = false)
      : walls_(walls), open_(open), bed_(bed), surface_(surface) {}
  std::string name() const override { return "gradients"; }
  engine::phase phase() const override { return engine::phase::gradients; }
  engine::timing_group group() const override { return engine::timing_group::depth; }
  void declare(engine::access& a) const override;
  void attach(engine::world& w) override;
  void run(engine::step_context& ctx) override;

 private:
  bool walls_, open_, bed_, surface_;
};

}  // namespace swsph::systems
