// Proves the fluid regions and wall shapes of the case reader: polygon and circle regions on the lattice rule,
// clipping against closed walls (a building in either winding, a tank worked out from the geometry), circle and
// arc walls, the errors for bad geometry, overlaps between regions of every shape, and a radial dam break from a
// circle that stays radially symmetric.
#include <doctest/doctest.h>

#include <cmath>
#include <map>
#include <numbers>

#include "components/particle.hpp"
#include "components/shallow_water.hpp"
#include "engine/error.hpp"
#include "systems/setup/initial_particles.hpp"
#include "case_support.hpp"

using namespace swsph;

namespace {
/// A 2-D case over [0, 4] × [0, 2] with `tables` appended (fluid and walls).
std::string case_text(const std::string& tables, const std::string& time = "end = 0.1\n") {
  return R"(
[case]
name = "regions"
dimension = 2
[domain]
x = [0.0, 4.0]
y = [0.0, 2.0]
[time]
)" + time + tables;
}

systems::case_config load(const std::string& tables) { return systems::load_case_text(case_text(tables), "mem/case.toml"); }

std::vector<std::pair<double, double>> fluid_points(const systems::case_config& c) {
  engine::particle_store s("fluid");
  systems::generate_fluid(c, s);
  std::vector<std::pair<double, double>> out;
  auto x = s.get<components::position_x>(), y = s.get<components::position_y>();
  for (std::size_t k = 0; k < s.size(); ++k) out.emplace_back(x[k], y[k]);
  return out;
}

std::string error_of(const std::string& tables) {
  return test::message_of<engine::input_error>([&] { load(tables); });
}

engine::system_registry registry() {
  engine::system_registry r;
  systems::register_solver_systems(r);
  return r;
}

const std::string tank = R"(
[[wall]]
polyline = [[0.0, 0.0], [4.0, 0.0], [4.0, 2.0], [0.0, 2.0]]
closed = true
)";
}  // namespace

TEST_CASE("a polygon region holds the lattice points strictly inside it, one per spacing squared") {
  // A right triangle with legs 2 m on the 0.1 m square lattice from the domain corner: points (i + ½)Δ with
  // x + y < 2, i.e. i + j + 1 < 20: 190 points (area 2 m² ≈ 200Δ²), in either winding.
  for (const char* poly : {"[[0.0, 0.0], [2.0, 0.0], [0.0, 2.0]]", "[[0.0, 2.0], [2.0, 0.0], [0.0, 0.0]]"}) {
    const auto c = load(std::string("[[fluid]]\npolygon = ") + poly + "\nspacing = 0.1\ndepth = 0.2\n");
    CHECK(c.fluid[0].shape == "polygon");
    const auto pts = fluid_points(c);
    CHECK(pts.size() == 190);
    for (const auto& [x, y] : pts) CHECK(x + y < 2.0);
  }
}

TEST_CASE("a circle region on the square and hexagonal lattices: points inside, area close to πr²") {
  for (const char* lat : {"square", "hexagonal"}) {
    CAPTURE(lat);
    const auto c = load(std::string("[[fluid]]\ncentre = [2.0, 1.0]\nradius = 0.8\nspacing = 0.05\ndepth = 0.2\nlattice = \"") +
                        lat + "\"\n");
    engine::particle_store s("fluid");
    systems::generate_fluid(c, s);
    auto x = s.get<components::position_x>(), y = s.get<components::position_y>();
    auto A = s.get<components::area>();
    double area = 0;
    for (std::size_t k = 0; k < s.size(); ++k) {
      CHECK(std::hypot(x[k] - 2.0, y[k] - 1.0) < 0.8);
      area += A[k];
    }
    CHECK(std::abs(area - std::numbers::pi * 0.64) < 2 * std::numbers::pi * 0.8 * 0.05 * 0.5);
  }
}

