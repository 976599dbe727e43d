#pragma once
/// \file lattice.hpp
/// The one lattice rule of fluid regions given by a polygon or a circle (and of rectangles that ask for it):
///  - square: points (x0 + (i + ½)Δ, y0 + (j + ½)Δ), one per Δ² cell;
///  - hexagonal: rows j at y0 + (j + ½)·Δ√3/2, points x0 + (i + ½ + (j mod 2)/2)Δ, one per Δ²√3/2;
/// for all integers i, j, kept when strictly inside the region. The origin (x0, y0) is fixed (the domain's
/// lower-left corner), and every coordinate is computed from its integer indices, never accumulated, so regions
/// sharing a spacing share their points and a region at x = 10⁶ m gets the same rows as one at x = 0: no row is
/// duplicated or lost to rounding. A rectangle exactly kΔ long aligned with the origin holds exactly k points.

#include <functional>
#include <string>
#include <vector>

#include "systems/setup/geometry/polygon.hpp"

namespace swsph::systems::geometry {

/// Square or hexagonal.
enum class lattice_kind { square, hexagonal };

/// Parses "square" | "hexagonal" (std::nullopt otherwise).
std::optional<lattice_kind> parse_lattice_kind(const std::string& name);

/// A lattice: kind, spacing Δ and fixed origin.
struct lattice_rule {
  lattice_kind kind = lattice_kind::square;
  double spacing = 0;
  point origin;
  /// Plan area per point: Δ² (square) or Δ²√3/2 (hexagonal).
  double cell_area() const;
  /// Points strictly inside `inside` whose cells may meet `bounds`, row by row (j, then i, increasing).
  std::vector<point> points(const box& bounds, const std::function<bool(point)>& inside) const;
};

}  // namespace swsph::systems::geometry
