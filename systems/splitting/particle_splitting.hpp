#pragma once
/// \file particle_splitting.hpp
/// Particle splitting of Vacondio, Rogers & Stansby (2012) as used by the seed (scheme.md §17), in two
/// systems:
///
/// `particle_splitting` — structural (barrier), phase topology, timing group A(t). After the drift, a fluid
/// particle splits if it lies strictly inside a refinement zone, d > d_min and its area m/(ρ_w d) exceeds
/// the zone's ratio × its own reference area: the largest initial area among the particles of its block
/// (blocks of equal spacing count as one; daughters keep their parent's), so blocks of different spacing
/// refine on their own terms (issue 14; the seed uses the largest initial area of the whole fluid, which is
/// the same for a single block). The parent becomes the centre daughter; six clones
/// (`clone_row`, so every column — plug-in columns included — is inherited) are placed at
/// x_P + ε h_P (cos θ_k, sin θ_k), θ_k = θ0 + kπ/3, θ0 = atan2(v, u) if |u| or |v| > 1e-3 m/s, else 0.
/// Masses: vertex 0.136882287617319 m_P; centre m_P − 6·vertex (see the choice below); h ← α h_P,
/// h0 ← α h0_P; depth, density, α, D, velocities copied; vertex daughters' reference mass = m_P.
/// In 1-D (issue 14: thin water over a crest needs lighter particles, not only a larger h) two clones at
/// x_P ∓ ε h_P, each of mass split_vertex_fraction_1d (below) × m_P, the centre keeping the rest.
/// Ids: the step's splits in parent-id order, the j-th parent's n_v daughters (6; 2 in 1-D) taking ids
/// base + n_v j .. base + n_v j + n_v − 1 (base:
/// the next id before the step). Over MPI the parents of every rank are gathered (one all_gather a step), so the
/// ids and the family list (every rank's) are those of one rank.
/// Reads/writes: every fluid column (structural); writes resource splitting/families; reads engine/distributed
/// over MPI.
///
/// `split_velocity` — phase depth, after depth_newton, timing group C(t). Once the daughters' depths are
/// re-solved in the same step, velocities are rescaled per family K (seed eq. 14 area):
///   u_k = c_v g_k u_P,  û_k likewise,  g_k = clamp(d_c/d_k, 1/r, r),  c_v = m_P / Σ_{l∈K} m_l g_l,
/// which makes Σ m_k u_k = m_P u_P exactly (d_c: the centre daughter's new depth). Without the bound (r = ∞) this
/// is the seed's c_v = (m_P/(ρ_w d_c)) / Σ m_l/ρ_l with g_k = d_c/d_k (equal discharge d_k u_k per daughter).
/// The bound r = [splitting] velocity_ratio (default 1: every daughter takes its parent's velocity; issue 14): on
/// a thin film the vertex daughters placed beyond its edge have d_k ≪ d_c, and the seed's unbounded rescale gave
/// them many times the parent's speed; a 2-D radial dam break (500 m radius, 10 m deep, Δ = 25 m, area ratio 2
/// everywhere) then sent 15 000 of 20 176 particles beyond the 1094 m any water can reach in 30 s, the fastest at
/// 700 m/s (2√(g h0) = 19.8 m/s). Any bound above 1 compounds over generations of splits (each can multiply the
/// edge daughter's speed by r): with r = 2 the same run still had 9904 particles beyond reach at 283 m/s. With
/// r = 1 the fastest particle moves at 16.3 m/s and none is beyond reach (test_particle_splitting).
/// Reads: fluid/depth, mass, particle_id; writes fluid/velocity_x, velocity_y, half_velocity_x,
/// half_velocity_y and resource splitting/families (cleared). Over MPI (after halo_refresh_depth) a family is
/// rescaled wherever all its members are held, owned or halo rows, so the gradients read the owners' bits; a
/// family with an owned member and a member held nowhere here is an error (lookup_error naming it).
///
/// Choices (scheme.md §17, §21.10): a candidate whose hexagon (1.5 ε h_P around it) would cross a wall, or
/// one of whose daughters would lie closer than ½ ε h_P (half the daughters' spacing) to a wall, is not split
/// (reported as splits_skipped_near_wall): at the convex corners of a thin dam daughters were
/// otherwise created inside the wall and leaked (seen on dbdb at 0.010 m); the published mass fractions sum to 1 − 5.08e-7; the remainder is given
/// to the centre daughter so every split conserves mass to round-off. Every daughter's reference mass is
/// set consistently (vertex m_P, centre keeps its own, as in the code — it only scales image masses).
/// The density of the daughters is re-solved in the same step by depth_newton; with newton_every > 1 a split
/// in a non-iteration step keeps the parent's predicted density for the daughters (as the code does).

#include <string>
#include <vector>

