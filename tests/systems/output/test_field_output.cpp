// Proves that the field output computes surface_elevation (b + d) at each output as a derived column (the
// fluid set has no such column between outputs), written in the particle CSV like a store column, and that
// the fluid set stores the correction matrix only where an output writes it (output.columns empty, i.e.
// every column, or naming it), the gradients then filling it with the inverse of M.
#include <doctest/doctest.h>
#include <unistd.h>

#include <charconv>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "components/shallow_water.hpp"
#include "systems/output/field_output.hpp"
#include "systems/solver/simulation.hpp"
#include "test_files.hpp"
#include "test_support.hpp"

using namespace swsph;
namespace fs = std::filesystem;

namespace {
const std::string dbdb = std::string(SWSPH_SOURCE_DIR) + "/cases/dbdb/case.toml";
const std::string hump = std::string(SWSPH_SOURCE_DIR) + "/cases/lake_at_rest_hump/case.toml";  // b varies

/// A CSV read as its header and rows of numbers.
struct csv_table {
  std::vector<std::string> header;
  std::vector<std::vector<real>> rows;
  std::size_t column(const std::string& name) const {
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return k;
    FAIL("no column " << name);
    return 0;
  }
};

csv_table read_csv(const fs::path& path) {
  const auto cells = test::read_csv_cells(path.string());
  REQUIRE_FALSE(cells.empty());
  csv_table t;
  t.header = cells[0];
  for (std::size_t k = 1; k < cells.size(); ++k) {
    std::vector<real> row;
    for (const auto& cell : cells[k]) {
      real v = 0;
      std::from_chars(cell.data(), cell.data() + cell.size(), v);
      row.push_back(v);
    }
    t.rows.push_back(row);
  }
  return t;
}
}  // namespace

TEST_CASE("surface_elevation is b + d, computed at the output, with no column kept between outputs") {
  engine::system_registry reg;
  systems::register_solver_systems(reg);
  const auto cfg = systems::load_case(hump, {"output.vtu=false"});
  for (auto b : test::all_backends()) {
    CAPTURE(engine::backend_name(b));
    systems::simulation sim(cfg, b, test::test_threads(), reg);
    sim.initialise();
    const auto& f = sim.world().set("fluid");
    CHECK_FALSE(f.has("surface_elevation"));
    const fs::path dir = fs::temp_directory_path() / ("swsph_test_field_output_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    {
      systems::field_output out(cfg, dir.string(), sim, true);
      out.write(sim, 0.0, false);
    }
    CHECK_FALSE(f.has("surface_elevation"));
    const auto t = read_csv(dir / "particles_0000.csv");
    fs::remove_all(dir);
    REQUIRE(t.rows.size() == f.size());
    const std::size_t eta = t.column("surface_elevation"), bed = t.column("bed_elevation"), d = t.column("depth");
    std::size_t wrong = 0, on_hump = 0;
    for (const auto& row : t.rows) {
      wrong += row[eta] != row[bed] + row[d];
      on_hump += row[bed] > real(0.01);
    }
    CHECK(wrong == 0);
    CHECK(on_hump > 10);  // the sum is tested where b is not zero
  }
}

TEST_CASE("the correction matrix is stored only where an output writes it") {
  engine::system_registry reg;
  systems::register_solver_systems(reg);
  for (const auto& [columns, stored] : {std::pair{std::string("output.vtu=false"), false},
                                        std::pair{std::string("output.columns=[]"), true},
                                        std::pair{std::string("output.columns=[\"depth\", \"correction_matrix\"]"), true}}) {
    CAPTURE(columns);
    const auto cfg = systems::load_case(dbdb, {columns});
    CHECK(systems::stores_correction_matrix(cfg.output) == stored);
    systems::simulation sim(cfg, engine::backend_kind::serial, 1, reg);
    sim.initialise();
    auto& f = sim.world().set("fluid");
    REQUIRE(f.has(components::correction_matrix::label) == stored);
    if (!stored) continue;
    // Filled by the gradients (the initialisation pass ran them): L = M⁻¹ of a near-lattice is near the
    // identity inside the water, never left at zero.
    const auto L = f.get<components::correction_matrix>();
    std::size_t zero = 0;
    for (std::size_t i = 0; i < f.size(); ++i) zero += L[i].isZero(0);
    CHECK(zero == 0);
  }
}
