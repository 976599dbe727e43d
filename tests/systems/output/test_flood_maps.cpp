// Proves the flood maps: a short dam break over a raster bed writes the six GeoTIFF maps on the bed raster's
// grid, which GDAL reads back with the DEM's geotransform, CRS and nodata, maxima no smaller than the final depth,
// arrival times within the run and wet exactly where the maximum depth is; on a grid the case sets (map_origin,
// map_cell, map_size) the geotransform is that grid exactly, and the ESRI ASCII option writes the same values.
#include <doctest/doctest.h>
#include <gdal_priv.h>

#include <cmath>

#include "systems/output/flood_maps.hpp"
#include "systems/solver/simulation.hpp"
#include "../setup/raster/raster_files.hpp"

using namespace swsph;
namespace fs = std::filesystem;

namespace {
struct band {
  int nx = 0, ny = 0;
  double gt[6] = {};
  std::string wkt;
  double nodata = 0;
  std::vector<double> v;
};

band read_back(const fs::path& p) {
  GDALAllRegister();
  std::unique_ptr<GDALDataset> ds(GDALDataset::Open(p.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  REQUIRE(ds);
  band b;
  b.nx = ds->GetRasterXSize();
  b.ny = ds->GetRasterYSize();
  ds->GetGeoTransform(b.gt);
  if (const auto* srs = ds->GetSpatialRef()) {
    char* w = nullptr;
    srs->exportToWkt(&w);
    b.wkt = w;
    CPLFree(w);
  }
  int has = 0;
  b.nodata = ds->GetRasterBand(1)->GetNoDataValue(&has);
  CHECK(has);
  b.v.resize(static_cast<std::size_t>(b.nx) * b.ny);
  CHECK(ds->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, b.nx, b.ny, b.v.data(), b.nx, b.ny, GDT_Float64, 0, 0) == CE_None);
  return b;
}

std::string case_text(const std::string& output) {
  return R"(
[case]
name = "maps"
dimension = 2
[domain]
x = [0.0, 20.0]
y = [0.0, 10.0]
[time]
end = 1.0
[[fluid]]
x = [1.0, 6.0]
y = [1.0, 9.0]
spacing = 0.25
lattice = "square"
depth = 0.5
[bed]
profile = "raster"
file = "bed.tif"
manning = 0.01
[output]
vtu = false
flood_maps = true
map_interval = 0.1
)" + output;
}

/// Runs the case into `dir`/out and returns the flood_maps object's grid and values by re-running the sampler.
void run(const fs::path& dir, const std::string& output) {
  engine::system_registry reg;
  systems::register_solver_systems(reg);
  const auto c = systems::load_case_text(case_text(output), (dir / "case.toml").string());
  systems::simulation sim(c, engine::backend_kind::serial, 1, reg);
  sim.initialise();
  fs::create_directories(dir / "out");
  systems::flood_maps maps(c, sim, (dir / "out").string());
  maps.sample(sim, 0.0);
  for (double t = 0.1; t < 1.0 + 1e-9; t += 0.1) {
    sim.advance_to(t);
    maps.sample(sim, t);
  }
  maps.write();
}
}  // namespace

TEST_CASE("flood maps as GeoTIFF on the DEM's grid read back with its geotransform, CRS, nodata and values") {
  const auto dir = test::scratch_dir("flood_maps");
  test::write_raster(dir / "bed.tif", 40, 20, 0, 0, 0.5, [](double x, double) { return -0.01 * x; }, 2154);
  run(dir, "");
  const auto dem = read_back(dir / "bed.tif");
  const auto hmax = read_back(dir / "out" / "flood_max_depth.tif");
  const auto hfin = read_back(dir / "out" / "flood_final_depth.tif");
  const auto arr = read_back(dir / "out" / "flood_arrival_time.tif");
  const auto smax = read_back(dir / "out" / "flood_max_surface.tif");
  const auto haz = read_back(dir / "out" / "flood_max_hazard.tif");
  const auto umax = read_back(dir / "out" / "flood_max_speed.tif");
  CHECK(hmax.nx == 40);
  CHECK(hmax.ny == 20);
  for (int k = 0; k < 6; ++k) CHECK(hmax.gt[k] == dem.gt[k]);
  CHECK(hmax.wkt.find("Lambert") != std::string::npos);
  CHECK(hmax.nodata == -9999);
  std::size_t wet = 0, reached = 0;
  for (std::size_t k = 0; k < hmax.v.size(); ++k) {
    const bool w = hmax.v[k] != -9999;
    wet += w;
    CHECK((arr.v[k] != -9999) <= w);
    CHECK((smax.v[k] != -9999) == w);
    if (!w) continue;
    CHECK(hmax.v[k] > 0);
    CHECK(hmax.v[k] < 0.6);
    if (hfin.v[k] != -9999) CHECK(hfin.v[k] <= hmax.v[k] + 1e-6);
    CHECK(haz.v[k] <= hmax.v[k] * umax.v[k] + 1e-5);
    if (arr.v[k] != -9999) {
      ++reached;
      CHECK(arr.v[k] >= 0);
      CHECK(arr.v[k] <= 1.0 + 1e-6);
    }
  }
  // The column covers x in [1, 6]; the front runs ~2√(g h) t ≈ 4.4 m beyond it in 1 s.
  CHECK(wet > 150);
  CHECK(reached > 150);
  // A node inside the column at t = 0: wet from the first sample, its surface the (sloping) bed plus the depth.
  const std::size_t k = 10 * 40 + 6;  // row 10 from the north (y = 4.75), column 6 (x = 3.25)
  CHECK(arr.v[k] == 0);
  CHECK(smax.v[k] == doctest::Approx(-0.0325 + hmax.v[k]).epsilon(0.01));
  fs::remove_all(dir);
}

TEST_CASE("flood maps on a grid the case sets, and as ESRI ASCII") {
  const auto dir = test::scratch_dir("flood_maps_grid");
  test::write_raster(dir / "bed.tif", 40, 20, 0, 0, 0.5, [](double x, double) { return -0.01 * x; });
  run(dir, "map_origin = [2.0, 1.0]\nmap_cell = 0.2\nmap_size = [50, 30]\n");
  const auto g = read_back(dir / "out" / "flood_max_depth.tif");
  CHECK(g.nx == 50);
  CHECK(g.ny == 30);
  CHECK(g.gt[0] == 2.0);
  CHECK(g.gt[1] == 0.2);
  CHECK(g.gt[3] == doctest::Approx(7.0));
  CHECK(g.gt[5] == -0.2);
  run(dir, "map_origin = [2.0, 1.0]\nmap_cell = 0.2\nmap_size = [50, 30]\nmap_format = \"asc\"\n");
  const auto a = read_back(dir / "out" / "flood_max_depth.asc");
  CHECK(a.nx == 50);
  CHECK(a.gt[0] == doctest::Approx(2.0));
  REQUIRE(a.v.size() == g.v.size());
  for (std::size_t k = 0; k < a.v.size(); ++k) CHECK(a.v[k] == doctest::Approx(g.v[k]).epsilon(1e-6));
  fs::remove_all(dir);
}