#include "engine/particle_store.hpp"
#include "engine/system.hpp"
#include "systems/kernels/kernels.hpp"
#include "systems/splitting/plan_zone.hpp"

namespace swsph::systems {

/// A refinement zone: split when area > area_ratio × the particle's reference area.
using refinement_zone = plan_zone;

/// Splitting parameters.
struct splitting_settings {
  double eta = 0.4;          ///< daughter distance ε (× h_P)
  double alpha = 0.9;        ///< smoothing ratio α_s
  double min_depth = 1e-4;   ///< no split at or below this depth [m]
  double area_max0 = 0;      ///< largest initial particle area of the whole fluid (set at initialisation)
  /// Per lattice area (the fluid `area` column: a block's Δ², or Δ in 1-D, inherited by daughters), the
  /// largest initial area m/ρ of the particles with it: each particle's own reference area. A particle whose
  /// lattice area is not listed (e.g. fluid from an inflow) uses area_max0.
  std::vector<std::pair<double, double>> block_area_max;
  /// The reference area of a particle with lattice area `a`.
  double reference_area(double a) const {
    for (const auto& [lattice, amax] : block_area_max)
      if (lattice == a) return amax;
    return area_max0;
  }
  std::vector<refinement_zone> zones;  ///< refinement zones
};

/// Vertex daughter mass fraction (Vacondio et al. 2012, cubic spline optimum).
inline constexpr double split_vertex_fraction = 0.136882287617319;

/// Vertex daughter mass fraction of the 1-D split (a centre and two daughters at x_P ± ε h_P, all with α h_P): the
/// m_v that minimises ∫ (W(x, h) − (1 − 2 m_v) W(x, α h) − m_v (W(x − ε h, α h) + W(x + ε h, α h)))² dx, the
/// 1-D form of the L2 optimisation of Vacondio et al. (2012), for the run's kernel (by quadrature; independent
/// of h). Cubic spline, ε = 0.4, α = 0.9: 0.2175 (test_particle_splitting_1d).
double split_vertex_fraction_1d(kernel_kind kernel, double eta, double alpha);

/// A split waiting for its velocity rescale.
struct split_family {
  engine::particle_id_t centre;                  ///< parent = centre daughter
  std::vector<engine::particle_id_t> daughters;  ///< the vertex daughters (six; two in 1-D)
  double mass;                                   ///< parent mass m_P
  double u, v, hu, hv;                           ///< parent velocity and half-step velocity
};

/// Resource name of the pending families.
inline constexpr const char* split_families_resource = "splitting/families";

/// The splitting system (structural).
class particle_splitting final : public engine::system {
 public:
  /// Splits with `settings`; with `walls`, particles whose daughters would lie across a wall are not split.
  /// With `distributed` (a run over several MPI ranks), the splits of all ranks are gathered every step so
  /// that the daughters' ids are those one rank issues.
  explicit particle_splitting(splitting_settings settings, bool walls = false, bool distributed = false)
      : settings_(std::move(settings)), walls_(walls), distributed_(distributed) {}
  std::string name() const override { return "particle_splitting"; }
  engine::phase phase() const override { return engine::phase::topology; }
  engine::timing_group group() const override { return engine::timing_group::acceleration; }
  void declare(engine::access& a) const override;
  void attach(engine::world& w) override;
  void run(engine::step_context& ctx) override;
  void save_state(std::ostream& os) const override;
  void load_state(std::istream& is) override;
  /// Splits done so far.
  std::uint64_t total_splits() const { return total_; }
  /// The settings (area_max0 is set by the simulation at start-up).
  splitting_settings& settings() { return settings_; }

 private:
  splitting_settings settings_;
  bool walls_ = false, distributed_ = false;
  std::uint64_t total_ = 0;
  std::vector<std::uint32_t> candidates_, parents_;
  std::vector<std::vector<std::uint32_t>> block_candidates_;  // per block of rows: its candidates
  std::vector<std::uint8_t> blocked_;                         // per candidate: a wall blocks its daughters
  double fraction_1d_ = 0;  ///< split_vertex_fraction_1d for the run's kernel (computed on the first 1-D step)
};

/// The per-family velocity rescale after the density solve.
class split_velocity final : public engine::system {
 public:
  /// `ratio_max`: the bound r on d_c/d_k (>= 1; infinity gives the seed's rescale, 1 the parent's velocity).
  explicit split_velocity(double ratio_max = 1.0) : ratio_max_(ratio_max) {}
  std::string name() const override { return "split_velocity"; }
  engine::phase phase() const override { return engine::phase::depth; }
  engine::timing_group group() const override { return engine::timing_group::depth; }
  void declare(engine::access& a) const override;
  void attach(engine::world& w) override;
  void run(engine::step_context& ctx) override;

 private:
  double ratio_max_;
};

}  // namespace swsph::systems
