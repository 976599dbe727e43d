#pragma once
/// \file raster_files.hpp
/// GeoTIFFs made by tests (through GDAL): a north-up float32 band from a function of the cell centre.

#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <doctest/doctest.h>

namespace swsph::test {

/// A fresh folder for this process's files, named after `what`.
inline std::filesystem::path scratch_dir(const std::string& what) {
  auto d = std::filesystem::temp_directory_path() / ("swsph_" + what + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

/// Writes `file`: nx × ny cells of size `cell` with lower-left corner (x0, y0), value f(x, y) at each cell centre
/// (a NaN from f writes nodata −9999); with `epsg` > 0 the CRS EPSG:epsg.
inline void write_raster(const std::filesystem::path& file, int nx, int ny, double x0, double y0, double cell,
                         const std::function<double(double, double)>& f, int epsg = 0) {
  GDALAllRegister();
  auto* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
  REQUIRE(drv);
  GDALDataset* ds = drv->Create(file.c_str(), nx, ny, 1, GDT_Float32, nullptr);
  REQUIRE(ds);
  double gt[6] = {x0, cell, 0, y0 + ny * cell, 0, -cell};
  ds->SetGeoTransform(gt);
  if (epsg > 0) {
    OGRSpatialReference srs;
    srs.importFromEPSG(epsg);
    ds->SetSpatialRef(&srs);
  }
  std::vector<float> v(static_cast<std::size_t>(nx) * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double z = f(x0 + (i + 0.5) * cell, y0 + (ny - j - 0.5) * cell);
      v[static_cast<std::size_t>(j) * nx + i] = std::isnan(z) ? -9999.0f : static_cast<float>(z);
    }
  auto* b = ds->GetRasterBand(1);
  b->SetNoDataValue(-9999);
  CHECK(b->RasterIO(GF_Write, 0, 0, nx, ny, v.data(), nx, ny, GDT_Float32, 0, 0) == CE_None);
  GDALClose(ds);
}

/// NaN: a nodata cell for write_raster.
inline constexpr double nodata = std::numeric_limits<double>::quiet_NaN();

}  // namespace swsph::test
