#pragma once
/// \file solver_settings.hpp
/// Numerical settings shared by the SPH-SWE systems, held in the world as the read-only resource
/// `solver/settings` (written only during set-up, so it adds no edges to the graph).

#include <string>
#include <string_view>

#include "engine/real.hpp"
#include "systems/kernels/kernels.hpp"

namespace swsph::systems {

/// The three stabilisations of the seed (scheme.md §11), and `none` (the bare SPH pressure term, no
/// dissipation: a numerical experiment for custom pipelines, not accepted by case files).
enum class stabiliser_kind { artificial_viscosity, lax_friedrichs, riemann, none };

/// Parses "artificial_viscosity" | "lax_friedrichs" | "riemann" | "none"; throws std::invalid_argument
/// listing them.
stabiliser_kind stabiliser_from_name(std::string_view name);
/// Name of a stabiliser.
std::string_view stabiliser_name(stabiliser_kind k);

/// Resource name of the settings.
inline constexpr std::string_view settings_resource = "solver/settings";

/// Settings of one run.
struct solver_settings {
  int dim = 2;                                  ///< 1 or 2 (d_m)
  kernel_kind kernel = kernel_kind::cubic_spline;  ///< SPH kernel
  real support = 2;                             ///< kernel support factor κ (radius κh)
  real gravity = real(9.81);                    ///< g [m/s²], one value everywhere (scheme.md §21.2)
  real water_density = 1000;                    ///< ρw [kg/m³]
  stabiliser_kind stabiliser = stabiliser_kind::riemann;  ///< §11
  bool muscl = true;                            ///< MUSCL reconstruction with minmod (§10)
  /// The two-shocks Riemann pressure on both halves of a pair with the pair's densities, p*/(ρ_iρ_j√(Ω_iΩ_j))
  /// (numerics.riemann_weight = "pair"), instead of each half with its own, p*/(Ω_iρ_i²) and p*/(Ω_jρ_j²)
  /// ("particle", the seed's; fluxes/stabilisers.hpp).
  bool riemann_pair_weight = false;
  real viscosity_alpha = 2;                     ///< Monaghan α_Π (§11.2)
  real newton_tolerance = real(1e-3);           ///< relative density residual (§9.2)
  int newton_max_iterations = 50;               ///< k_max (at most k_max + 1 updates)
  int newton_every = 1;                         ///< iterate every N steps, predictor only otherwise
  real friction_min_depth = real(1e-3);         ///< d_min,f of the friction term [m] (§12)
  /// Manning friction point-implicit in the leap-frog kick (systems/integration/leapfrog.hpp), the default; false:
  /// explicit in bed_sources, as the seed's code (§12), unstable where g n²|u|Δt/d^{4/3} > 2 (thin fast layers).
  bool implicit_friction = true;
  /// The pressure term from the corrected surface gradient, a_p = −g(∇̃η − ∇b) (numerics.pressure =
  /// "surface_gradient", systems/fluxes/internal_forces.hpp; well balanced at shorelines), instead of the seed's
  /// symmetric pair form (false, the default).
  bool surface_gradient = false;
  /// s0 of the surface-gradient pressure's weight w = 1/(1 + (|∇̃η|/s0)²): the balanced form where the surface is
  /// flatter than s0, the symmetric one where it is steeper (a dam face, a bore).
  real surface_gradient_slope = real(0.01);
  real cfl = real(0.4);                         ///< Courant number (§13)
  real dt_max = 10;                             ///< maximum (or fixed) time step [s]
  bool fixed_step = false;                      ///< fixed step dt_max instead of CFL
  real h_over_dx = real(1.2);                   ///< c_h (h = c_h Δ), also the image mass 2c_h (§15)
  real epsilon = 0;                             ///< ε = 0.1 h0_max, set at start-up (§11, §8.4)
  real bed_dt_length = 0;                       ///< c_h sqrt(V_b,min) if there is a bed, else 0 (§13)
  real search_skin = real(1.05);                ///< neighbour lists built with κ·skin·h, valid while h grows less
  /// The depth the density law is followed down to [m]: inside the Newton iteration h ≤
  /// h0·max(1, (d0/min_depth)^{1/d_m}) (systems/depth_newton/smoothing_length_cap.hpp); 0: no such cap.
  real min_depth = 0;
  real h_cap_factor = 4;    ///< h ≤ h_cap_factor·h0 inside the Newton iteration (§9.3 [rec]); 0: no such cap
  real h_growth_limit = 0;  ///< per step h ≤ h_growth_limit·max(h at the start, predicted h); 0: no bound
};

}  // namespace swsph::systems
