#pragma once
/// \file internal_forces.hpp
/// System `internal_forces` — the internal acceleration a_int (the seed's −t_i) and the continuity rate D at
/// x^n (seed eqs. 7-8; scheme.md §11). One generic gather loop over the fluid-fluid list and the mirror
/// images, with the stabiliser (artificial viscosity, Lax-Friedrichs or two-shocks Riemann) and the optional
/// MUSCL reconstruction as evaluators (fluxes/stabilisers.hpp):
///   a_int,i = −Σ_j m_j [P̃_i χ^i ∇_iW(x_ij,h_i) + P̃_j χ^j ∇_iW(x_ij,h_j)] − Σ_images m^M (P̃_i + P̃_k) ∇_iW(x_ik,h_i)
///            − Σ_o m_o (P̃_i + P̃_o) ∇_iW(x_io,h_i)          (open-boundary buffer particles, scheme.md §11.5)
///   D_i = Σ_j χ^i V_j u_ij·∇_iW(x_ij,h_i) + Σ_images (m^M/ρ_i)(u_i − u_k)·∇_iW(x_ik,h_i)
///         + Σ_o (m_o/(ρ_w d_o)) u_io·∇_iW(x_io,h_i)
/// χ^i = [10⁻⁹ < r < κh_i]. Each pair is evaluated from both sides with the same symmetric coefficients, so
/// momentum is conserved pairwise (to round-off) without atomics.
///
/// Surface-gradient pressure (`numerics.pressure = "surface_gradient"`; issue 14, still water on a sloping shore):
///   a_int,i = (1 − w_i) A_i + w_i (D_i − g (∇̃η_i − ∇b_i)),   w_i = 1/(1 + (S_i/s0)²),
///   S_i = max(|∇̃η_i|, max_j |∇̃η_j|) over the j with r_ij < κ max(h_i, h_j)
/// with A_i the sums above and D_i the stabiliser's dissipation: each fluid pair's coefficients less their value
/// at rest (both velocities 0), q_i = P̃_i − P̃⁰_i and q_j = P̃_j − P̃⁰_j (Π/2 for Lax-Friedrichs, the velocity part
/// of p* for Riemann), taken on both halves as their geometric mean sign(q_i)√(q_i q_j) (mirror images and
/// buffers: q_i, q_j as they are). For Lax-Friedrichs and artificial viscosity q_i = q_j already; for the Riemann
/// solver with the seed's weight q_i = (p* − p*⁰)/(Ω_iρ_i²), which on a detached film particle (d ~ 1e-4 m next to
/// 0.3 m) is a stiff velocity coupling that the explicit step cannot hold: its sign flipped every step and grew
/// until it flung the particle out of Thacker's basin at 50 m (1-2 particles, exit 4); the geometric mean scales it
/// by 1/(ρ_iρ_j) (with numerics.riemann_weight = "pair" the Riemann halves are equal anyway),
/// ∇̃η_i the corrected surface gradient of the gradients system (L_i Σ_j V_j (η_j − η_i) ∇_iW, exact for a linear
/// η), ∇b_i the bed gradient that bed_sources uses, and s0 = `numerics.surface_gradient_slope` (0.01). Where the
/// surface is flat (w = 1) the pressure is −g(∇̃η − ∇b): at rest a_int = g∇b exactly, so bed_sources gives a = 0 at
/// every particle, at a shoreline too, where the symmetric form's one-sided kernel sums push the thin edge
/// particles up the beach (max |u| 0.15 m/s within 10 s on tests/data/stress/sloping_shore.toml), and over any
/// bed shape. This is the pressure-gradient ("pre-balanced") form of SWE-SPH of Xia, Liang, Pastor, Zou & Zhuang
/// (2013), Adv. Water Resour. 59, 25-38, with the corrected gradient of Bonet & Lok (1999) so that a flat surface
/// gives no force at an incomplete support. Where the surface is steep (a dam face, a bore, a thin front: w → 0)
/// the symmetric form is kept: the difference form does not push a free face (its one-sided sum sees only the
/// flat surface behind it) and does not keep particles apart, so on its own (w = 1 everywhere) the particles
/// behind a dam face run into it (Malpasset 20 m: time step collapse within 13 s; the 1-D hump_drain at 6.3 s).
/// The weight takes the steepest surface in the support, not the particle's own: at the foot of a shock or a
/// front the surface is still flat, and a blend that is on there moved Stoker's shock (speed MAE 0.072 with the
/// particle's own slope, 0.024 with S_i; the symmetric form 0.026).
/// The price where w > 0: the pressure force is not antisymmetric pairwise (momentum conserved only to the
/// truncation error), and the wall images enter there only through their dissipation and the depth (a particle
/// pressed to a wall sees its summed depth rise above its neighbours'). Buffer particles of open boundaries enter the
/// balanced form like images (their dissipation as it is) and ∇̃η with the bed on particle i's plane
/// (gradients.hpp); the weight's S_i takes fluid neighbours only. Cost:
/// each pair's stabiliser is evaluated twice (with and without the velocities): internal_forces about 22 % slower
/// on DBDB 0.015 m (README, Still water on a shore).
///
/// Reads:  fluid/position_x, position_y, velocity_x, velocity_y, mass, density, depth, smoothing_length,
///         alpha, reference_mass, reference_smoothing_length, reference_depth, grad_* (with MUSCL); virtual/*
///         (with walls); bed_gradient_x, bed_gradient_y (with walls and bed particles: images follow the bed
///         along the wall);
///         open_boundary/* (with open boundaries); neighbours/fluid_fluid, fluid_virtual, fluid_open_boundary;
///         solver/settings; with the surface-gradient pressure grad_surface_x, _y, bed_gradient_x, _y.
/// Writes: fluid/accel_x, accel_y (a_int; bed_sources turns them into the total in place), continuity_rate;
///         the work-array pool engine/scratch (the per-particle c + |u|, 1/(Ω ρ²) and m/ρ of the step, real
///         slots 0-2, and A − D with the surface-gradient pressure, slots 3-4; not held between steps).
/// Phase:  fluxes.   Timing group: A(t).
/// Choices (scheme.md §11.4, §11.6, §21.4): the image term is the full symmetric pair term for every
/// stabiliser (the Riemann build of the code uses half of it, which leaves 51 % of the first-row pressure
/// unbalanced); the image c̄ is c_i + |u_i| (the code's 0.5 + 2c_i is a typo); D uses the build-1/2 expression
/// (un-reconstructed velocities) for every stabiliser (the Riemann build has sign errors there). Images are
/// not reconstructed (their state is the particle's own). Ω = 1 for a particle whose h the depth solver held
/// below the law h(ρ) (its cap or growth bound, depth_newton/smoothing_length_cap.hpp) or whose α is not positive (the grad-h factor assumes h = h(ρ)). Buffer pairs (one-way: the
/// buffer particle gets no force) use the kernel h_i for both halves, Ω_o = 1, the buffer's own state as the
/// left state without reconstruction, and the stabiliser chosen for the case (the code's build-1/2 and
/// build-3 forms of §11.5 are the AV/LF and Riemann cases of this).
/// Stabiliser and MUSCL: from solver/settings, unless the system was made with its own choice (registry
/// parameters `stabiliser` = riemann | lax_friedrichs | artificial_viscosity | none and `muscl`, which the
/// simulation always passes from the case; a custom pipeline may set `none`, the bare pressure term, with
/// which MUSCL is skipped since nothing reads the reconstruction). detail() shows the choice.

