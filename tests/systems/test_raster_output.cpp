// Proves the raster is exact for uniform flow, NODATA when dry, keeps maxima, writes ESRI north-to-south.
#include <doctest/doctest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/error.hpp"
#include "engine/parallel.hpp"
#include "systems/output/raster_output.hpp"
#include "systems/setup/initial_particles.hpp"
#include "test_support.hpp"

using namespace swsph;
using systems::raster_field;

namespace {

constexpr double spacing = 0.05;  // particle lattice Δ
constexpr double rho_w = 1000;    // water density

/// Particles of a lattice over [x_min, x_max] × [y_min, y_max] (lattice_count rule, cell centres) carrying a
/// uniform flow; mass is fixed at the first depth, so V = m/ρ changes when the depth does.
struct patch {
  std::vector<real> x, y, h, m, rho, d, u, v;
  patch(double x_min, double x_max, double y_min, double y_max, double h_over_dx) {
    const std::size_t nx = systems::lattice_count(x_max - x_min, spacing);
    const std::size_t ny = systems::lattice_count(y_max - y_min, spacing);
    const double dx = (x_max - x_min) / static_cast<double>(nx),
                 dy = (y_max - y_min) / static_cast<double>(ny);
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        x.push_back(static_cast<real>(x_min + (static_cast<double>(i) + 0.5) * dx));
        y.push_back(static_cast<real>(y_min + (static_cast<double>(j) + 0.5) * dy));
        h.push_back(static_cast<real>(h_over_dx * 0.5 * (dx + dy)));
        m.push_back(static_cast<real>(rho_w * 1.5 * dx * dy));
      }
    set_flow(1.5, 0.3, 0.4);
  }
  void set_flow(double depth, double uu, double vv) {
    const std::size_t n = x.size();
    d.assign(n, static_cast<real>(depth));
    rho.assign(n, static_cast<real>(rho_w * depth));
    u.assign(n, static_cast<real>(uu));
    v.assign(n, static_cast<real>(vv));
  }
  void sample_into(systems::raster_accumulator& acc, engine::parallel& par) const {
    acc.sample(par, x, y, h, m, rho, d, u, v);
  }
};

/// Node (i, j) coordinates.
double node_x(const systems::raster_grid& g, std::size_t i) { return g.x0 + static_cast<double>(i) * g.cell; }
double node_y(const systems::raster_grid& g, std::size_t j) { return g.y0 + static_cast<double>(j) * g.cell; }

/// A parsed ESRI ASCII grid.
struct asc_file {
  std::vector<std::pair<std::string, double>> header;
  std::vector<std::vector<double>> rows;  // as in the file: north first
  explicit asc_file(const std::string& path) {
    std::ifstream f(path);
    REQUIRE(f);
    for (int k = 0; k < 6; ++k) {
      std::string key;
      double value = 0;
      f >> key >> value;
      header.emplace_back(key, value);
    }
    std::string line;
    std::getline(f, line);  // end of the header
    while (std::getline(f, line)) {
      std::istringstream s(line);
      std::vector<double> row;
      for (double val; s >> val;) row.push_back(val);
      rows.push_back(row);
    }
  }
};

/// A fresh scratch directory for this process, removed at the end of the test case.
struct scratch_dir {
  std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("swsph_test_raster_" + std::to_string(::getpid()) + "_t" + std::to_string(test::test_threads()));
  scratch_dir() {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~scratch_dir() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
};

/// Raster over [0, 4]², cells ≈ 0.1 m.
systems::raster_grid square_raster() { return systems::raster_for_domain(0, 4, 0, 4, 0.1); }

/// Whether node (i, j) lies at least `margin` inside [x_min, x_max] × [y_min, y_max].
bool inside(const systems::raster_grid& g, std::size_t i, std::size_t j, double x_min, double x_max,
            double y_min, double y_max, double margin) {
  const double px = node_x(g, i), py = node_y(g, j);
  return px > x_min + margin && px < x_max - margin && py > y_min + margin && py < y_max - margin;
}

/// Whether node (i, j) is farther than `margin` from [x_min, x_max] × [y_min, y_max].
bool outside(const systems::raster_grid& g, std::size_t i, std::size_t j, double x_min, double x_max,
             double y_min, double y_max, double margin) {
  const double px = node_x(g, i), py = node_y(g, j);
  return px < x_min - margin || px > x_max + margin || py < y_min - margin || py > y_max + margin;
}

}  // namespace

