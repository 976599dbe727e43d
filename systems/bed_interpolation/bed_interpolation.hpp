#pragma once
/// \file bed_interpolation.hpp
/// System `bed_interpolation` — the bed at the fluid particles from bed particles (seed Algorithm 2,
/// eqs. 11-12 and 5-6; scheme.md §8), at the particles' current positions:
///   b_i = Σ_b b_b W_ib V_b / S_i,  S_i = Σ_b W_ib V_b            (Shepard / CSPM, eq. 11-12)
///   M_i = −Σ_b V_b ∇_iW(x_ib, h_b) ⊗ x_ib,  L_i = M_i⁻¹           (correction matrix, eq. 5-6)
///   ∇b_i = Σ_b V_b (b_b − b_i) L_i ∇_iW(x_ib, h_b)                (corrected gradient)
///   K_i = Σ_b V_b ((d_m+2) x_ib⊗x_ib / s − I)(b_i − b_b)(x_ib · L_i∇_iW)/s,  s = r² + ε²   (curvature, eq. 4)
///   n_i = Σ_b V_b n_b W_ib / S_i                                   (Manning)
/// with W_ib = W(r_ib, h_b), the bed particle's own h.
///
/// Reads:  fluid/position_x, position_y; bed/position_x, position_y, bed_elevation, manning,
///         smoothing_length, area; neighbours/fluid_bed; solver/settings; fluid/mass.
/// Writes: fluid/bed_elevation, bed_gradient_x, bed_gradient_y, bed_curvature, manning; fluid/lost (the
///         removed particles' count and mass: water lost, systems/commands/lost_fluid.hpp).
/// Phase:  bed.   Timing group: C(t) (the seed counts the bed with the depth stage).
/// Choices (scheme.md §21): the code computes b_i after the drift and ∇b, K, n at the start of the next step
/// at the same positions — computed here once, after the drift, which is the same thing. A fluid particle with
/// no bed particle within reach (S_i = 0) is removed in the code; here it is queued for deletion through the
/// command buffer (applied at the next barrier), reported as `fluid_without_bed`, tallied as lost fluid
/// (the run then fails: water left other than through an open boundary), and gets b = 0, no slope and
/// no friction until then. In 1-D the curvature factor d_m + 2 is 3 and L is 1/M_xx.

#include "engine/system.hpp"

namespace swsph::systems {

/// The bed-interpolation system.
class bed_interpolation final : public engine::system {
 public:
  std::string name() const override { return "bed_interpolation"; }
  engine::phase phase() const override { return engine::phase::bed; }
  engine::timing_group group() const override { return engine::timing_group::depth; }
  void declare(engine::access& a) const override;
  void attach(engine::world& w) override;
  void run(engine::step_context& ctx) override;
};

}  // namespace swsph::systems
