#pragma once
/// \file stabilisers.hpp
/// The three stabilisations of the seed (and `none`) as stateless evaluators (scheme.md §11), plugged into
/// the one generic pair loop of `internal_forces`, and the MUSCL/minmod reconstruction (scheme.md §10).
/// Each evaluator turns a pair state into the two pressure-like coefficients P̃_i, P̃_j of
///   a_i −= m_j [P̃_i ∇_iW(x_ij, h_i) + P̃_j ∇_iW(x_ij, h_j)]
/// (units of P/ρ²: m⁴ kg⁻¹ s⁻²), so the same loop serves every stabiliser. Every evaluator is a template on
/// the value type (real, or engine::vreal for the SIMD pair loop): branches are selects (engine/simd.hpp),
/// and the scalar instantiation performs the operations of the plain scalar code, in its order.

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "engine/real.hpp"
#include "engine/simd.hpp"

namespace swsph::systems {

/// What an evaluator sees of a pair; "left" is j, "right" is i, e points from j to i (T: real or vreal).
template <class T>
struct pair_state_t {
  T r, ex, ey;        ///< distance and unit vector e_ij
  T dl, dr;           ///< reconstructed depths (left = j, right = i)
  T ulx, uly;         ///< reconstructed velocity of the left state
  T urx, ury;         ///< reconstructed velocity of the right state
  T rho_i, rho_j;     ///< area densities
  T p_i, p_j;         ///< 1/(Ω ρ²) = d_m/(α ρ) of i and j
  T c_bar;            ///< max(c_i + |u_i|, c_j + |u_j|) (0 for an evaluator whose reads_c_bar is false)
  T h_bar;            ///< (h_i + h_j)/2
};
/// The scalar pair state.
using pair_state = pair_state_t<real>;

/// Constants every evaluator may need.
struct flux_constants {
  real g;         ///< gravity
  real rho_w;     ///< water density
  real eps2;      ///< ε² = (0.1 h0_max)²
  real av_alpha;  ///< Monaghan α_Π
  bool pair_weight = false;  ///< two-shocks Riemann: p* over the pair's densities on both halves (riemann_weight)
};

/// Coefficients (P̃_i, P̃_j) of one pair (or one lane-width block of pairs).
template <class T>
struct pair_coefficients_t {
  T ci, cj;
};
/// The scalar coefficients.
using pair_coefficients = pair_coefficients_t<real>;

/// Two-shocks Riemann solver (Toro; seed eq. 8; scheme.md §11.3). Replaces both pressures by p* and carries
/// no Π. Choices: one g for everything (the code uses 9.806 and ρ_w g = 9806 inside the solver, §21.2);
/// a vacuum state (½(c_L + c_R) + ¼(v_L − v_R) ≤ 0) gives p* = 0 instead of a division by zero.
/// The density weight (numerics.riemann_weight): "particle", the seed's (Vacondio et al. 2012), puts p* on each
/// half over that particle's own density, P̃_i = p*/(Ω_iρ_i²), P̃_j = p*/(Ω_jρ_j²); "pair" puts it on both halves
/// over the pair's, P̃_i = P̃_j = p*/(ρ_iρ_j√(Ω_iΩ_j)), the geometric mean of the two, as the density-symmetric
/// momentum equation (P_i + P_j)/(ρ_iρ_j) of Monaghan (1992, Annu. Rev. Astron. Astrophys. 30, 543)
/// does for the pressures. The two agree for ρ_i = ρ_j. They differ where a thin particle meets deep water: p*
/// is of the order of the pair's mean pressure, so the "particle" weight pushes the thin one by (d*/d_i)² times its
/// own pressure gradient (a wet/dry front runs ahead of its water, a detached film particle of 1e-4 m next to 0.3 m
/// is kicked to 100 m/s), the "pair" weight by d*²/(d_i d_j). Momentum stays pairwise exact either way.
struct riemann_two_shocks {
  static constexpr const char* name = "riemann";
  static constexpr bool reads_c_bar = false;  ///< the pair loop then forms no c + |u|
  /// p* = ½ ρ_w g d*² for the pair's reconstructed states.
  template <class T>
  SWSPH_SIMD_INLINE static T star_pressure(T dl, std::type_identity_t<T> dr, std::type_identity_t<T> vl, std::type_identity_t<T> vr,
                         const flux_constants& k) {
    using std::sqrt;
    // A vacuum or dry state computes on (NaN, never used) and is replaced by 0 at the end.
    const T cl = sqrt(k.g * dl), cr = sqrt(k.g * dr);
    const T c0 = real(0.5) * (cl + cr) + real(0.25) * (vl - vr);
    const auto wet = (c0 > T(0)) && (dl > T(0)) && (dr > T(0));
    // g_K = sqrt(g (d0 + d_K)/(2 d0 d_K)) with one division for both sides, q = g/(2 d0 d_L d_R), and
    // d0 = c0²/g through 1/g: two divisions fewer (round-off only). The pair loop's five square roots
    // (r, c_L, c_R, g_L, g_R) cost more: the four of this solver are about 30 % of internal_forces on DBDB.
    const real inv_g = real(1) / k.g;
    const T d0 = c0 * c0 * inv_g;
    const T q = k.g / (real(2) * d0 * dl * dr);
    const T gl = sqrt((d0 + dl) * dr * q);
    const T gr = sqrt((d0 + dr) * dl * q);
    const T ds = engine::vmax(T(0), (gl * dl + gr * dr + vl - vr) / (gl + gr));
    return engine::select(wet, real(0.5) * k.rho_w * k.g * ds * ds, T(0));
  }
  template <class T>
  SWSPH_SIMD_INLINE pair_coefficients_t<T> operator()(const pair_state_t<T>& s, const flux_constants& k) const {
    const T vl = s.ulx * s.ex + s.uly * s.ey, vr = s.urx * s.ex + s.ury * s.ey;
    const T ps = star_pressure(s.dl, s.dr, vl, vr, k);
    if (k.pair_weight) {
      using std::sqrt;
      const T pg = ps * sqrt(s.p_i * s.p_j);  // p*/(ρ_iρ_j√(Ω_iΩ_j)) on both halves
      return {pg, pg};
    }
    return {ps * s.p_i, ps * s.p_j};
  }
};

/// Lax-Friedrichs flux (Ata & Soulaimani 2005; scheme.md §11.2): Π = −c̄ δ/(ρ̄ √(r² + ε²)) on every pair,
/// δ = x_ij·(u^R − u^L). Pressure part P/(Ωρ²) = g/(2ρ_w Ω).
struct lax_friedrichs {
  static constexpr const char* name = "lax_friedrichs";
  static constexpr bool reads_c_bar = true;
  template <class T>
  SWSPH_SIMD_INLINE pair_coefficients_t<T> operator()(const pair_state_t<T>& s, const flux_constants& k) const {
    using std::sqrt;
    const T delta = s.r * (s.ex * (s.urx - s.ulx) + s.ey * (s.ury - s.uly));
    const T rho_bar = real(0.5) * (s.rho_i + s.rho_j);
    const T pi = -s.c_bar * delta / (rho_bar * sqrt(s.r * s.r + k.eps2));
    return pressure_plus(s, k, pi);
  }
  /// P/(Ωρ²) + Π/2 for both halves, with P = g ρ²/(2ρ_w) (so P_i p_i = g/(2ρ_w Ω_i)).
  template <class T>
  SWSPH_SIMD_INLINE static pair_coefficients_t<T> pressure_plus(const pair_state_t<T>& s, const flux_constants& k, T pi) {
    const T pi_i = k.g * s.rho_i * s.rho_i / (2 * k.rho_w) * s.p_i;
    const T pj_j = k.g * s.rho_j * s.rho_j / (2 * k.rho_w) * s.p_j;
    return {pi_i + real(0.5) * pi, pj_j + real(0.5) * pi};
  }
};

/// Monaghan artificial viscosity (1992 form; scheme.md §11.2): for approaching pairs (δ ≤ 0)
/// μ = h̄ δ/(r² + ε²), Π = −α_Π c̄ μ / ρ̄; else Π = 0. No quadratic term.
struct artificial_viscosity {
  static constexpr const char* name = "artificial_viscosity";
  static constexpr bool reads_c_bar = true;
  template <class T>
  SWSPH_SIMD_INLINE pair_coefficients_t<T> operator()(const pair_state_t<T>& s, const flux_constants& k) const {
    const T delta = s.r * (s.ex * (s.urx - s.ulx) + s.ey * (s.ury - s.uly));
    const T mu = s.h_bar * delta / (s.r * s.r + k.eps2);
    const T pi = engine::select(delta <= T(0), -k.av_alpha * s.c_bar * mu / (real(0.5) * (s.rho_i + s.rho_j)), T(0));
    return lax_friedrichs::pressure_plus(s, k, pi);
  }
};

/// No stabilisation: the bare SPH pressure term P/(Ωρ²) with P = g ρ²/(2ρ_w) and Π = 0 (no dissipation at
/// all; for custom pipelines that study what the stabilisers do).
struct no_stabiliser {
  static constexpr const char* name = "none";
  static constexpr bool reads_c_bar = false;
  template <class T>
  SWSPH_SIMD_INLINE pair_coefficients_t<T> operator()(const pair_state_t<T>& s, const flux_constants& k) const {
    return lax_friedrichs::pressure_plus(s, k, T(0));
  }
};

/// The pair state with both velocities set to 0 (the same depths): what a stabiliser gives there is its pressure
/// part alone (internal_forces' surface-gradient pressure subtracts it).
template <class T>
pair_state_t<T> at_rest(pair_state_t<T> s) {
  s.ulx = s.uly = s.urx = s.ury = T(0);
  return s;
}

/// Minmod limiter ψ(r) = max(0, min(1, r)).
inline real minmod(real r) { return std::max(real(0), std::min(real(1), r)); }

/// MUSCL reconstruction of one scalar on a pair (scheme.md §10): with Δ = φ_i − φ_j,
/// φ^L = φ_j + ½ψ(r^L)Δ, φ^R = φ_i − ½ψ(r^R)Δ, r^L = (∇φ_j·x_ij)/Δ, r^R = (∇φ_i·x_ij)/Δ, ψ the minmod limiter.
/// ψ(p/Δ)·Δ equals minmod(p, Δ) (0 for opposite signs, else the smaller in magnitude), so no division is
/// needed; a jump below `tiny` (relative to the values, scheme.md §21.3) counts as smooth (ψ = 1).
template <class T>
SWSPH_SIMD_INLINE void muscl(T phi_i, T phi_j, T proj_i, T proj_j, T& left, T& right) {
  using std::abs;
  const T jump = phi_i - phi_j;
  const T tiny = real(1e-10) * (abs(phi_i) + abs(phi_j)) + real(1e-30);
  const auto smooth = abs(jump) <= tiny;
  auto limited = [&](T p) {
    const T v = engine::select(p * jump <= T(0), T(0), engine::select(abs(p) < abs(jump), p, jump));
    return engine::select(smooth, jump, v);
  };
  left = phi_j + real(0.5) * limited(proj_j);
  right = phi_i - real(0.5) * limited(proj_i);
}

}  // namespace swsph::systems
