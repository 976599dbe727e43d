/// \file polygon.cpp
/// Polygons and circles on Boost.Geometry (strict inside test, validity with the reason, distances).

#include "systems/setup/geometry/polygon.hpp"

#include <algorithm>
// Boost 1.74's rescale policy trips GCC 12's -Wmaybe-uninitialized inside covered_by (a known false positive).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#pragma GCC diagnostic pop
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace swsph::systems::geometry {

namespace bg = boost::geometry;
using bg_point = bg::model::d2::point_xy<double>;
using bg_polygon = bg::model::polygon<bg_point, false, false>;  // counter-clockwise, open ring
using bg_segment = bg::model::segment<bg_point>;

namespace {
/// The Boost polygon of a vertex list, oriented counter-clockwise (Boost's predicates need the declared order).
bg_polygon to_boost(const std::vector<point>& v) {
  bg_polygon p;
  for (const auto& q : v) p.outer().emplace_back(q.x, q.y);
  if (signed_area(v) < 0) std::reverse(p.outer().begin(), p.outer().end());
  return p;
}

std::string fmt(point p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.9g, %.9g)", p.x, p.y);
  return buf;
}
}  // namespace

double signed_area(const std::vector<point>& v) {
  double a = 0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const auto& p = v[k];
    const auto& q = v[(k + 1) % v.size()];
    a += (p.x - q.x) * (p.y + q.y);  // trapezoids against y = 0, summed with their sign: the shoelace sum
  }
  return 0.5 * a;
}

std::optional<std::string> polygon_defect(const std::vector<point>& v) {
  const std::size_t n = v.size();
  if (n < 3) return "at least three points (got " + std::to_string(n) + ")";
  for (std::size_t k = 0; k < n; ++k) {
    const auto& p = v[k];
    const auto& q = v[(k + 1) % n];
    if (p.x == q.x && p.y == q.y)
      return k + 1 == n ? "a last point different from the first (the polygon is closed implicitly)"
                        : "distinct consecutive points (point " + std::to_string(k + 2) + " repeats point " +
                              std::to_string(k + 1) + ")";
  }
  // Boost.Geometry finds crossings and touching edges; name them from our own 1-based edge numbers.
  std::vector<bg_segment> edges;
  for (std::size_t k = 0; k < n; ++k)
    edges.emplace_back(bg_point(v[k].x, v[k].y), bg_point(v[(k + 1) % n].x, v[(k + 1) % n].y));
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b) {
      const bool adjacent = b == a + 1 || (a == 0 && b == n - 1);
      std::vector<bg_point> at;
      bg::intersection(edges[a], edges[b], at);
      // Adjacent edges share exactly their common vertex; any other contact (or overlap) is a defect.
      const bool defect = adjacent ? at.size() > 1 : bg::intersects(edges[a], edges[b]);
      if (defect) {
        const point where = at.empty() ? v[b] : point{bg::get<0>(at.front()), bg::get<1>(at.front())};
        return "a polygon that does not intersect itself (edges " + std::to_string(a + 1) + " and " +
               std::to_string(b + 1) + " meet at " + fmt(where) + ")";
      }
    }
  std::string reason;
  if (!bg::is_valid(to_boost(v), reason)) return "a simple polygon (" + reason + ")";
  return std::nullopt;
}

struct polygon::impl {
  bg_polygon ring;  ///< counter-clockwise copy for Boost's predicates
};

polygon::polygon(std::vector<point> vertices) : vertices_(std::move(vertices)) {
  if (auto d = polygon_defect(vertices_)) throw std::invalid_argument(*d);
  impl_ = std::make_shared<const impl>(impl{to_boost(vertices_)});
  signed_area_ = geometry::signed_area(vertices_);
  bounds_ = {vertices_[0].x, vertices_[0].x, vertices_[0].y, vertices_[0].y};
  for (const auto& p : vertices_) {
    bounds_.x_min = std::min(bounds_.x_min, p.x);
    bounds_.x_max = std::max(bounds_.x_max, p.x);
    bounds_.y_min = std::min(bounds_.y_min, p.y);
    bounds_.y_max = std::max(bounds_.y_max, p.y);
  }
}

bool polygon::contains(point p) const {
  if (p.x <= bounds_.x_min || p.x >= bounds_.x_max || p.y <= bounds_.y_min || p.y >= bounds_.y_max) return false;
  return bg::within(bg_point(p.x, p.y), impl_->ring);
}

double polygon::distance_to_boundary(point p) const {
  double d = 1e300;
  const std::size_t n = vertices_.size();
  for (std::size_t k = 0; k < n; ++k) {
    const bg_segment s(bg_point(vertices_[k].x, vertices_[k].y),
                       bg_point(vertices_[(k + 1) % n].x, vertices_[(k + 1) % n].y));
    d = std::min(d, static_cast<double>(bg::distance(bg_point(p.x, p.y), s)));
  }
  return d;
}

bool polygon::covers(const polygon& other) const {
  return bg::covered_by(other.impl_->ring, impl_->ring);
}

bool circle::contains(point p) const { return std::hypot(p.x - centre.x, p.y - centre.y) < radius; }

std::vector<point> circle::vertices(double max_edge, double from, std::optional<double> to) const {
  const double sweep = to ? *to - from : 2 * std::numbers::pi;
  // A chord of angle θ is 2r sin(θ/2) long: the fewest equal chords no longer than max_edge.
  const double theta_max = 2 * std::asin(std::min(1.0, max_edge / (2 * radius)));
  const auto n = static_cast<std::size_t>(std::max(to ? 1.0 : 3.0, std::ceil(sweep / theta_max - 1e-12)));
  std::vector<point> out;
  const std::size_t last = to ? n : n - 1;
  for (std::size_t k = 0; k <= last; ++k) {
    const double a = from + sweep * static_cast<double>(k) / static_cast<double>(n);
    out.push_back({centre.x + radius * std::cos(a), centre.y + radius * std::sin(a)});
  }
  return out;
}

}  // namespace swsph::systems::geometry
