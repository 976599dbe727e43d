// Proves clipping: points outside the domain, inside an obstacle polygon (either winding), outside every tank
// polygon, and within the margin of a wall are dropped and counted by reason; the rest are kept in order; the
// indexed margin test agrees with a scan of every wall piece.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "systems/setup/geometry/clipping.hpp"
#include "systems/setup/geometry/lattice.hpp"

using namespace swsph::systems::geometry;

TEST_CASE("clipping: an obstacle polygon drops the points inside it, in either winding") {
  const lattice_rule rule{lattice_kind::square, 0.1, {0, 0}};
  const box domain{0, 2, 0, 1};
  const auto pts = rule.points(domain, [](point) { return true; });
  std::vector<point> building = {{0.5, 0.3}, {0.9, 0.3}, {0.9, 0.7}, {0.5, 0.7}};
  for (bool flip : {false, true}) {
    auto v = building;
    if (flip) std::reverse(v.begin(), v.end());
    clip_counts n;
    const auto kept = clip_points(pts, domain, {{polygon(v), false}}, {}, 0.0, n);
    // The lattice over-covers the box by one index on each side (23 × 13 offered), 20 × 10 in the domain,
    // 4 × 4 cell centres (0.55 ... 0.85, 0.35 ... 0.65) in the building.
    CHECK(n.generated == pts.size());
    CHECK(n.outside_domain == pts.size() - 200);
    CHECK(n.solid_side == 16);
    CHECK(n.kept == 184);
    CHECK(kept.size() == 184);
    CHECK(std::none_of(kept.begin(), kept.end(), [](point p) { return p.x > 0.5 && p.x < 0.9 && p.y > 0.3 && p.y < 0.7; }));
  }
}

TEST_CASE("clipping: with tanks, points outside every tank are dropped; margins count apart") {
  const lattice_rule rule{lattice_kind::square, 0.1, {0, 0}};
  const box domain{0, 4, 0, 1};
  const auto pts = rule.points(domain, [&](point p) { return p.x > 0 && p.x < 4 && p.y > 0 && p.y < 1; });
  REQUIRE(pts.size() == 400);
  const polygon left({{0, 0}, {1, 0}, {1, 1}, {0, 1}}), right({{3, 0}, {3, 1}, {4, 1}, {4, 0}});  // cw second
  clip_counts n;
  const auto kept = clip_points(pts, domain, {{left, true}, {right, true}}, {}, 0.0, n);
  CHECK(n.solid_side == 200);
  CHECK(kept.size() == 200);
  // A wall along x = 0.5 with a margin of 0.06 drops the two columns at 0.45 and 0.55 (0.05 away).
  clip_counts m;
  const auto kept2 = clip_points(pts, domain, {{left, true}}, {{{0.5, 0}, {0.5, 1}}}, 0.06, m);
  CHECK(m.near_wall == 20);
  CHECK(m.solid_side == 300);
  CHECK(kept2.size() == 80);
  CHECK(m.describe().find("20 too close to a wall") != std::string::npos);
  CHECK(distance_to_segment({2, 3}, {0, 0}, {1, 0}) == doctest::Approx(std::hypot(1.0, 3.0)));
}

TEST_CASE("clipping: the wall margin found through the segment index equals a scan of every wall piece") {
  // A wavy wall of 4000 short pieces across a 200 × 100 lattice: the indexed margin test must drop exactly the
  // points a scan over every piece drops (checked on every point), and costs O(points · log pieces).
  const lattice_rule rule{lattice_kind::square, 0.05, {0, 0}};
  const box domain{0, 10, 0, 5};
  const auto pts = rule.points(domain, [](point) { return true; });
  std::vector<wall_piece> pieces;
  const std::size_t n = 4000;
  for (std::size_t k = 0; k < n; ++k) {
    const double x0 = 10.0 * static_cast<double>(k) / n, x1 = 10.0 * static_cast<double>(k + 1) / n;
    pieces.push_back({{x0, 2.5 + 0.3 * std::sin(x0 * 7)}, {x1, 2.5 + 0.3 * std::sin(x1 * 7)}});
  }
  const double margin = 0.0125;
  clip_counts counts;
  const auto kept = clip_points(pts, domain, {}, pieces, margin, counts);
  std::size_t near = 0;
  for (const auto& p : pts)
    near += std::any_of(pieces.begin(), pieces.end(), [&](const auto& w) { return distance_to_segment(p, w.a, w.b) < margin; });
  CHECK(counts.near_wall == near);
  CHECK(near > 50);
  CHECK(kept.size() == pts.size() - near - counts.outside_domain);
  CHECK(counts.solid_side == 0);
}
