#pragma once
/// \file open_boundary_state.hpp
/// System `open_boundary_state` — the state of the buffer particles of every open boundary from the interior
/// fluid and the boundary condition (Vacondio et al. 2012, J. Hydraul. Eng.; scheme.md §16.2):
///   interior values by a Shepard average over fluid within κ h_o, h_o = 2 h_buffer,
///     φ_I = Σ_j V_j φ_j W(r, h_o) / Σ_j V_j W(r, h_o),  φ ∈ {d, u, v, û, v̂},  V_j = m_j/ρ_j;
///   inflow (normal velocity u_bc or discharge q imposed; tangential velocity 0):
///     supercritical (a depth is given and u_bc > √(g d_bc)): d_o = d_bc;
///     else the outgoing Riemann invariant u_n − 2√(g d) of the interior: u_bc − 2√(g d_o) = u_I,n − 2√(g d_I),
///     i.e. √d_o = √d_I + (u_bc − u_I,n)/(2√g); with a discharge, q/d_o − 2√(g d_o) = u_I,n − 2√(g d_I) solved
///     for d_o (the left side decreases monotonically in d_o) and u_bc = q/d_o;
///   outflow (depth d_bc imposed): |u_I,n| > √(g d_I) (supercritical): the interior state is copied; else
///     d_o = d_bc, u_o,n = u_I,n + 2√g(√d_bc − √d_I) (same shift for û), tangential parts from the interior;
///   then ρ_o = ρw d_o and m_o = ρw d_o Δ_k Δ_lateral.
/// The boundary values are the case's table at the current time (linear in time, clamped at its ends).
///
/// Reads:  fluid/position_x, position_y, velocity_x, velocity_y, half_velocity_x, half_velocity_y, mass,
///         density, depth; open_boundary/position_x, position_y, smoothing_length, open_boundary_index,
///         open_boundary_lateral_spacing; solver/settings, open_boundaries/config; the clock.
/// Writes: open_boundary/velocity_x, velocity_y, half_velocity_x, half_velocity_y, depth, density, mass,
///         reference_depth (the last valid d_o).
/// Phase:  prepare (the state at t^n, before the forces; in the initialisation pass it sees the generated
///         depths, so the first density sum already has buffer support).   Timing group: other.
/// Choices (scheme.md §16.2, §21.5): the inflow depth uses the outgoing invariant with its correct sign (the
/// code and PySPH have (u_I,n − u_bc)); the outflow test is |u_I,n| > c so a supercritical *outflow* is
/// detected (the code only tests u_I,n > c, an inflow); buffer masses follow the imposed depth (the code never
/// updates them, so the buffer's density contribution disagrees with its depth); the interpolation radius is
/// not truncated by a cell stencil. Without interior fluid within reach the depth is d_bc if given, else the
/// buffer's last valid depth (an inflow into a dry region needs a depth).
/// Order (open_boundary_records.hpp): the fluid near the boundaries is read as records; with the canonical order
/// (a distributed run: every rank's, gathered) they are in id order, so the Shepard sums take the same terms in
/// the same order on any rank count and store order, and every rank computes the replicated buffer set's state
/// with the bits one rank computes. Reads engine/distributed and fluid/particle_id then.

#include <vector>

#include "engine/cell_grid.hpp"
#include "engine/particle_store.hpp"
#include "engine/real.hpp"
#include "engine/system.hpp"
#include "systems/setup/case_file.hpp"

namespace swsph::systems {

/// The interior state seen by one buffer particle, in the boundary's frame (normal n, tangent t).
struct interior_state {
  bool valid = false;        ///< some fluid within reach
  double d = 0;              ///< depth
  double un = 0, ut = 0;     ///< synchronised velocity
  double hun = 0, hut = 0;   ///< half-level velocity
};

/// A buffer particle's state in the boundary's frame.
struct buffer_state {
  double d = 0;              ///< depth
  double un = 0, ut = 0;     ///< synchronised velocity
  double hun = 0, hut = 0;   ///< half-level velocity
};

/// The boundary condition of scheme.md §16.2 for one buffer particle: `b` the boundary, `t` the time,
/// `fallback_depth` the depth used when neither the interior nor the table gives one, `g` gravity.
buffer_state boundary_condition(const open_boundary_config& b, double t, const interior_state& in,
                                double fallback_depth, double g);

/// The buffer-state system.
class open_boundary_state final : public engine::system {
 public:
  /// `canonical`: the fluid near the boundaries in id order; `distributed` (several MPI ranks, canonical too):
  /// gathered from every rank first.
  explicit open_boundary_state(bool canonical = false, bool distributed = false)
      : canonical_(canonical || distributed), distributed_(distributed) {}
  std::string name() const override { return "open_boundary_state"; }
  engine::phase phase() const override { return engine::phase::prepare; }
  void declare(engine::access& a) const override;
  void run(engine::step_context& ctx) override;

 private:
  /// A fluid particle within reach of a boundary: what the Shepard sums read.
  struct near_fluid {
    engine::particle_id_t id;
    real x, y, u, v, hu, hv, m, rho, d;
  };
  bool canonical_, distributed_;
  std::vector<near_fluid> near_;     // fluid particles within reach of a boundary
  std::vector<real> near_x_, near_y_;
  std::vector<std::uint8_t> flag_;
  engine::cell_grid grid_;           // near_ binned by the interpolation reach
};

}  // namespace swsph::systems
