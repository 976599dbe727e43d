// Proves the particle CSV: a header naming every column, one row per particle, numbers that read back as
// exactly the stored values (scalars, matrices, derived columns), and bad columns refused without a file.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "components/particle.hpp"
#include "components/shallow_water.hpp"
#include "engine/error.hpp"
#include "systems/output/particle_csv.hpp"
#include "test_files.hpp"
#include "test_support.hpp"

using namespace swsph;
using namespace swsph::components;
using swsph::test::scratch_dir;

namespace {

/// Five fluid particles with positions, depth, a float plug-in column, a byte column and a matrix, with
/// values that need every digit; the particle of row 1 erased so ids differ from rows.
engine::particle_store make_store() {
  engine::particle_store s("fluid");
  s.add<position_x>();
  s.add<position_y>();
  s.add<depth>();
  s.add_column<float>("pollutant");
  s.add_column<std::uint8_t>("region");
  s.add<correction_matrix>();
  s.append(6);
  std::vector<std::uint8_t> keep(6, 1);
  keep[1] = 0;
  s.erase(keep);
  auto x = s.get<position_x>(), y = s.get<position_y>(), d = s.get<depth>();
  auto p = s.column_data<float>("pollutant");
  auto r = s.column_data<std::uint8_t>("region");
  auto L = s.get<correction_matrix>();
  for (std::size_t i = 0; i < s.size(); ++i) {
    const real k = static_cast<real>(i);
    x[i] = real(1) / 3 + k;
    y[i] = real(-2) / 7 * k;
    d[i] = real(0.1) + real(1e-17) * k + real(1) / 11;
    p[i] = 1.0f / 3.0f + static_cast<float>(i);
    r[i] = static_cast<std::uint8_t>(200 + i);
    L[i] << real(1) / 3 + k, real(2) + k, real(3) + k, real(4) / 9 + k;
  }
  return s;
}

}  // namespace

TEST_CASE("write_particles_csv: header and exact values of the named columns") {
  // x, y first, then the columns asked for, matrices as four columns; every number reads back exactly.
  const scratch_dir dir("csv");
  const auto s = make_store();
  std::vector<real> area{real(0.5), real(1) / 3, real(2), real(1e-9), real(7)};
  const std::vector<systems::derived_column> derived{{"area", area}};
  const auto file = dir / "particles_0001.csv";
  systems::write_particles_csv(file.string(), s,
                               {"particle_id", "depth", "area", "pollutant", "region", "correction_matrix"},
                               derived);
  CHECK_FALSE(std::filesystem::exists(file.string() + ".tmp"));
  const auto rows = test::read_csv_cells(file.string());
  REQUIRE(rows.size() == 1 + s.size());
  CHECK(rows[0] == std::vector<std::string>{"x", "y", "particle_id", "depth", "area", "pollutant", "region",
                                            "correction_matrix_xx", "correction_matrix_xy",
                                            "correction_matrix_yx", "correction_matrix_yy"});
  auto& st = const_cast<engine::particle_store&>(s);
  const auto x = st.get<position_x>(), y = st.get<position_y>(), d = st.get<depth>();
  const auto p = st.column_data<float>("pollutant");
  const auto L = st.get<correction_matrix>();
  const auto id = st.ids();
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto& c = rows[1 + i];
    REQUIRE(c.size() == rows[0].size());
    CHECK(static_cast<real>(std::strtod(c[0].c_str(), nullptr)) == x[i]);
    CHECK(static_cast<real>(std::strtod(c[1].c_str(), nullptr)) == y[i]);
    CHECK(std::stoull(c[2]) == id[i]);
    CHECK(static_cast<real>(std::strtod(c[3].c_str(), nullptr)) == d[i]);
    CHECK(static_cast<real>(std::strtod(c[4].c_str(), nullptr)) == area[i]);
    CHECK(std::strtof(c[5].c_str(), nullptr) == p[i]);
    CHECK(c[6] == std::to_string(200 + i));
    CHECK(static_cast<real>(std::strtod(c[7].c_str(), nullptr)) == L[i](0, 0));
    CHECK(static_cast<real>(std::strtod(c[8].c_str(), nullptr)) == L[i](0, 1));
    CHECK(static_cast<real>(std::strtod(c[9].c_str(), nullptr)) == L[i](1, 0));
    CHECK(static_cast<real>(std::strtod(c[10].c_str(), nullptr)) == L[i](1, 1));
  }
  CHECK(rows[2][2] == "2");  // the particle of row 1 was erased
}

TEST_CASE("write_particles_csv: an empty list writes every column, then the derived ones") {
  // Every writable store column appears in the header once, the derived column last.
  const scratch_dir dir("all");
  const auto s = make_store();
  std::vector<real> area(s.size(), real(1));
  const std::vector<systems::derived_column> derived{{"area", area}};
  systems::write_particles_csv((dir / "all.csv").string(), s, {}, derived);
  const auto header = test::read_csv_cells((dir / "all.csv").string()).at(0);
  for (const auto& c :
       {"position_x", "position_y", "particle_id", "depth", "pollutant", "region", "correction_matrix_yy"})
    CHECK_MESSAGE(std::count(header.begin(), header.end(), c) == 1, c);
  CHECK(header.back() == "area");
}

TEST_CASE("write_particles_csv: unknown columns and wrong derived lengths are refused, leaving no file") {
  // The message names the column and lists the columns there are.
  const scratch_dir dir("bad");
  const auto s = make_store();
  const auto file = (dir / "bad.csv").string();
  const auto msg = swsph::test::message_of<engine::input_error>([&] {
    systems::write_particles_csv(file, s, {"depth", "no_such"});
  });
  CHECK(msg.find("no column 'no_such'") != std::string::npos);
  CHECK(msg.find("pollutant") != std::string::npos);
  std::vector<real> short_area(2, real(1));
  const std::vector<systems::derived_column> derived{{"area", short_area}};
  CHECK_THROWS_AS(systems::write_particles_csv(file, s, {"area"}, derived), std::invalid_argument);
  CHECK_FALSE(std::filesystem::exists(file));
  CHECK_FALSE(std::filesystem::exists(file + ".tmp"));
}
