// Proves that the memory estimate made from a case alone is close to what the simulation holds after its
// set-up (within a factor of two, on a case with walls, bed particles and splitting), that it counts the
// particles the generators make, and that check_memory refuses an oversized case naming the key at fault.
#include <doctest/doctest.h>

#include "engine/error.hpp"
#include "systems/solver/memory_estimate.hpp"
#include "systems/solver/simulation.hpp"
#include "test_support.hpp"

using namespace swsph;

namespace {
const std::string dbdb = std::string(SWSPH_SOURCE_DIR) + "/cases/dbdb/case.toml";
const std::string channel = std::string(SWSPH_SOURCE_DIR) + "/cases/channel_uniform/case.toml";
}  // namespace

TEST_CASE("the estimate is close to the memory a simulation holds after set-up") {
  engine::system_registry reg;
  systems::register_solver_systems(reg);
  for (const auto& [path, overrides] : {std::pair{dbdb, std::vector<std::string>{"bed.particles=true"}},
                                         std::pair{channel, std::vector<std::string>{}}}) {
    CAPTURE(path);
    const auto cfg = systems::load_case(path, overrides);
    const auto e = systems::estimate_memory(cfg);
    systems::simulation sim(cfg, engine::backend_kind::serial, 1, reg);
    sim.initialise();
    const double held = static_cast<double>(sim.memory_bytes());
    MESSAGE("estimated " << systems::format_bytes(e.total()) << ", held " << systems::format_bytes(held));
    CHECK(e.total() > 0.5 * held);
    CHECK(e.total() < 2.0 * held);
    double fluid = 0;
    for (const auto& p : e.parts)
      if (p.what.rfind("fluid particles", 0) == 0) fluid += p.count;
    // Every generated fluid particle is counted (dry ones are removed after generation).
    CHECK(fluid >= static_cast<double>(sim.fluid_count()));
    CHECK(fluid <= 1.01 * static_cast<double>(sim.fluid_count()));
  }
}

TEST_CASE("an oversized case is refused naming its key") {
  auto cfg = systems::load_case(dbdb, {"output.raster_cell=1e-6"});
  CHECK_THROWS_WITH_AS(systems::check_memory(cfg, 64e9, "physical memory"),
                       doctest::Contains("key 'output.raster_cell': the case needs about"), engine::input_error);
  cfg = systems::load_case(dbdb);
  CHECK_THROWS_WITH_AS(systems::check_memory(cfg, 1e6, "--max-memory"),
                       doctest::Contains("dbdb/case.toml: key 'fluid[0].spacing'"), engine::input_error);
  CHECK_NOTHROW(systems::check_memory(cfg, 64e9, "physical memory"));
  CHECK(systems::parse_memory_size("8G", "--max-memory") == 8.0 * 1024 * 1024 * 1024);
  CHECK(systems::parse_memory_size("2e9", "--max-memory") == 2e9);
  CHECK_THROWS_WITH_AS(systems::parse_memory_size("lots", "--max-memory"), doctest::Contains("--max-memory: expected"),
                       engine::input_error);
  CHECK_THROWS_AS(systems::parse_memory_size("-1G", "--max-memory"), engine::input_error);
}
