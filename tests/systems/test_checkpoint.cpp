// Proves that a run interrupted by a checkpoint and restarted from it gives bit-identical particles (every
// column, by id) to an uninterrupted run with the same stops, on a 2-D case with walls and splitting, under
// every backend; and that a corrupt or foreign file is a clear error. (Several simulations run in one process
// here, so an uninitialised read — which a fresh heap hides — shows up as a difference; it found one.)
#include <doctest/doctest.h>

#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>

#include "components/particle.hpp"
#include "components/shallow_water.hpp"
#include "engine/error.hpp"
#include "systems/solver/simulation.hpp"
#include "test_support.hpp"

using namespace swsph;

namespace {
const std::string dbdb = std::string(SWSPH_SOURCE_DIR) + "/cases/dbdb/case.toml";

// Every column of every row, as raw bytes keyed by id.
std::map<engine::particle_id_t, std::string> snapshot(systems::simulation& sim) {
  auto& f = sim.world().set("fluid");
  std::map<engine::particle_id_t, std::string> out;
  const auto names = f.column_names();
  auto ids = f.ids();
  for (std::size_t i = 0; i < f.size(); ++i) {
    std::string bytes;
    for (const auto& n : names) {
      if (n == "correction_matrix" || n == "bed_curvature") {
        const auto m = f.column_data<components::matrix2>(n)[i];
        bytes.append(reinterpret_cast<const char*>(m.data()), sizeof(real) * 4);
      } else if (n == "particle_id") {
        continue;
      } else {
        const real v = f.column_data<real>(n)[i];
        bytes.append(reinterpret_cast<const char*>(&v), sizeof v);
      }
    }
    out[ids[i]] = bytes;
  }
  return out;
}
}  // namespace

TEST_CASE("restart from a checkpoint is bit-identical") {
  engine::system_registry reg;
  systems::register_solver_systems(reg);
  const auto cfg = systems::load_case(dbdb, {"time.end=0.12"});
  for (auto b : test::all_backends()) {
    CAPTURE(engine::backend_name(b));
    const int t = test::test_threads();
    systems::simulation a(cfg, b, t, reg);
    a.initialise();
    a.advance_to(0.06);
    a.advance_to(0.12);
    const auto ref = snapshot(a);
    REQUIRE(ref.size() > 4374);  // splits happened

    const std::string path = "test_checkpoint_" + std::string(engine::backend_name(b)) + ".bin";
    {
      systems::simulation first(cfg, b, t, reg);
      first.initialise();
      first.advance_to(0.06);
      first.save_checkpoint(path, 42.5);
    }
    const auto cfg2 = systems::simulation::checkpoint_case(path);
    CHECK(cfg2.name == "dbdb");
    CHECK(cfg2.t_end == doctest::Approx(0.12));
    systems::simulation second(cfg2, b, t, reg);
    CHECK(second.restore(path) == 42.5);
    CHECK(second.world().clock().time == doctest::Approx(0.06));
    second.advance_to(0.12);
    const auto got = snapshot(second);
    CHECK(got.size() == ref.size());
    std::size_t differ = 0;
    for (const auto& [id, bytes] : ref) {
      auto it = got.find(id);
      if (it == got.end() || it->second != bytes) ++differ;
    }
    CAPTURE(differ);
    CHECK(got == ref);
    std::remove(path.c_str());
  }
}

TEST_CASE("a file that is not a checkpoint is a clear error") {
  const std::string path = "test_checkpoint_bad.bin";
  {
    std::ofstream f(path);
    f << "not a checkpoint";
  }
  CHECK_THROWS_WITH_AS(systems::simulation::checkpoint_case(path), doctest::Contains("is not a swsph checkpoint"),
                       engine::input_error);
  CHECK_THROWS_WITH_AS(systems::simulation::checkpoint_case("no_such_file.bin"), doctest::Contains("does not exist"),
                       engine::input_error);
  std::remove(path.c_str());
}

// A stop request (SIGINT/SIGTERM flag) raised during set-up ends initialise() and restore() at their next
// stage with interrupted_error, instead of running on.
TEST_CASE("a stop request during set-up or restore is an interrupted_error") {
  engine::system_registry reg;
  systems::register_solver_systems(reg);
  const auto cfg = systems::load_case(dbdb, {"time.end=0.12"});
  volatile std::sig_atomic_t flag = 0;
  const std::string path = "test_checkpoint_interrupt.bin";
  {
    systems::simulation a(cfg, engine::backend_kind::serial, 1, reg);
    a.set_interrupt(&flag);
    a.initialise();  // not raised: runs
    a.save_checkpoint(path, 0);
  }
  flag = 15;
  systems::simulation b(cfg, engine::backend_kind::serial, 1, reg);
  b.set_interrupt(&flag);
  CHECK_THROWS_WITH_AS(b.initialise(), doctest::Contains("interrupted during set-up (fluid particles)"),
                       engine::interrupted_error);
  systems::simulation c(cfg, engine::backend_kind::serial, 1, reg);
  c.set_interrupt(&flag);
  CHECK_THROWS_AS(c.restore(path), engine::interrupted_error);
  std::remove(path.c_str());
}