TEST_CASE("fluid regions are clipped against a building in either winding, with the tank from the geometry") {
  const std::string fluid = "[[fluid]]\nx = [0.0, 4.0]\ny = [0.0, 2.0]\nspacing = 0.1\ndepth = 0.2\nlattice = \"square\"\n";
  const auto open = fluid_points(load(fluid + tank));
  CHECK(open.size() == 800);
  for (const char* building : {"[[1.0, 0.5], [2.0, 0.5], [2.0, 1.5], [1.0, 1.5]]", "[[1.0, 1.5], [2.0, 1.5], [2.0, 0.5], [1.0, 0.5]]"}) {
    const auto c = load(fluid + tank + "[[wall]]\nclosed = true\npolyline = " + building + "\n");
    REQUIRE(c.wall_outlines.size() == 2);
    CHECK(c.wall_outlines[0].fluid_inside);   // covers the whole fluid region: the tank
    CHECK_FALSE(c.wall_outlines[1].fluid_inside);  // inside the water: a building
    // Its normals point out of the building whatever the winding: the segment along y = 0.5 faces -y.
    bool found = false;
    for (const auto& w : c.walls)
      if (w.y0 == 0.5 && w.y1 == 0.5) {
        CHECK(w.ny == doctest::Approx(-1.0));
        found = true;
      }
    CHECK(found);
    const auto pts = fluid_points(c);
    CHECK(pts.size() == 800 - 100);  // the 10 × 10 points inside the building
    for (const auto& [x, y] : pts) CHECK_FALSE((x > 1.0 && x < 2.0 && y > 0.5 && y < 1.5));
  }
  // fluid = "inside" on the small polygon makes it a second tank: only its points and... none outside both.
  const auto c2 = load(fluid + "[[wall]]\nclosed = true\nfluid = \"inside\"\npolyline = [[1.0, 0.5], [2.0, 0.5], [2.0, 1.5], [1.0, 1.5]]\n");
  CHECK(fluid_points(c2).size() == 100);
}

TEST_CASE("circle and arc walls: normals towards the fluid side, chords no longer than the spacing") {
  const auto c = load("[[fluid]]\ncentre = [2.0, 1.0]\nradius = 0.5\nspacing = 0.05\ndepth = 0.2\n"
                      "[[wall]]\ncentre = [2.0, 1.0]\nradius = 0.6\nspacing = 0.025\n"
                      "[[wall]]\ncentre = [2.0, 1.0]\nradius = 0.9\narc = [0.0, 90.0]\nfluid = \"outside\"\nspacing = 0.025\n");
  REQUIRE(c.wall_outlines.size() == 1);
  CHECK(c.wall_outlines[0].fluid_inside);
  for (const auto& w : c.walls) {
    const double mx = 0.5 * (w.x0 + w.x1) - 2.0, my = 0.5 * (w.y0 + w.y1) - 1.0;
    const double r = std::hypot(mx, my);
    CHECK(std::hypot(w.x1 - w.x0, w.y1 - w.y0) <= 0.025 + 1e-12);
    // Inner circle (fluid inside): normal towards the centre; the arc (fluid outside): away from it.
    const double radial = (w.nx * mx + w.ny * my) / r;
    CHECK(radial == doctest::Approx(r < 0.7 ? -1.0 : 1.0).epsilon(1e-3));
  }
}

TEST_CASE("bad geometry is an input error naming the file and key") {
  CHECK(error_of("[[fluid]]\npolygon = [[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]\nspacing = 0.1\ndepth = 0.1\n")
            .find("mem/case.toml: key 'fluid[0].polygon': expected a polygon that does not intersect itself (edges 1 and 3") !=
        std::string::npos);
  CHECK(error_of("[[fluid]]\npolygon = [[0.0, 0.0], [1.0, 1.0]]\nspacing = 0.1\ndepth = 0.1\n")
            .find("key 'fluid[0].polygon': expected an array of at least three [x, y] points") != std::string::npos);
  CHECK(error_of("[[fluid]]\ncentre = [3.9, 1.0]\nradius = 0.5\nspacing = 0.1\ndepth = 0.1\n")
            .find("fluid[0] lies (partly) outside the [domain]") != std::string::npos);
  CHECK(error_of("[[fluid]]\ncentre = [2.0, 1.0]\nradius = 0.5\nx = [0.0, 1.0]\nspacing = 0.1\ndepth = 0.1\n")
            .find("key 'fluid[0].x': expected nothing for a circle region") != std::string::npos);
  CHECK(error_of("[[fluid]]\ncentre = [2.0, 1.0]\nradius = 0.5\nspacing = 0.1\nsurface = [1.0, 1.0, 1.0, 1.0]\n")
            .find("key 'fluid[0].surface': expected one surface elevation for a circle region") != std::string::npos);
  CHECK(error_of("[[fluid]]\nx = [0.0, 1.0]\ny = [0.0, 1.0]\nspacing = 0.1\ndepth = 0.1\nlattice = \"triangle\"\n")
            .find("key 'fluid[0].lattice': expected \"square\" or \"hexagonal\"") != std::string::npos);
  const std::string fluid = "[[fluid]]\nx = [0.0, 1.0]\ny = [0.0, 1.0]\nspacing = 0.1\ndepth = 0.1\n";
  CHECK(error_of(fluid + "[[wall]]\nclosed = true\npolyline = [[0.5, 0.5], [3.0, 1.5], [3.0, 0.5], [0.5, 1.5]]\n")
            .find("key 'wall[0].polyline': expected a polygon that does not intersect itself") != std::string::npos);
  CHECK(error_of(fluid + "[[wall]]\npolyline = [[0.5, 0.5], [3.0, 1.5]]\nfluid = \"inside\"\nfluid_side = \"left\"\n")
            .find("key 'wall[0].fluid': expected either fluid_side or fluid") != std::string::npos);
  CHECK(error_of(fluid + "[[wall]]\ncentre = [2.0, 1.0]\nradius = 0.5\narc = [0.0, 90.0]\n")
            .find("key 'wall[0].fluid': expected \"inside\" or \"outside\" (an arc") != std::string::npos);
  // A region entirely inside a building keeps no particle: an error at set-up naming the region.
  const auto msg = test::case_error(case_text(fluid + "[[wall]]\nclosed = true\nfluid = \"outside\"\n"
                                                      "polyline = [[-0.0, 0.0], [1.5, 0.0], [1.5, 1.5], [0.0, 1.5]]\n"),
                                    "mem/case.toml", registry());
  CHECK(msg.find("mem/case.toml: fluid[0] holds no particle after clipping") != std::string::npos);
}

