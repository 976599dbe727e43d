/// \file lattice.cpp
/// Square and hexagonal lattices indexed by integers from a fixed origin.

#include "systems/setup/geometry/lattice.hpp"

#include <cmath>
#include <cstdint>

namespace swsph::systems::geometry {

std::optional<lattice_kind> parse_lattice_kind(const std::string& name) {
  if (name == "square") return lattice_kind::square;
  if (name == "hexagonal") return lattice_kind::hexagonal;
  return std::nullopt;
}

double lattice_rule::cell_area() const {
  return kind == lattice_kind::square ? spacing * spacing : spacing * spacing * std::sqrt(3.0) / 2;
}

std::vector<point> lattice_rule::points(const box& b, const std::function<bool(point)>& inside) const {
  const double dx = spacing;
  const double dy = kind == lattice_kind::square ? spacing : spacing * std::sqrt(3.0) / 2;
  // Index ranges covering the box with one index to spare on each side (the inside test decides).
  const auto j0 = static_cast<std::int64_t>(std::floor((b.y_min - origin.y) / dy)) - 1;
  const auto j1 = static_cast<std::int64_t>(std::ceil((b.y_max - origin.y) / dy)) + 1;
  const auto i0 = static_cast<std::int64_t>(std::floor((b.x_min - origin.x) / dx)) - 1;
  const auto i1 = static_cast<std::int64_t>(std::ceil((b.x_max - origin.x) / dx)) + 1;
  std::vector<point> out;
  for (std::int64_t j = j0; j <= j1; ++j) {
    const double y = origin.y + (static_cast<double>(j) + 0.5) * dy;
    const double shift = kind == lattice_kind::hexagonal && (j % 2 + 2) % 2 == 1 ? 0.5 : 0.0;
    for (std::int64_t i = i0; i <= i1; ++i) {
      const point p{origin.x + (static_cast<double>(i) + 0.5 + shift) * dx, y};
      if (inside(p)) out.push_back(p);
    }
  }
  return out;
}

}  // namespace swsph::systems::geometry