TEST_CASE("raster_for_domain: lattice rule, square cells, centred") {
  const auto g = square_raster();
  CHECK(g.nx == 41);
  CHECK(g.ny == 41);
  CHECK(g.cell == doctest::Approx(4.0 / 41).epsilon(1e-14));
  CHECK(g.x0 == doctest::Approx(0.5 * g.cell).epsilon(1e-12));
  CHECK(g.y0 == doctest::Approx(0.5 * g.cell).epsilon(1e-12));

  // Non-square domain: one cell side, the x axis exact, y overhanging by ≤ cell/2 at each end.
  const auto r = systems::raster_for_domain(-1, 3, 0, 1.03, 0.1);
  CHECK(r.nx == systems::lattice_count(4, 0.1));
  CHECK(r.ny == systems::lattice_count(1.03, 0.1));
  CHECK(r.cell <= 0.1);
  CHECK(r.cell == doctest::Approx(4.0 / static_cast<double>(r.nx)).epsilon(1e-14));
  CHECK(r.x0 - 0.5 * r.cell == doctest::Approx(-1.0).epsilon(1e-12));
  const double south = r.y0 - 0.5 * r.cell, north = r.y0 + (static_cast<double>(r.ny) - 0.5) * r.cell;
  CHECK(south <= 0.0);
  CHECK(north >= 1.03);
  CHECK(-south <= 0.05 + 1e-12);
  CHECK(north - 1.03 <= 0.05 + 1e-12);
  CHECK(-south == doctest::Approx(north - 1.03).epsilon(1e-9));

  // 1-D: a single row on the line.
  const auto line = systems::raster_for_domain(0, 2, 0, 0, 0.1);
  CHECK(line.ny == 1);
  CHECK(line.y0 == 0.0);
  CHECK(line.nx == 21);

  CHECK_THROWS_AS(systems::raster_for_domain(0, 1, 0, 1, 0), engine::input_error);
  CHECK_THROWS_AS(systems::raster_for_domain(1, 0, 0, 1, 0.1), engine::input_error);
  CHECK_THROWS_AS(systems::raster_for_domain(0, 1, 0, NAN, 0.1), engine::input_error);
}

TEST_CASE("raster_accumulator: uniform flow is exact inside, NODATA far away, under every kernel") {
  const auto g = square_raster();
  const int threads = test::test_threads();
  for (const auto kind : systems::all_kernel_kinds) {
    CAPTURE(systems::kernel_name(kind));
    const real kappa = systems::kernel_support(kind);
    // Lucy's bell has κ = 1: twice the smoothing length for a comparable neighbour count (kernels.hpp).
    const double h_over_dx = kind == systems::kernel_kind::bell ? 2.4 : 1.2;
    const patch p(1, 3, 1, 3, h_over_dx);
    const double reach = kappa * h_over_dx * spacing;
    auto par = engine::make_parallel(engine::backend_kind::serial, threads);
    systems::raster_accumulator acc(g, kind, kappa);
    p.sample_into(acc, *par);
    std::size_t wet = 0, dry = 0;
    for (std::size_t j = 0; j < g.ny; ++j)
      for (std::size_t i = 0; i < g.nx; ++i) {
        if (inside(g, i, j, 1, 3, 1, 3, reach)) {
          CHECK(acc.at(raster_field::depth, i, j) == doctest::Approx(1.5).epsilon(1e-6));
          CHECK(acc.at(raster_field::speed, i, j) == doctest::Approx(0.5).epsilon(1e-6));
          ++wet;
        }
        if (outside(g, i, j, 1, 3, 1, 3, reach)) {
          CHECK(std::isnan(acc.at(raster_field::depth, i, j)));
          CHECK(std::isnan(acc.at(raster_field::speed, i, j)));
          ++dry;
        }
      }
    CHECK(wet > 200);
    CHECK(dry > 800);
  }
}

