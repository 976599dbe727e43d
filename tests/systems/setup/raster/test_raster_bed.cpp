// Proves the raster bed: a GeoTIFF and an ESRI ASCII raster made here are read through GDAL (grid, nodata,
// values, CRS), give one bed particle per valid cell or bilinear particles at a spacing (exact on a plane), and
// a raster GDAL cannot open or a band it lacks is an input error naming the file and the key.
#include <doctest/doctest.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "components/particle.hpp"
#include "components/shallow_water.hpp"
#include "engine/error.hpp"
#include "systems/setup/initial_particles.hpp"
#include "systems/setup/raster/raster_grid.hpp"
#include "case_support.hpp"

using namespace swsph;
namespace fs = std::filesystem;

namespace {
/// A fresh folder for this process's files.
fs::path scratch() {
  auto d = fs::temp_directory_path() / ("swsph_raster_bed_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

/// The plane b = 1 + 0.1x − 0.05y on a 6 × 4 grid of 10 m cells, corner (100, 240), north up; cell (2, 1) nodata.
double plane(double x, double y) { return 1 + 0.1 * x - 0.05 * y; }

void write_geotiff(const fs::path& file, bool with_crs) {
  GDALAllRegister();
  auto* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
  REQUIRE(drv);
  GDALDataset* ds = drv->Create(file.c_str(), 6, 4, 1, GDT_Float32, nullptr);
  REQUIRE(ds);
  double gt[6] = {100, 10, 0, 240, 0, -10};
  ds->SetGeoTransform(gt);
  if (with_crs) {
    OGRSpatialReference srs;
    srs.importFromEPSG(2154);
    ds->SetSpatialRef(&srs);
  }
  std::vector<float> v(24);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 6; ++i) v[j * 6 + i] = static_cast<float>(plane(105 + 10 * i, 235 - 10 * j));
  v[1 * 6 + 2] = -9999;
  auto* b = ds->GetRasterBand(1);
  b->SetNoDataValue(-9999);
  CHECK(b->RasterIO(GF_Write, 0, 0, 6, 4, v.data(), 6, 4, GDT_Float32, 0, 0) == CE_None);
  GDALClose(ds);
}

std::string case_text(const std::string& bed) {
  return R"(
[case]
name = "raster_bed"
dimension = 2
[domain]
x = [100.0, 160.0]
y = [200.0, 240.0]
[time]
end = 0.1
[[fluid]]
x = [120.0, 140.0]
y = [210.0, 230.0]
spacing = 5.0
depth = 0.5
[bed]
profile = "raster"
manning = 0.033
)" + bed;
}
}  // namespace

TEST_CASE("a GeoTIFF is read with its grid, nodata, values and CRS") {
  const auto dir = scratch();
  write_geotiff(dir / "dem.tif", true);
  const auto g = systems::raster::read_raster((dir / "dem.tif").string());
  CHECK(g.nx == 6);
  CHECK(g.ny == 4);
  CHECK(g.transform[0] == 100);
  CHECK(g.transform[5] == -10);
  REQUIRE(g.nodata);
  CHECK(*g.nodata == -9999);
  CHECK_FALSE(g.valid(2, 1));
  CHECK(g.valid(3, 1));
  CHECK(g.at(0, 0) == doctest::Approx(plane(105, 235)).epsilon(1e-6));
  CHECK(g.crs_wkt.find("Lambert") != std::string::npos);
  CHECK(g.cell_area() == 100);
  // Bilinear is exact on a plane between valid centres, and refuses points next to nodata or outside.
  CHECK(*g.bilinear(152, 212) == doctest::Approx(plane(152, 212)).epsilon(1e-6));
  CHECK_FALSE(g.bilinear(127, 227));  // the nodata cell (2, 1) is one of the four
  CHECK_FALSE(g.bilinear(101, 239));  // outside the hull of the centres
  fs::remove_all(dir);
}

