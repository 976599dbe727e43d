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
///     index order (id order with the canonical order).
/// Every created and removed fluid mass is tallied (open_boundaries/flux): total fluid mass = initial +
/// inflow − outflow to round-off.
/// Order and ranks (open_boundary_records.hpp): the templates (fluid within 4Δ_k) and the fluid leaving through
/// a boundary are read as records; with the canonical order they are in id order (nearest-template ties go to
/// the lower id; leaving particles become buffer particles in id order), and the buffer particles are taken
/// in id order (close pairs: the later id goes; crossing particles become fluid in id order), so the answer
/// depends neither on the fluid store's order nor on the buffer store's. Over several MPI ranks (canonical too) the buffer set and the tally are replicated: each rank
/// removes the fluid it owns, the records of every rank are gathered (two all_gathers a step), and every rank
/// then makes the same buffer changes and tally entries in the same order. The j-th new fluid particle of the
/// step (in that buffer order) takes the id base + j, base the largest next fluid id over the ranks (a max over the
/// ranks, in steps where some buffer particle crosses), the ids one rank issues; the owner of its template
/// (rank 0 without one) creates it, a copy of its own row, and the next halo build moves it to the owner of
/// its position. Counters: each rank reports the particles it created and removed.
///
/// Reads:  [engine/distributed over MPI]; fluid/position_x, position_y, velocity_x, velocity_y, half_velocity_x, half_velocity_y, mass,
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
#include "engine/particle_store.hpp"
#include "engine/system.hpp"
#include "systems/boundaries/open_boundary_frame.hpp"

namespace swsph::systems {

/// The state a particle carries across an open boundary (position, velocities, mass, depth, h and their
/// reference values).
struct carried_state {
  real x, y, u, v, hu, hv, m, d, h, d0, h0;
};

/// The exchange system.
class open_boundary_exchange final : public engine::system {
 public:
  /// `domain`: the case's box (x_min, x_max, y_min, y_max); fluid outside it is removed. `canonical`: records in
  /// id order; `distributed` (several MPI ranks, canonical too): gathered from every rank.
  open_boundary_exchange(double x_min, double x_max, double y_min, double y_max, bool canonical = false,
                         bool distributed = false)
      : x_min_(x_min), x_max_(x_max), y_min_(y_min), y_max_(y_max), canonical_(canonical || distributed),
        distributed_(distributed) {}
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
  /// A fluid particle within 4Δ_k of a boundary (a template of new fluid) and the rank that owns it.
  struct template_fluid {
    engine::particle_id_t id;
    real x, y;
    std::int32_t rank;
  };
  /// A fluid particle leaving through boundary `boundary`, with the state it carries.
  struct leaving_fluid {
    engine::particle_id_t id;
    std::uint32_t boundary;
    carried_state c;
  };
  double x_min_, x_max_, y_min_, y_max_;
  bool canonical_, distributed_;
  bool flat_bed_ = false;
  real flat_elevation_ = 0, flat_manning_ = 0;
  open_boundary_flux* flux_ = nullptr;  // the world's resource
  std::vector<std::uint32_t> flag_;  // per fluid particle: stays, leaves through a boundary, leaves the box
  engine::cell_grid grid_;  // buffer particles, cells of the largest δ_min
  std::vector<template_fluid> near_fluid_;  // fluid within 4Δ_k of a boundary: templates of new fluid
  std::vector<real> near_x_, near_y_;
  std::vector<leaving_fluid> leaving_;     // fluid leaving through a boundary this step
  std::vector<std::uint32_t> buffer_order_, buffer_rank_;  // buffer rows in decision order, and each row's place
  engine::cell_grid fluid_grid_;           // near_fluid_ binned
};

}  // namespace swsph::systems