TEST_CASE("overlapping regions of any shape are an input error; regions that only touch are not") {
  const auto rect = [](const std::string& x, const std::string& y) {
    return "[[fluid]]\nx = " + x + "\ny = " + y + "\nspacing = 0.1\ndepth = 0.1\n";
  };
  const auto disc = [](const std::string& c, const std::string& r) {
    return "[[fluid]]\ncentre = " + c + "\nradius = " + r + "\nspacing = 0.1\ndepth = 0.1\n";
  };
  const auto poly = [](const std::string& v) { return "[[fluid]]\npolygon = " + v + "\nspacing = 0.1\ndepth = 0.1\n"; };
  const std::string triangle = "[[1.0, 0.0], [2.0, 0.0], [1.0, 1.0]]";  // its hypotenuse runs from (2, 0) to (1, 1)
  // Touching: a shared edge, a shared hypotenuse, a tangent disc, discs touching each other, a disc in a notch.
  CHECK_NOTHROW(load(rect("[0.0, 1.0]", "[0.0, 1.0]") + poly(triangle)));
  CHECK_NOTHROW(load(poly(triangle) + poly("[[2.0, 0.0], [2.0, 1.0], [1.0, 1.0]]")));
  CHECK_NOTHROW(load(rect("[0.0, 1.0]", "[0.0, 1.0]") + disc("[1.5, 0.5]", "0.5")));
  CHECK_NOTHROW(load(disc("[1.0, 1.0]", "0.5") + disc("[2.0, 1.0]", "0.5")));
  CHECK_NOTHROW(load(poly("[[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [1.0, 2.0], [1.0, 1.0], [0.0, 1.0]]") +
                     disc("[0.5, 1.5]", "0.5")));  // the disc sits in the L's missing corner, tangent to both sides
  // Overlapping: each pair of shapes, named by the file's own indices and shapes.
  const auto overlap = [&](const std::string& tables) { return error_of(rect("[3.0, 4.0]", "[1.0, 2.0]") + tables); };
  CHECK(overlap(rect("[0.0, 1.0]", "[0.0, 1.0]") + poly("[[0.9, 0.0], [2.0, 0.0], [1.0, 1.0]]"))
            .find("mem/case.toml: fluid[2] (polygon) overlaps fluid[1] (rectangle): particles would be doubled") !=
        std::string::npos);
  CHECK(overlap(poly(triangle) + poly("[[1.9, 0.0], [2.0, 1.0], [1.0, 1.0]]"))
            .find("fluid[2] (polygon) overlaps fluid[1] (polygon)") != std::string::npos);
  CHECK(overlap(rect("[0.0, 1.0]", "[0.0, 1.0]") + disc("[1.45, 0.5]", "0.5"))
            .find("fluid[2] (circle) overlaps fluid[1] (rectangle)") != std::string::npos);
  CHECK(overlap(disc("[1.0, 1.0]", "0.5") + disc("[1.95, 1.0]", "0.5"))
            .find("fluid[2] (circle) overlaps fluid[1] (circle)") != std::string::npos);
  CHECK(overlap(disc("[1.0, 1.0]", "0.8") + poly("[[0.9, 0.9], [1.1, 0.9], [1.0, 1.1]]"))  // a polygon inside a disc
            .find("fluid[2] (polygon) overlaps fluid[1] (circle)") != std::string::npos);
  CHECK(overlap(poly("[[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [1.0, 2.0], [1.0, 1.0], [0.0, 1.0]]") +
                disc("[0.55, 1.45]", "0.5"))
            .find("fluid[2] (circle) overlaps fluid[1] (polygon)") != std::string::npos);
}