TEST_CASE("a raster bed gives one particle per valid cell, or bilinear particles at a spacing") {
  const auto dir = scratch();
  write_geotiff(dir / "dem.tif", false);
  const auto path = (dir / "case.toml").string();
  {
    const auto c = systems::load_case_text(case_text("file = \"dem.tif\"\n"), path);
    engine::particle_store bed("bed");
    systems::generate_bed(c, bed);
    CHECK(bed.size() == 23);  // 24 cells, one nodata
    auto x = bed.get<components::position_x>(), y = bed.get<components::position_y>();
    auto e = bed.get<components::bed_elevation>(), A = bed.get<components::area>();
    auto n = bed.get<components::manning>();
    for (std::size_t k = 0; k < bed.size(); ++k) {
      CHECK(e[k] == doctest::Approx(plane(x[k], y[k])).epsilon(1e-6));
      CHECK(A[k] == 100);
      CHECK(n[k] == doctest::Approx(0.033));
    }
  }
  {
    const auto c = systems::load_case_text(case_text("file = \"dem.tif\"\nspacing = 2.5\n"), path);
    engine::particle_store bed("bed");
    systems::generate_bed(c, bed);
    // Points strictly between the outer centres (x 105..155, y 205..235 on a 2.5 m lattice from (100, 200)),
    // less those whose four surrounding centres include the nodata cell (centre (125, 225)).
    auto x = bed.get<components::position_x>(), y = bed.get<components::position_y>();
    auto e = bed.get<components::bed_elevation>();
    double worst = 0;
    for (std::size_t k = 0; k < bed.size(); ++k) {
      CHECK_FALSE((std::abs(x[k] - 125) < 10 && std::abs(y[k] - 225) < 10));
      worst = std::max(worst, std::abs(e[k] - plane(x[k], y[k])));
    }
    CHECK(bed.size() == 20 * 12 - 8 * 8);
    CHECK(worst < 1e-5);  // float32 storage of the raster
  }
  fs::remove_all(dir);
}

TEST_CASE("an ESRI ASCII raster is read the same way") {
  const auto dir = scratch();
  {
    std::ofstream f(dir / "dem.asc");
    f << "ncols 3\nnrows 2\nxllcorner 100\nyllcorner 220\ncellsize 10\nNODATA_value -9999\n"
      << "1 2 3\n4 -9999 6\n";
  }
  const auto g = systems::raster::read_raster((dir / "dem.asc").string());
  CHECK(g.nx == 3);
  CHECK(g.ny == 2);
  CHECK(g.transform[3] == 240);
  CHECK(g.at(2, 0) == 3);
  CHECK_FALSE(g.valid(1, 1));
  // Too small a raster to close along its valid area at these spacings: no closure walls.
  const auto c = systems::load_case_text(case_text("file = \"dem.asc\"\nclosure = \"none\"\n"), (dir / "case.toml").string());
  engine::particle_store bed("bed");
  systems::generate_bed(c, bed);
  CHECK(bed.size() == 5);
  fs::remove_all(dir);
}

TEST_CASE("a raster GDAL cannot open, or a missing band, is an input error naming the file and key") {
  const auto dir = scratch();
  { std::ofstream(dir / "broken.tif") << "not a raster\n"; }
  write_geotiff(dir / "dem.tif", false);
  engine::system_registry reg;
  systems::register_solver_systems(reg);
  const auto path = (dir / "case.toml").string();
  const auto e1 = test::case_error(case_text("file = \"broken.tif\"\n"), path, reg);
  CHECK(e1.find(path + ": key 'bed.file': GDAL cannot open raster '") != std::string::npos);
  CHECK(e1.find("broken.tif") != std::string::npos);
  const auto e2 = test::case_error(case_text("file = \"dem.tif\"\nband = 2\n"), path, reg);
  CHECK(e2.find("has 1 band(s), no band 2") != std::string::npos);
  const auto e3 = test::case_error(case_text("file = \"none.tif\"\n"), path, reg);
  CHECK(e3.find("key 'bed.file': expected an existing file") != std::string::npos);
  fs::remove_all(dir);
}
