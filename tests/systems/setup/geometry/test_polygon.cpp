// Proves the polygon primitives: strict inside test in both windings, signed area and winding, the defects a
// case polygon is refused for (too few points, repeats, self-intersection), covering, and circles and arcs.
#include <doctest/doctest.h>

#include <algorithm>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "systems/setup/geometry/polygon.hpp"

using namespace swsph::systems::geometry;

namespace {
// An L-shaped (non-convex) polygon, counter-clockwise: the unit square [0, 2]² less its top-right quarter.
const std::vector<point> l_shape = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
std::vector<point> reversed(std::vector<point> v) {
  std::reverse(v.begin(), v.end());
  return v;
}
}  // namespace

TEST_CASE("polygon: signed area and winding from the shoelace sum") {
  const polygon ccw(l_shape), cw(reversed(l_shape));
  CHECK(ccw.signed_area() == doctest::Approx(3.0));
  CHECK(cw.signed_area() == doctest::Approx(-3.0));
  CHECK(ccw.counter_clockwise());
  CHECK_FALSE(cw.counter_clockwise());
}

TEST_CASE("polygon: inside test is strict and independent of the winding") {
  for (const auto& v : {l_shape, reversed(l_shape)}) {
    const polygon p(v);
    CHECK(p.contains({0.5, 0.5}));
    CHECK(p.contains({1.5, 0.5}));
    CHECK(p.contains({0.5, 1.5}));
    CHECK_FALSE(p.contains({1.5, 1.5}));  // the missing quarter (inside the bounding box)
    CHECK_FALSE(p.contains({1.0, 1.5}));  // on an edge
    CHECK_FALSE(p.contains({0.0, 0.0}));  // a vertex
    CHECK_FALSE(p.contains({-1, 0.5}));
  }
}

TEST_CASE("polygon: distance to the boundary and covering") {
  const polygon p(l_shape);
  CHECK(p.distance_to_boundary({0.5, 0.5}) == doctest::Approx(0.5));
  CHECK(p.distance_to_boundary({1.5, 1.5}) == doctest::Approx(0.5));
  CHECK(p.distance_to_boundary({3, 0.5}) == doctest::Approx(1.0));
  const polygon inner({{0.2, 0.2}, {0.8, 0.2}, {0.8, 0.8}, {0.2, 0.8}});
  const polygon across({{0.5, 0.5}, {1.8, 0.5}, {1.8, 1.8}, {0.5, 1.8}});  // reaches into the missing quarter
  CHECK(p.covers(inner));
  CHECK(p.covers(polygon(reversed(inner.vertices()))));
  CHECK_FALSE(p.covers(across));
}

TEST_CASE("polygon: refuses fewer than three points, repeats, self-intersections (collinear points included)") {
  CHECK(polygon_defect({{0, 0}, {1, 0}})->find("at least three points") != std::string::npos);
  CHECK(polygon_defect({{0, 0}, {1, 0}, {1, 0}, {0, 1}})->find("point 3 repeats point 2") != std::string::npos);
  CHECK(polygon_defect({{0, 0}, {1, 0}, {0, 1}, {0, 0}})->find("closed implicitly") != std::string::npos);
  // Collinear points: the closing edge runs back over the others.
  CHECK(polygon_defect({{0, 0}, {1, 0}, {2, 0}})->find("does not intersect itself (edges 1 and 3") != std::string::npos);
  // A bow tie: edges 1 and 3 cross at (0.5, 0.5).
  const auto bow = polygon_defect({{0, 0}, {1, 1}, {1, 0}, {0, 1}});
  REQUIRE(bow);
  CHECK(bow->find("edges 1 and 3 meet at (0.5, 0.5)") != std::string::npos);
  // A vertex touching a non-adjacent edge is refused too.
  CHECK(polygon_defect({{0, 0}, {2, 0}, {2, 2}, {1, 0}, {0, 2}}));
  // An edge folding back on its predecessor (a spike).
  CHECK(polygon_defect({{0, 0}, {2, 0}, {1, 0}, {1, 1}}));
  CHECK_FALSE(polygon_defect(l_shape));
  CHECK_THROWS_AS(polygon({{0, 0}, {1, 1}, {1, 0}, {0, 1}}), std::invalid_argument);
}

TEST_CASE("circle: strict inside test, inscribed polygon with bounded edges, arcs with both ends") {
  const circle c{{10, -5}, 2.0};
  CHECK(c.contains({11.9, -5}));
  CHECK_FALSE(c.contains({12, -5}));
  const auto v = c.vertices(0.3);
  const std::size_t n = v.size();
  CHECK(n == static_cast<std::size_t>(std::ceil(2 * std::numbers::pi / (2 * std::asin(0.3 / 4)))));
  for (std::size_t k = 0; k < n; ++k) {
    CHECK(std::hypot(v[k].x - 10, v[k].y + 5) == doctest::Approx(2.0));
    const auto& q = v[(k + 1) % n];
    CHECK(std::hypot(q.x - v[k].x, q.y - v[k].y) <= 0.3 + 1e-12);
  }
  CHECK(polygon(v).counter_clockwise());
  const auto arc = c.vertices(0.3, 0, std::numbers::pi / 2);
  CHECK(arc.front().x == doctest::Approx(12.0));
  CHECK(arc.back().y == doctest::Approx(-3.0));
  CHECK(arc.back().x == doctest::Approx(10.0));
}
