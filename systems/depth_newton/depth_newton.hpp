#pragma once
/// \file depth_newton.hpp
/// System `depth_newton` — water depth by summation with variable smoothing length (seed eqs. 2-3,
/// Algorithm 4; scheme.md §9.1-9.2, the gather Newton-Raphson "G-NR").
///   predictor:  ρ ← ρ(1 + Δt D),  h ← h(1 − Δt D/d_m)          (D, Δt of the step just taken)
///   Newton on F(ρ) = ρ − S(ρ),  S_i = m_i W(0,h_i) + Σ_j m_j W(r_ij,h_i) + Σ_images m^M W(r_ik,h_i) + Σ_o m_o W(r_io,h_i),
///     α_i = −Σ m_j r W'(r,h_i) (same sets, no self term),  R = ρ − S,
///     ρ ← ρ[1 − d_m R/(d_m R + α)],  h = h0 (ρ_ref/ρ)^{1/d_m},  d = ρ/ρ_w,
///   until |R|/ρ ≤ tol (the update is always applied, so one step follows convergence) or k_max + 1 updates.
///
/// Reads:  fluid/position_x, position_y, mass, reference_mass, reference_depth, reference_smoothing_length,
///         continuity_rate, velocity_x, velocity_y, particle_id (canonical order); virtual/position_x,
///         position_y, normal_x, normal_y,
///         wall_spacing (with walls), fluid/bed_gradient_x, _y (with walls and bed particles: images mirror
///         the surface); open_boundary/position, velocity, mass, depth, smoothing_length (with
///         open boundaries: buffer particles are sources like fluid, kernel h_i, scheme.md §9.2);
///         neighbours/fluid_fluid, fluid_virtual, fluid_open_boundary; solver/settings; the clock.
/// Writes: fluid/density, depth, smoothing_length, search_smoothing_length; the neighbour lists when h
///         outgrows them (see below); over MPI the fluid's halo rows and engine/distributed (structural: a
///         grown support that crosses into another part beyond the halo radius extends the halo,
///         engine::extend_halo, counter halo_extensions); the work-array pool engine/scratch (the step's growth bounds, real slot
///         0, and the grids and copies of a search again: not held between steps).
/// Phase:  depth.   Timing group: C(t).   Counters: newton_iterations (summed over particles),
///         newton_max_iterations (worst particle), newton_fallbacks, newton_list_patches, newton_researches.
/// Choices (scheme.md §9.2, §9.3, §21): a particle whose Newton update gives ρ ≤ 0 or a non-finite value
/// (an isolated particle: α = 0) switches to the fixed point ρ = S with h ≥ h0 for the rest of the step;
/// h is bounded inside the iteration by the minimum-depth cap and the per-step growth bound
/// (smoothing_length_cap.hpp: h ≤ min(h0 (d0/d_min)^{1/d_m}, g·max(h^n, h_pred)); no h explosion, and no depth floor at
/// a fixed fraction of d0), and while h(ρ) is above the bound the update is ρ = S (S no longer depends on ρ there, so that is the exact Newton step; the variable-h step,
/// which assumes dh/dρ ≠ 0, diverges at the cap for Ω < ½ and once left a thin front particle of
/// box_obstacle at 0.002 m with d = 1e-5 m, far below its own kernel term, which shot its neighbours off);
/// when some h exceeds the skin of the lists (h > skin·h_search) those particles' lists are grown to their
/// current h in place (on DBDB one to four freshly split daughters per step; up to 32, testing every
/// particle: counter newton_list_patches); when more outgrow, every list is searched again with the current h
/// (counter newton_researches), except with the canonical order (a distributed run), where every outgrown
/// particle is patched through a cell grid and its lists kept in id order (the same pairs as one rank's,
/// which a search with the halo rows' stale h would not give); only the outgrown are solved again, instead of
/// the code's global grid rebuild. Halo rows (a
/// distributed run) are not solved here, and a halo row's side of a pair is its owner's (see
/// halo_pair_completion). Image masses and positions depend on h but are held fixed in the Jacobian, as in
/// the code.

#include <vector>

#include "engine/system.hpp"
#include "systems/neighbour_search/neighbour_search.hpp"

namespace swsph::systems {

/// The depth Newton-Raphson system.
class depth_newton final : public engine::system {
 public:
  /// `walls`: whether a virtual set and the fluid_virtual list exist; `open`: the same for open boundaries.
  /// `canonical`: lists grown here are kept in id order (neighbour_search's canonical order; the lists against the
  /// open-boundary buffer by buffer id, reading open_boundary/particle_id).
  /// `distributed` (a run over several MPI ranks; canonical too): the rounds of list growth are taken by every
  /// rank together, the halo rows' search h shared each round (systems/neighbour_search/halo_pair_completion.hpp).
  /// `bed`: bed particles exist, so the images follow the bed along the wall (reads bed_gradient_*;
  /// virtual_images.hpp).
  explicit depth_newton(bool walls, bool open = false, bool canonical = false, bool distributed = false,
                        bool bed = false)
      : walls_(walls), open_(open), canonical_(canonical || distributed), distributed_(distributed), bed_(bed) {}
  std::string name() const override { return "depth_newton"; }
  engine::phase phase() const override { return engine::phase::depth; }
  engine::timing_group group() const override { return engine::timing_group::depth; }
  void declare(engine::access& a) const override;
  void attach(engine::world& w) override;
  void run(engine::step_context& ctx) override;

 private:
  bool walls_, open_, canonical_, distributed_, bed_;
  neighbour_builder ff_builder_, fv_builder_, fo_builder_;  // searches again when many outgrow (not canonical)
  engine::cell_grid grow_grid_;  // candidates of many outgrown particles (canonical order)
  std::vector<std::uint32_t> todo_;  // the particles solved again in a later round
  std::vector<std::uint32_t> todo_pairs_;  // their running list lengths (how a later round is shared out)
};

}  // namespace swsph::systems