TEST_CASE("raster_accumulator: maxima, ASC files north to south, identical under every backend") {
  const scratch_dir dir;
  const auto g = square_raster();
  const int threads = test::test_threads();
  // Water only in the north half, over the full width.
  patch p(0, 4, 2, 4, 1.2);
  const double reach = 2 * 1.2 * spacing;
  std::vector<double> reference_max;
  for (const auto b : test::all_backends()) {
    CAPTURE(engine::backend_name(b));
    auto par = engine::make_parallel(b, threads);
    systems::raster_accumulator acc(g, systems::kernel_kind::cubic_spline, 2);
    p.set_flow(1.5, 0.3, 0.4);
    p.sample_into(acc, *par);
    p.set_flow(2.0, 0.3, 0.4);
    p.sample_into(acc, *par);
    for (std::size_t j = 0; j < g.ny; ++j)
      for (std::size_t i = 0; i < g.nx; ++i)
        if (inside(g, i, j, 0, 4, 2, 4, reach)) {
          CHECK(acc.at(raster_field::depth, i, j) == doctest::Approx(2.0).epsilon(1e-6));
          CHECK(acc.at(raster_field::max_depth, i, j) == doctest::Approx(2.0).epsilon(1e-6));
        }
    p.set_flow(1.0, 0.3, 0.4);
    p.sample_into(acc, *par);
    CHECK(acc.samples() == 3);
    std::size_t checked = 0;
    for (std::size_t j = 0; j < g.ny; ++j)
      for (std::size_t i = 0; i < g.nx; ++i) {
        if (inside(g, i, j, 0, 4, 2, 4, reach)) {
          CHECK(acc.at(raster_field::depth, i, j) == doctest::Approx(1.0).epsilon(1e-6));
          CHECK(acc.at(raster_field::max_depth, i, j) == doctest::Approx(2.0).epsilon(1e-6));
          CHECK(acc.at(raster_field::max_speed, i, j) == doctest::Approx(0.5).epsilon(1e-6));
          ++checked;
        }
        if (outside(g, i, j, 0, 4, 2, 4, reach)) CHECK(std::isnan(acc.at(raster_field::max_depth, i, j)));
      }
    CHECK(checked > 500);

    // Bit-identical grids under every backend and thread count (each node is summed in cell order).
    const auto mx = acc.values(raster_field::max_depth);
    if (reference_max.empty()) {
      reference_max.assign(mx.begin(), mx.end());
    } else {
      for (std::size_t k = 0; k < mx.size(); ++k)
        CHECK((mx[k] == reference_max[k] || (std::isnan(mx[k]) && std::isnan(reference_max[k]))));
    }

    for (const auto which :
         {raster_field::depth, raster_field::max_depth, raster_field::speed, raster_field::max_speed}) {
      const std::string path =
          (dir.path / ("grid_" + std::to_string(static_cast<int>(which)) + ".asc")).string();
      acc.write_asc(path, which);
      CHECK_FALSE(std::filesystem::exists(path + ".tmp"));
      const asc_file f(path);
      REQUIRE(f.header.size() == 6);
      CHECK(f.header[0].first == "ncols");
      CHECK(f.header[0].second == 41);
      CHECK(f.header[1].first == "nrows");
      CHECK(f.header[1].second == 41);
      CHECK(f.header[2].first == "xllcorner");
      CHECK(std::abs(f.header[2].second) < 1e-12);
      CHECK(f.header[3].first == "yllcorner");
      CHECK(std::abs(f.header[3].second) < 1e-12);
      CHECK(f.header[4].first == "cellsize");
      CHECK(f.header[4].second == doctest::Approx(4.0 / 41).epsilon(1e-14));
      CHECK(f.header[5].first == "NODATA_value");
      CHECK(f.header[5].second == -9999);
      REQUIRE(f.rows.size() == g.ny);
      // First data row = north (wet), last = south (dry).
      for (double val : f.rows.front()) CHECK(val > 0);
      for (double val : f.rows.back()) CHECK(val == -9999);
      const auto vals = acc.values(which);
      for (std::size_t r = 0; r < g.ny; ++r) {
        REQUIRE(f.rows[r].size() == g.nx);
        const std::size_t j = g.ny - 1 - r;
        for (std::size_t i = 0; i < g.nx; ++i) {
          const double want = vals[j * g.nx + i];
          if (std::isnan(want))
            CHECK(f.rows[r][i] == -9999);
          else
            CHECK(f.rows[r][i] == doctest::Approx(want).epsilon(1e-9));
        }
      }
    }
  }
}