TEST_CASE("a radial dam break from a circle region stays radially symmetric") {
  // A 1 m deep column of radius 0.5 m (Δ = 0.025 m, 1264 particles on the square lattice, centred on a lattice
  // corner at (2, 1) so the lattice has the column's 8-fold symmetry) collapses for 0.15 s over a dry flat bed.
  // Mirror-image particles differ by round-off only (the sums are not evaluated in a mirrored order); what breaks
  // the radial symmetry is the square lattice and the circle's staircase edge: at t = 0 the summed depth of the
  // edge ring spreads 0.35 m at equal radius (edge particles see different numbers of neighbours). Once the edge
  // has become a front that must have smoothed out: in rings of width Δ deeper than 0.05 m the spread (max − min)
  // of depth at equal radius is below 5 % of the column depth (measured 0.031 m), while the radial profile falls
  // from 0.9 m to the front, more than 20 times the spread (measured 27 times); the centre of mass stays put.
  const auto cfg = systems::load_case_text(
      case_text("[[fluid]]\ncentre = [2.0, 1.0]\nradius = 0.5\nspacing = 0.025\ndepth = 1.0\n", "end = 0.15\n"),
      "mem/case.toml");
  const auto reg = registry();
  systems::simulation sim(cfg, engine::backend_kind::openmp, test::test_threads(), reg);
  sim.initialise();
  // The largest spread (max − min) of depth among particles in one ring of width Δ around the centre (rings
  // deeper than 0.05 m), the range of the radial profile, the outermost radius and the centre of mass.
  struct ring_stats {
    double spread = 0, top = 0, bottom = 1e9, rmax = 0, cx = 0, cy = 0;
  };
  auto measure = [&] {
    auto& f = sim.world().set("fluid");
    auto x = f.get<components::position_x>(), y = f.get<components::position_y>();
    auto d = f.get<components::depth>(), m = f.get<components::mass>();
    std::map<long, std::pair<double, double>> ring;  // ring index -> (min, max) depth
    ring_stats s;
    double mt = 0;
    for (std::size_t k = 0; k < f.size(); ++k) {
      const double r = std::hypot(x[k] - 2.0, y[k] - 1.0);
      s.rmax = std::max(s.rmax, r);
      auto it = ring.try_emplace(std::lround(std::floor(r / 0.025)), double(d[k]), double(d[k])).first;
      it->second.first = std::min(it->second.first, double(d[k]));
      it->second.second = std::max(it->second.second, double(d[k]));
      s.cx += m[k] * x[k];
      s.cy += m[k] * y[k];
      mt += m[k];
    }
    s.cx /= mt;
    s.cy /= mt;
    for (const auto& [b, mm] : ring) {
      if (mm.first < 0.05) continue;
      s.spread = std::max(s.spread, mm.second - mm.first);
      s.top = std::max(s.top, mm.second);
      s.bottom = std::min(s.bottom, mm.first);
    }
    return s;
  };
  const auto start = measure();
  sim.advance_to(0.15);
  const auto end = measure();
  MESSAGE("depth spread at equal radius: " << start.spread << " m at t = 0, " << end.spread << " m at 0.15 s; profile "
                                           << end.bottom << " to " << end.top << " m; front at r = " << end.rmax);
  CHECK(end.rmax > 0.7);  // the column has spread
  CHECK(end.spread < 0.05);
  CHECK(end.top - end.bottom > 20 * end.spread);
  const double mx = end.cx, my = end.cy;
  CHECK(std::abs(mx - 2.0) < 1e-9);
  CHECK(std::abs(my - 1.0) < 1e-9);
}