#include <optional>
#include <vector>

#include "engine/real.hpp"
#include "engine/system.hpp"
#include "systems/solver/solver_settings.hpp"

namespace swsph::systems {

/// A stabiliser and MUSCL choice made for one internal_forces system (instead of the settings').
struct flux_choice {
  stabiliser_kind stabiliser = stabiliser_kind::riemann;  ///< §11
  bool muscl = true;                                      ///< MUSCL reconstruction (§10)
};

/// The internal-force system.
class internal_forces final : public engine::system {
 public:
  /// `walls`: whether a virtual set exists; `choice`: its own stabiliser (default: solver/settings');
  /// `open`: whether an open-boundary buffer set exists; `bed`: whether bed particles exist (the images then
  /// follow the bed gradient along the wall, virtual_images.hpp).
  /// `surface`: the surface-gradient pressure (above; reads grad_surface_*, bed_gradient_*; not with `open`).
  explicit internal_forces(bool walls, std::optional<flux_choice> choice = std::nullopt, bool open = false,
                           bool bed = false, bool surface = false)
      : walls_(walls), open_(open), bed_(bed), surface_(surface), choice_(choice) {}
  std::string name() const override { return "internal_forces"; }
  /// "stabiliser <name>[ + MUSCL]" for a system made with its own choice, else empty.
  std::string detail() const override;
  engine::phase phase() const override { return engine::phase::fluxes; }
  engine::timing_group group() const override { return engine::timing_group::acceleration; }
  void declare(engine::access& a) const override;
  void attach(engine::world& w) override;
  void run(engine::step_context& ctx) override;

 private:
  bool walls_, open_, bed_, surface_;
  std::optional<flux_choice> choice_;
};

}  // namespace swsph::systems