TEST_CASE("raster_accumulator: no particles means all dry; mismatched spans are rejected") {
  auto par = engine::make_parallel(engine::backend_kind::serial, 1);
  systems::raster_accumulator acc(systems::raster_for_domain(0, 1, 0, 1, 0.25),
                                  systems::kernel_kind::cubic_spline, 2);
  const std::vector<real> none;
  acc.sample(*par, none, none, none, none, none, none, none, none);
  for (double v : acc.values(raster_field::depth)) CHECK(std::isnan(v));
  const std::vector<real> one{real(0.5)}, two{real(0.5), real(0.6)};
  CHECK_THROWS_AS(acc.sample(*par, one, one, one, one, one, one, one, two), std::invalid_argument);
  CHECK_THROWS_AS(systems::raster_accumulator({0, 0, 1, 0, 3}, systems::kernel_kind::cubic_spline, 2),
                  engine::input_error);
}

TEST_CASE("raster_accumulator: a restart takes over the maxima written before") {
  // Maxima of two samples written, read back by a fresh accumulator, and a third sample (shallower) leaves
  // the files as a single accumulator that saw all three writes them; another raster's files are refused.
  const scratch_dir dir;
  const auto g = square_raster();
  auto par = engine::make_parallel(engine::backend_kind::serial, 1);
  patch p(0, 4, 2, 4, 1.2);
  systems::raster_accumulator all(g, systems::kernel_kind::cubic_spline, 2),
      first(g, systems::kernel_kind::cubic_spline, 2);
  for (const double d : {1.5, 2.0}) {
    p.set_flow(d, 0.3, 0.4);
    p.sample_into(all, *par);
    p.sample_into(first, *par);
  }
  const std::string md = (dir.path / "max_depth.asc").string(), ms = (dir.path / "max_speed.asc").string();
  first.write_asc(md, raster_field::max_depth);
  first.write_asc(ms, raster_field::max_speed);
  systems::raster_accumulator resumed(g, systems::kernel_kind::cubic_spline, 2);
  resumed.resume_maxima(md, ms);
  p.set_flow(1.0, 0.6, 0.8);  // shallower but faster: the depth maxima stay, the speed maxima grow
  p.sample_into(all, *par);
  p.sample_into(resumed, *par);
  for (const auto which : {raster_field::max_depth, raster_field::max_speed}) {
    const auto a = (dir.path / "all.asc").string(), b = (dir.path / "resumed.asc").string();
    all.write_asc(a, which);
    resumed.write_asc(b, which);
    CHECK(swsph::test::slurp(a) == swsph::test::slurp(b));
  }
  CHECK(std::isnan(resumed.at(raster_field::max_depth, 0, 0)));  // NODATA reads as never wet
  systems::raster_accumulator other(systems::raster_for_domain(0, 4, 0, 4, 0.2),
                                    systems::kernel_kind::cubic_spline, 2);
  CHECK(test::message_of<engine::input_error>([&] {
          other.resume_maxima(md, ms);
        }).find("expected ncols 21") != std::string::npos);
}
