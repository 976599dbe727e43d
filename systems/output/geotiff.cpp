/// \file geotiff.cpp
/// Float32 rasters through GDAL (the only output code that includes it).

#include "systems/output/geotiff.hpp"

#include <cpl_error.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <vector>

namespace swsph::systems {

void write_raster_image(const std::string& path, const std::string& format, const raster_image& image,
                        std::span<const double> values) {
  GDALAllRegister();
  CPLErrorReset();
  auto fail = [&](const std::string& what) {
    const std::string why = CPLGetLastErrorMsg();
    throw std::runtime_error("cannot write raster '" + path + "': " + what + (why.empty() ? "" : ": " + why));
  };
  if (values.size() != static_cast<std::size_t>(image.nx) * image.ny) fail("wrong number of values");
  auto* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  auto* out = GetGDALDriverManager()->GetDriverByName(format == "asc" ? "AAIGrid" : "GTiff");
  if (!mem || !out) fail("GDAL lacks the MEM or the " + format + " driver");
  std::unique_ptr<GDALDataset> ds(mem->Create("", image.nx, image.ny, 1, GDT_Float32, nullptr));
  if (!ds) fail("cannot create the raster in memory");
  auto t = image.transform;
  ds->SetGeoTransform(t.data());
  if (!image.crs_wkt.empty()) {
    OGRSpatialReference srs;
    if (srs.importFromWkt(image.crs_wkt.c_str()) == OGRERR_NONE) ds->SetSpatialRef(&srs);
  }
  std::vector<float> v(values.size());
  for (std::size_t k = 0; k < values.size(); ++k)
    v[k] = std::isfinite(values[k]) ? static_cast<float>(values[k]) : static_cast<float>(image.nodata);
  auto* band = ds->GetRasterBand(1);
  band->SetNoDataValue(image.nodata);
  if (band->RasterIO(GF_Write, 0, 0, image.nx, image.ny, v.data(), image.nx, image.ny, GDT_Float32, 0, 0) != CE_None)
    fail("cannot fill the raster");
  const std::string tmp = path + ".tmp";
  char compress[] = "COMPRESS=DEFLATE";
  char* options[] = {compress, nullptr};
  std::unique_ptr<GDALDataset> copy(out->CreateCopy(tmp.c_str(), ds.get(), FALSE, format == "asc" ? nullptr : options,
                                                    nullptr, nullptr));
  if (!copy) fail("GDAL cannot create it");
  copy.reset();  // closes (flushes) the file
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) fail("cannot rename '" + tmp + "': " + ec.message());
  if (format == "asc") {  // AAIGrid writes a .prj beside it (with a CRS) and a .aux.xml: keep their names
    for (const char* ext : {".prj", ".aux.xml"}) {
      const auto side = std::filesystem::path(tmp).replace_extension("").string() + ext;
      const auto want = std::filesystem::path(path).replace_extension("").string() + ext;
      if (std::filesystem::exists(side, ec)) std::filesystem::rename(side, want, ec);
      if (std::filesystem::exists(tmp + ext, ec)) std::filesystem::rename(tmp + ext, path + ext, ec);
    }
  }
}

}  // namespace swsph::systems
