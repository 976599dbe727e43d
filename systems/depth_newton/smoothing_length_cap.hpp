#pragma once
/// \file smoothing_length_cap.hpp
/// The bounds on h inside the depth solve (scheme.md §9.3 [rec]), shared by depth_newton (which applies
/// them) and internal_forces (which treats a bounded particle's ∂h/∂ρ as 0); a distributed run's halo covers
/// the search h, and depth_newton extends it within the step when a grown h crosses a cut beyond it:
///   law      h(ρ) = h0 (ρw d0/ρ)^{1/d_m}                                  (seed eq. 3; scheme.md §9.1)
///   cap      h_cap = min(h0 · max(1, (d0/d_min)^{1/d_m}), h_cap_factor·h0), each where its key is set
///   growth   h ≤ g · max(h^n, h_pred)  (h^n the h the step starts from, h_pred the predictor's,
///            g = numerics.h_growth_limit; not h_pred alone, which undershoots after a violent compression)
/// Defaults: without numerics.min_depth the former fixed cap h_cap_factor = 4 and no growth bound (today's
/// results, bit for bit); with it (e.g. min_depth = 0.001) no h_cap_factor unless given and g = 2.
/// h_cap is the h at which the law gives the depth d_min (numerics.min_depth, e.g. 1 mm): a particle
/// follows the density law down to that physical depth, wherever it started, instead of down to a fixed
/// fraction of its own initial depth. A bound fixed relative to h0 (the former h_cap_factor = 4) is a depth
/// floor: a particle at the cap cannot have less than its own kernel term, d ≥ m W(0, h_cap)/ρw =
/// W(0,1)/(c_h·h_cap/h0)^{d_m} d0, about 0.02 d0 in 2-D and 0.14 d0 in 1-D (c_h = 1.2), so a draining crest
/// held 0.46 m of a 3 m reservoir (cases/hump_drain) and the thin front of a dry-bed dam break lagged. The
/// minimum-depth cap is the SWE-SPHysics treatment of the dry front made explicit: that code follows the law
/// without a cap and removes a particle once h > 100 h0 (Vacondio, Rogers, Stansby & Mignosa, SWE-SPHysics
/// user guide, 2013; scheme.md §16.4), i.e. once its depth is below 1e-4 d0 in 2-D — a minimum depth relative
/// to d0, where here the water is kept and d_min is absolute (the depth at which friction and wetting
/// thresholds already act: numerics.friction_min_depth, the seed's 0.001 m). The law makes the particle's
/// area m/(ρw d) grow as its depth falls, which is why the same authors refine thin water by splitting
/// (Vacondio et al., Adv. Water Resour. 58, 2013): a thinning sheet keeps its number of neighbours (h grows
/// with the spacing), so a large cap costs pairs only for the few particles at the very edge.
/// The growth bound keeps an isolated particle (whose h would otherwise jump to the cap in one solve: each
/// update multiplies h by 1.78 in 2-D, scheme.md §9.3) from reaching its cap in one step: h at most doubles
/// per step by default, which no resolved flow approaches (h changes by Δt·D/d_m ≪ 1 per step).

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/real.hpp"
#include "engine/simd.hpp"
#include "systems/solver/solver_settings.hpp"

namespace swsph::systems {

/// h_cap above for a particle of reference h0 and reference depth d0, for one particle (T = real) or a
/// lane-width block of them (T = engine::vreal: the same operations lane by lane, so the same bits).
/// (The case reader gives every run at least one of min_depth and h_cap_factor, so the cap is finite.)
template <class T>
SWSPH_SIMD_INLINE T smoothing_length_cap_of(const solver_settings& st, T h0, T d0) {
  using std::sqrt;
  T cap = std::numeric_limits<real>::infinity();
  if (st.min_depth > 0) {
    const T ratio = d0 / st.min_depth;
    cap = engine::select(ratio > 1, T(h0 * (st.dim == 2 ? sqrt(ratio) : ratio)), h0);
  }
  if (st.h_cap_factor > 0) {
    const T f = st.h_cap_factor * h0;
    cap = engine::select(f < cap, f, cap);  // std::min(cap, f)
  }
  return cap;
}
/// h_cap of one particle.
inline real smoothing_length_cap(const solver_settings& st, real h0, real d0) {
  return smoothing_length_cap_of<real>(st, h0, d0);
}

/// The bound of a step: h_cap and, with a growth limit, g·h_start (h_start = max(h^n, h_pred)).
inline real smoothing_length_bound(const solver_settings& st, real h0, real d0, real h_start) {
  const real cap = smoothing_length_cap(st, h0, d0);
  return st.h_growth_limit > 0 ? std::min(cap, st.h_growth_limit * h_start) : cap;
}

/// The law's h for density ρ (ρ_ref = ρw d0); in 2-D a square root (exact rounding, no pow call). For one
/// particle or a block (as smoothing_length_cap_of; pow lane by lane).
template <class T>
SWSPH_SIMD_INLINE T law_smoothing_length_of(int dim, T h0, T rho_ref, T rho) {
  using std::pow;
  using std::sqrt;
  return dim == 2 ? T(h0 * sqrt(rho_ref / rho)) : T(h0 * pow(rho_ref / rho, T(real(1) / static_cast<real>(dim))));
}
/// The law's h of one particle.
inline real law_smoothing_length(int dim, real h0, real rho_ref, real rho) {
  return law_smoothing_length_of<real>(dim, h0, rho_ref, rho);
}

}  // namespace swsph::systems
