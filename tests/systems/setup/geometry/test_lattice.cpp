// Proves the lattice rule: square and hexagonal points strictly inside a region, one per cell area, exactly k
// points along a region kΔ long, and no duplicated or lost rows at coordinates near 1500 m and 10⁶ m.
#include <doctest/doctest.h>

#include <cmath>
#include <set>

#include "systems/setup/geometry/lattice.hpp"

using namespace swsph::systems::geometry;

namespace {
/// Points of the rectangle [x0, x0 + kx·Δ] × [y0, y0 + ky·Δ] on the square lattice from `origin`.
std::vector<point> rect_points(point origin, double x0, double y0, int kx, int ky, double d) {
  const lattice_rule rule{lattice_kind::square, d, origin};
  const box b{x0, x0 + kx * d, y0, y0 + ky * d};
  return rule.points(b, [&](point p) { return p.x > b.x_min && p.x < b.x_max && p.y > b.y_min && p.y < b.y_max; });
}
std::size_t distinct_rows(const std::vector<point>& pts) {
  std::set<double> ys;
  for (const auto& p : pts) ys.insert(p.y);
  return ys.size();
}
}  // namespace

TEST_CASE("lattice: a region exactly k spacings long holds exactly k points per axis") {
  const auto pts = rect_points({0, 0}, 0.0, 0.0, 7, 3, 0.1);
  CHECK(pts.size() == 21);
  CHECK(distinct_rows(pts) == 3);
  CHECK(pts.front().x == doctest::Approx(0.05));
  CHECK(pts.front().y == doctest::Approx(0.05));
}

TEST_CASE("lattice: no duplicated rows near x = 1500 m and x = 1e6 m (integer indices from a fixed origin)") {
  // The failure: a generated block at ~1500 m doubled every row. With Δ = 0.05 and 2.0 = 40Δ,
  // the same rectangle far from the origin must hold the same 40 × 40 points in 40 distinct rows.
  for (double at : {0.0, 1500.0, 1.0e6}) {
    CAPTURE(at);
    const auto pts = rect_points({at - 3.0, at - 7.0}, at, at, 40, 40, 0.05);
    CHECK(pts.size() == 1600);
    CHECK(distinct_rows(pts) == 40);
    std::set<std::pair<double, double>> unique;
    for (const auto& p : pts) unique.insert({p.x, p.y});
    CHECK(unique.size() == pts.size());
    // Every row is exactly Δ from the next (computed from indices, not accumulated).
    std::set<double> ys;
    for (const auto& p : pts) ys.insert(p.y);
    double prev = *ys.begin();
    for (auto it = std::next(ys.begin()); it != ys.end(); ++it) {
      CHECK(*it - prev == doctest::Approx(0.05).epsilon(1e-6));
      prev = *it;
    }
  }
}

TEST_CASE("lattice: hexagonal rows are Δ√3/2 apart, odd rows shifted by Δ/2, one point per Δ²√3/2") {
  const double d = 0.1;
  const lattice_rule rule{lattice_kind::hexagonal, d, {0, 0}};
  CHECK(rule.cell_area() == doctest::Approx(d * d * std::sqrt(3.0) / 2));
  const box b{0, 10, 0, 10};
  const auto pts = rule.points(b, [&](point p) { return p.x > 0 && p.x < 10 && p.y > 0 && p.y < 10; });
  // Count ≈ area / cell area (the boundary strip accounts for the difference, below one row and one column).
  const double expected = 100 / rule.cell_area();
  CHECK(std::abs(static_cast<double>(pts.size()) - expected) < 10 / d + 10 / (d * std::sqrt(3.0) / 2));
  // Nearest neighbours are all Δ apart: the first point of row 0 and of row 1.
  const point a = pts.front();
  const point* b1 = nullptr;
  for (const auto& p : pts)
    if (p.y > a.y + 1e-9) {
      b1 = &p;
      break;
    }
  REQUIRE(b1);
  CHECK(b1->y - a.y == doctest::Approx(d * std::sqrt(3.0) / 2));
  CHECK(b1->x - a.x == doctest::Approx(d / 2));
  CHECK(std::hypot(b1->x - a.x, b1->y - a.y) == doctest::Approx(d));
}

TEST_CASE("lattice: circle points are strictly inside and their count approaches πr²/Δ²") {
  const circle c{{0, 0}, 1.0};
  for (auto kind : {lattice_kind::square, lattice_kind::hexagonal}) {
    const lattice_rule rule{kind, 0.02, {-5, -5}};
    const auto pts = rule.points({-1, 1, -1, 1}, [&](point p) { return c.contains(p); });
    for (const auto& p : pts) CHECK(std::hypot(p.x, p.y) < 1.0);
    const double area = static_cast<double>(pts.size()) * rule.cell_area();
    CHECK(std::abs(area - std::numbers::pi) < 2 * std::numbers::pi * 0.02);  // within one spacing strip
  }
  CHECK(parse_lattice_kind("hexagonal") == lattice_kind::hexagonal);
  CHECK_FALSE(parse_lattice_kind("triangle"));
}
