#pragma once
/// \file open_boundary_exchange.hpp
/// System `open_boundary_exchange` — particles crossing an open boundary change sets (Vacondio et al. 2012;
/// scheme.md §16.4), after the drift, through the command buffer (applied by `apply_commands` at the
/// topology barrier):
///   fluid → buffer: a fluid particle with ξ < 0 and 0 ≤ ζ ≤ ℓ of some boundary is removed; a buffer
///     particle with its state is created there unless another buffer particle (live, or created in this
///     step) lies within δ_min. A fluid particle outside the [domain] box (and past no boundary) is removed
///     too and tallied as lost fluid (fluid/lost: water lost, the run fails), not as outflow.
///   buffer → fluid: a buffer particle with ξ > 0 becomes a fluid particle (m_ref = m, h0 = h, d0 = d,
///     ρ = ρw d, α = d_m ρ, D = 0), and a replacement buffer particle is placed at ξ − 2Δ_k unless one lies
///     within δ_min; the new fluid particle starts as a copy of its nearest fluid neighbour, so every other
///     column (bed data, a plug-in's concentration) gets a zero-gradient inflow value. With no fluid within
///     4Δ_k of any boundary (inflow into a dry domain) the columns start at zero, except the bed of a flat
///     bed applied without bed particles (set_flat_bed): its elevation and Manning coefficient. With bed
///     particles the next bed_interpolation sets the bed columns.
///   buffer deletion: ξ < −2Δ_k, outside the lateral range, or within δ_min of a buffer particle earlier in
///     index order.
/// Every created and removed fluid mass is tallied (open_boundaries/flux): total fluid mass = initial +
/// inflow − outflow to round-off.
///
/// Reads:  fluid/position_x, position_y, velocity_x, velocity_y, half_velocity_x, half_velocity_y, mass,
///         depth, density, smoothing_length, reference_depth, reference_smoothing_length, particle_id;
///         open_boundary/ the same columns and open_boundary_index;
///         open_boundaries/config, solver/settings.
/// Writes: open_boundaries/flux, fluid/lost; commands (creation/deletion in fluid and open_boundary).
/// Phase:  integrate (after the drift and the buffer motion).   Timing group: other.
/// Choices (scheme.md §16.4, §21.5): particles created in this step are seen by the δ_min checks (the code
/// only sees those already in its cell lists); the inverse frame transform is x_k + ξ n + ζ t (the code
/// misplaces σ_k); new fluid gets D = 0 instead of an unset value; stable ids and compaction of every column
/// replace the code's never-compacted buffer arrays.

#include "engine/cell_grid.hpp"
#include "engine/system.hpp"
#include "systems/boundaries/open_boundary_frame.hpp"

namespace swsph::systems {

/// The exchange system.
class open_boundary_exchange final : public engine::system {
 public:
  /// `domain`: the case's box (x_min, x_max, y_min, y_max); fluid outside it is removed.
  open_boundary_exchange(double x_min, double x_max, double y_min, double y_max)
      : x_min_(x_min), x_max_(x_max), y_min_(y_min), y_max_(y_max) {}
  std::string name() const override { return "open_boundary_exchange"; }
  engine::phase phase() const override { return engine::phase::integrate; }
  void declare(engine::access& a) const override;
  void attach(engine::world& w) override;
  void run(engine::step_context& ctx) override;
  void save_state(std::ostream& os) const override;
  void load_state(std::istream& is) override;
  /// The case's bed is flat and applied without bed particles: new fluid gets this elevation and Manning
  /// coefficient (and no slope or curvature), with or without a fluid neighbour to copy.
  void set_flat_bed(double elevation, double manning) {
    flat_bed_ = true;
    flat_elevation_ = static_cast<real>(elevation);
    flat_manning_ = static_cast<real>(manning);
  }

 private:
  double x_min_, x_max_, y_min_, y_max_;
  bool flat_bed_ = false;
  real flat_elevation_ = 0, flat_manning_ = 0;
  open_boundary_flux* flux_ = nullptr;  // the world's resource
  std::vector<std::uint32_t> flag_;  // per fluid particle: stays, leaves through a boundary, leaves the box
  engine::cell_grid grid_;  // buffer particles, cells of the largest δ_min
  std::vector<std::uint32_t> near_fluid_;  // fluid within 4Δ_k of a boundary: templates of new fluid
  std::vector<real> near_x_, near_y_;
  engine::cell_grid fluid_grid_;           // near_fluid_ binned
};

}  // namespace swsph::systems
