/// \file clipping.cpp
/// Lattice points against the domain, closed wall polygons and wall segments.

#include "systems/setup/geometry/clipping.hpp"

#include "systems/setup/geometry/segment_index.hpp"

#include <algorithm>
#include <cmath>

namespace swsph::systems::geometry {

std::string clip_counts::describe() const {
  return std::to_string(generated) + " lattice points, " + std::to_string(kept) + " kept; dropped " +
         std::to_string(outside_domain) + " outside the domain, " + std::to_string(solid_side) +
         " on the solid side of a closed wall, " + std::to_string(near_wall) + " too close to a wall";
}

double distance_to_segment(point p, point a, point b) {
  const double tx = b.x - a.x, ty = b.y - a.y;
  const double l2 = tx * tx + ty * ty;
  const double s = l2 > 0 ? std::clamp(((p.x - a.x) * tx + (p.y - a.y) * ty) / l2, 0.0, 1.0) : 0.0;
  return std::hypot(p.x - (a.x + s * tx), p.y - (a.y + s * ty));
}

std::vector<point> clip_points(const std::vector<point>& pts, const box& d, const std::vector<wall_polygon>& polygons,
                               const std::vector<wall_piece>& pieces, double margin, clip_counts& counts) {
  const bool any_tank = std::any_of(polygons.begin(), polygons.end(), [](const auto& w) { return w.fluid_inside; });
  std::vector<segment> segs;
  segs.reserve(pieces.size());
  for (const auto& w : pieces) segs.push_back({w.a, w.b});
  const segment_index near_walls(segs);  // only the pieces within `margin` of a point are measured
  std::vector<point> out;
  counts.generated += pts.size();
  for (const auto& p : pts) {
    if (!(p.x > d.x_min && p.x < d.x_max && p.y > d.y_min && p.y < d.y_max)) {
      ++counts.outside_domain;
      continue;
    }
    bool in_tank = !any_tank, in_obstacle = false;
    for (const auto& w : polygons) {
      const bool inside = w.shape.contains(p);
      if (w.fluid_inside) in_tank = in_tank || inside;
      else in_obstacle = in_obstacle || inside;
    }
    if (!in_tank || in_obstacle) {
      ++counts.solid_side;
      continue;
    }
    const auto candidates = near_walls.near({p.x - margin, p.x + margin, p.y - margin, p.y + margin});
    const bool near = std::any_of(candidates.begin(), candidates.end(),
                                  [&](std::size_t k) { return distance_to_segment(p, segs[k].a, segs[k].b) < margin; });
    if (near) {
      ++counts.near_wall;
      continue;
    }
    out.push_back(p);
  }
  counts.kept += out.size();
  return out;
}

}  // namespace swsph::systems::geometry
