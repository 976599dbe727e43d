// Proves the nodata closure: water in a bowl of nodata (a disc of valid bed cells with a nodata island in it)
// sloshes for 1000 steps and nothing escapes: no wall crossing, no lost particle, the mass exact to round-off,
// and no particle ever over a nodata cell.
#include <doctest/doctest.h>

#include <cmath>

#include "components/particle.hpp"
#include "systems/solver/simulation.hpp"
#include "raster_files.hpp"
#include "test_support.hpp"

using namespace swsph;

TEST_CASE("water in a bowl of nodata stays inside the valid area for 1000 steps") {
  const auto dir = test::scratch_dir("nodata_closure");
  // A disc of radius 14 m of valid 1 m cells around (15, 15), a nodata island of radius 2 m at (20, 15), a bed
  // tilted towards the island so the water runs at it and at the rim.
  test::write_raster(dir / "bowl.tif", 30, 30, 0, 0, 1.0, [](double x, double y) {
    const double r = std::hypot(x - 15, y - 15), ri = std::hypot(x - 20, y - 15);
    return r < 14 && ri > 2 ? 0.02 * (25 - x) : test::nodata;
  });
  const std::string text = R"(
[case]
name = "bowl"
dimension = 2
[domain]
x = [0.0, 30.0]
y = [0.0, 30.0]
[time]
end = 1000.0
[[fluid]]
centre = [10.0, 15.0]
radius = 4.0
spacing = 0.5
depth = 1.0
[bed]
profile = "raster"
file = "bowl.tif"
manning = 0.01
)";
  engine::system_registry reg;
  systems::register_solver_systems(reg);
  auto c = systems::load_case_text(text, (dir / "case.toml").string());
  std::size_t closure = 0;
  for (const auto& w : c.walls) closure += w.table == systems::closure_wall;
  CHECK(closure > 20);
  REQUIRE(c.wall_outlines.size() == 2);  // the rim and the island
  const auto grid = c.bed->grid;
  systems::simulation sim(c, engine::backend_kind::serial, 1, reg);
  sim.initialise();
  const double m0 = sim.total_mass();
  const auto n0 = sim.fluid_count();
  auto& f = sim.world().set("fluid");
  std::size_t over_nodata = 0;
  double xmax = 0;
  for (int s = 0; s < 1000; ++s) {
    sim.step(1000.0);
    auto x = f.get<components::position_x>(), y = f.get<components::position_y>();
    for (std::size_t i = 0; i < f.size(); ++i) {
      over_nodata += !grid->cell_value(x[i], y[i]).has_value();
      xmax = std::max(xmax, static_cast<double>(x[i]));
    }
  }
  MESSAGE("after 1000 steps, t = " << sim.world().clock().time << " s, " << sim.fluid_count() << " particles, "
                                   << sim.counter_total("wall_reflections") << " wall reflections, x max " << xmax);
  CHECK(sim.world().clock().time > 5.0);  // long enough for the water to reach the rim and the island
  CHECK(xmax > 17.0);
  CHECK(sim.fluid_count() == n0);
  CHECK(sim.lost().particles == 0);
  CHECK(sim.counter_total("wall_crossings") == 0);
  CHECK(over_nodata == 0);
  CHECK(std::abs(sim.total_mass() - m0) <= 1e-12 * m0);
  std::filesystem::remove_all(dir);
}
