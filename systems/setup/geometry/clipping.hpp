#pragma once
/// \file clipping.hpp
/// Clipping of a fluid region's lattice points against the domain and the walls, with the count and the reason of
/// every point dropped (the set-up log prints them):
///  - outside the domain (not strictly inside its rectangle);
///  - on the solid side of a closed wall polygon: inside a polygon whose fluid is outside (a building), or
///    outside every polygon whose fluid is inside (a tank) when there is at least one;
///  - closer than `margin` to any wall segment (open or closed), where a particle would start on the wall.

#include <cstddef>
#include <string>
#include <vector>

#include "systems/setup/geometry/polygon.hpp"

namespace swsph::systems::geometry {

/// A closed wall polygon and the side its fluid is on.
struct wall_polygon {
  polygon shape;
  bool fluid_inside = true;  ///< a tank (fluid inside) or an obstacle (fluid outside)
};

/// A straight piece of wall.
struct wall_piece {
  point a, b;
};

/// How many points were offered and why the dropped ones were dropped.
struct clip_counts {
  std::size_t generated = 0, kept = 0, outside_domain = 0, solid_side = 0, near_wall = 0;
  /// "N generated, M kept; dropped: a outside the domain, b inside walls, c within margin of a wall".
  std::string describe() const;
};

/// Distance from p to the segment [a, b].
double distance_to_segment(point p, point a, point b);

/// The points of `pts` that are kept, in order; `counts` receives the tallies.
std::vector<point> clip_points(const std::vector<point>& pts, const box& domain,
                               const std::vector<wall_polygon>& polygons, const std::vector<wall_piece>& pieces,
                               double margin, clip_counts& counts);

}  // namespace swsph::systems::geometry
