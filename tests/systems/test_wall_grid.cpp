// Proves that the wall grid (systems/boundaries/wall_grid) finds exactly what testing every segment finds: the
// same crossings and the same first wall met for 20 000 random steps against a 400-segment closed polyline,
// the same answers of near(), and the exact 1-D point test.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "systems/boundaries/wall_grid.hpp"

using namespace swsph::systems;

namespace {
/// A wiggly closed polyline (a "valley outline") of n segments around the origin.
std::vector<wall_line> outline(int n) {
  std::vector<wall_line> w;
  auto at = [&](int k) {
    const double a = 2 * std::numbers::pi * k / n, r = 10 + 2 * std::sin(7 * a) + 0.5 * std::cos(31 * a);
    return std::pair{r * std::cos(a), r * std::sin(a)};
  };
  for (int k = 0; k < n; ++k) {
    const auto [x0, y0] = at(k);
    const auto [x1, y1] = at(k + 1);
    w.push_back({x0, y0, x1, y1, 0.05});
  }
  return w;
}
}  // namespace

TEST_CASE("the wall grid finds the crossings and first hits of the every-segment test") {
  const auto walls = outline(400);
  const wall_grid grid(walls);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> pos(-13, 13), step(-0.4, 0.4);
  int crossings = 0;
  for (int k = 0; k < 20000; ++k) {
    const double px = pos(rng), py = pos(rng), qx = px + step(rng), qy = py + step(rng);
    bool brute = false;
    std::optional<wall_hit> first;
    for (std::uint32_t s = 0; s < walls.size(); ++s)
      if (auto t = segment_hit(walls[s], px, py, qx, qy)) {
        brute = true;
        if (!first || *t < first->t) first = wall_hit{*t, s};
      }
    crossings += brute;
    REQUIRE(grid.crosses(px, py, qx, qy) == brute);
    const auto hit = grid.first_hit(px, py, qx, qy);
    REQUIRE(hit.has_value() == brute);
    if (brute) {
      CHECK(hit->t == first->t);
      CHECK(hit->wall == first->wall);
    }
    // near(): any segment closer than r, against the distance to every segment.
    const double r = 0.3;
    bool close = false;
    for (const auto& w : walls) {
      const double tx = w.x1 - w.x0, ty = w.y1 - w.y0, l2 = tx * tx + ty * ty;
      const double s = std::clamp(((px - w.x0) * tx + (py - w.y0) * ty) / l2, 0.0, 1.0);
      close = close || std::hypot(px - w.x0 - s * tx, py - w.y0 - s * ty) < r;
    }
    REQUIRE(grid.near(px, py, r) == close);
  }
  MESSAGE(crossings << " of 20000 random steps cross the outline");
  CHECK(crossings > 100);  // the sample exercises the crossing branch
}

TEST_CASE("segment_hit gives the fraction of the step at the wall; 1-D walls are points") {
  const wall_line w{1.0, -1.0, 1.0, 1.0, 0.1};
  CHECK(*segment_hit(w, 0.0, 0.0, 2.0, 0.0) == doctest::Approx(0.5));
  CHECK(!segment_hit(w, 0.0, 0.0, 0.9, 0.0));
  CHECK(!segment_hit(w, 0.0, 1.5, 2.0, 1.5));   // passes beyond the wall's end
  CHECK(*segment_hit(w, 0.0, 0.0, 1.0, 0.0) == doctest::Approx(1.0));  // touching counts
  const wall_line p{0.0, 0.0, 0.0, 0.0, 0.025};
  const wall_grid g({p});
  CHECK(g.crosses(0.01, 0, -0.01, 0));
  CHECK(!g.crosses(0.01, 0, 0.02, 0));
  CHECK(g.first_hit(0.03, 0, -0.01, 0)->t == doctest::Approx(0.75));
}
