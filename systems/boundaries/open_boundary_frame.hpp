#pragma once
/// \file open_boundary_frame.hpp
/// Shared pieces of the open-boundary systems (scheme.md §16): the boundary list resource, the local frame
/// of a boundary and the mass-flux tally.
///
/// Local frame of boundary k (§16.1): ξ = (x − x_k)·n_k (positive inside the domain), ζ = (x − x_k)·t_k with
/// t_k the unit vector from the segment's start to its end (0 < ζ < ℓ_k on the boundary). The inverse is
/// x = x_k + ξ n_k + ζ t_k. Using the explicit start → end direction replaces the code's orientation flag σ_k,
/// whose inverse transform is wrong for σ_k = −1 (scheme.md §16.4 [!]).

#include <cstdint>
#include <vector>

#include "systems/setup/case_file.hpp"

namespace swsph::systems {

/// Resource: the case's open boundaries (std::vector<open_boundary_config>).
inline constexpr const char* open_boundaries_resource = "open_boundaries/config";
/// Resource: mass that entered and left through open boundaries (open_boundary_flux).
inline constexpr const char* open_boundary_flux_resource = "open_boundaries/flux";

/// Mass and particle tally of the open boundaries since the start of the run (checkpointed).
struct open_boundary_flux {
  double inflow_mass = 0;          ///< mass of buffer particles that became fluid [kg]
  double outflow_mass = 0;         ///< mass of fluid particles removed through a boundary
  std::uint64_t entered = 0;       ///< fluid particles created from buffer particles
  std::uint64_t left = 0;          ///< fluid particles removed
};

/// Local frame of one boundary.
struct boundary_frame {
  double x0, y0;    ///< start point
  double nx, ny;    ///< inward unit normal
  double tx, ty;    ///< unit tangent start → end
  double length;    ///< ℓ
  explicit boundary_frame(const open_boundary_config& b)
      : x0(b.x0), y0(b.y0), nx(b.nx), ny(b.ny), tx((b.x1 - b.x0) / b.length()), ty((b.y1 - b.y0) / b.length()),
        length(b.length()) {}
  /// Normal coordinate ξ of (x, y).
  double xi(double x, double y) const { return (x - x0) * nx + (y - y0) * ny; }
  /// Lateral coordinate ζ of (x, y).
  double zeta(double x, double y) const { return (x - x0) * tx + (y - y0) * ty; }
  /// Whether ζ lies on the segment.
  bool lateral(double zeta_value) const { return zeta_value >= 0 && zeta_value <= length; }
};

}  // namespace swsph::systems
