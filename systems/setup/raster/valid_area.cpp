/// \file valid_area.cpp
/// The valid-data area of a raster as simplified rings (GDALPolygonize + GEOS through OGR).

#include "systems/setup/raster/valid_area.hpp"

#include <cpl_error.h>
#include <gdal_alg.h>
#include <gdal_priv.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <memory>
#include <stdexcept>

namespace swsph::systems::raster {

namespace {
/// Twice the shoelace area of a vertex list (> 0 counter-clockwise); the geometry library is not linked here.
double twice_area(const std::vector<geometry::point>& p) {
  double a = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const auto& q = p[k];
    const auto& r = p[(k + 1) % p.size()];
    a += q.x * r.y - r.x * q.y;
  }
  return a;
}

/// A ring as points, without OGR's closing point and without repeated consecutive points; oriented
/// counter-clockwise when `outer`, clockwise otherwise.
std::vector<geometry::point> ring_points(const OGRLinearRing& r, bool outer) {
  std::vector<geometry::point> pts;
  for (int k = 0; k < r.getNumPoints(); ++k) {
    const geometry::point p{r.getX(k), r.getY(k)};
    if (!pts.empty() && pts.back().x == p.x && pts.back().y == p.y) continue;
    pts.push_back(p);
  }
  while (pts.size() > 1 && pts.front().x == pts.back().x && pts.front().y == pts.back().y) pts.pop_back();
  if ((twice_area(pts) > 0) != outer) std::reverse(pts.begin(), pts.end());
  return pts;
}

void add_polygon(const OGRPolygon& poly, std::vector<area_ring>& out) {
  if (poly.IsEmpty()) return;
  out.push_back({ring_points(*poly.getExteriorRing(), true), true});
  for (int k = 0; k < poly.getNumInteriorRings(); ++k) out.push_back({ring_points(*poly.getInteriorRing(k), false), false});
}
}  // namespace

std::vector<area_ring> valid_area_rings(const raster_grid& g, double inset, double tolerance, double rounding) {
  GDALAllRegister();
  auto fail = [&](const std::string& what) {
    throw std::runtime_error("raster '" + g.path + "': " + what + (CPLGetLastErrorMsg()[0] ? std::string(": ") + CPLGetLastErrorMsg() : ""));
  };
  CPLErrorReset();
  auto* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  auto* vec = GetGDALDriverManager()->GetDriverByName("Memory");
  if (!mem || !vec) fail("GDAL lacks its MEM or Memory driver");
  std::unique_ptr<GDALDataset> mask(mem->Create("", g.nx, g.ny, 1, GDT_Byte, nullptr));
  if (!mask) fail("cannot create the valid-data mask");
  auto t = g.transform;
  mask->SetGeoTransform(t.data());
  std::vector<unsigned char> m(static_cast<std::size_t>(g.nx) * g.ny);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) m[static_cast<std::size_t>(j) * g.nx + i] = g.valid(i, j) ? 1 : 0;
  auto* band = mask->GetRasterBand(1);
  if (band->RasterIO(GF_Write, 0, 0, g.nx, g.ny, m.data(), g.nx, g.ny, GDT_Byte, 0, 0) != CE_None)
    fail("cannot write the valid-data mask");
  std::unique_ptr<GDALDataset> ds(vec->Create("", 0, 0, 0, GDT_Unknown, nullptr));
  if (!ds) fail("cannot create a vector layer");
  OGRLayer* layer = ds->CreateLayer("valid", nullptr, wkbPolygon, nullptr);
  OGRFieldDefn field("valid", OFTInteger);
  if (!layer || layer->CreateField(&field) != OGRERR_NONE) fail("cannot create a vector layer");
  // The mask band as its own mask: only the valid cells (value 1) are polygonised.
  if (GDALPolygonize(band, band, layer, 0, nullptr, nullptr, nullptr) != CE_None) fail("GDALPolygonize failed");
  std::vector<area_ring> out;
  layer->ResetReading();
  for (auto& f : *layer) {
    const OGRGeometry* geom = f->GetGeometryRef();
    if (!geom) continue;
    // An opening: shrunk by inset + rounding, grown back by rounding (inside the area shrunk by inset).
    std::unique_ptr<OGRGeometry> eroded(inset + rounding > 0 ? geom->Buffer(-(inset + rounding), 8) : geom->clone());
    if (!eroded) fail("GEOS cannot shrink the valid area (is GDAL built with GEOS?)");
    if (eroded->IsEmpty()) continue;
    std::unique_ptr<OGRGeometry> shrunk(rounding > 0 ? eroded->Buffer(rounding, 8) : eroded->clone());
    if (!shrunk) fail("GEOS cannot grow the valid area back");
    std::unique_ptr<OGRGeometry> simple(tolerance > 0 ? shrunk->SimplifyPreserveTopology(tolerance) : shrunk->clone());
    if (!simple) fail("GEOS cannot simplify the valid area");
    const auto type = wkbFlatten(simple->getGeometryType());
    if (type == wkbPolygon) {
      add_polygon(*simple->toPolygon(), out);
    } else if (type == wkbMultiPolygon) {
      for (const auto* p : *simple->toMultiPolygon()) add_polygon(*p, out);
    } else if (type == wkbGeometryCollection) {
      for (const auto* p : *simple->toGeometryCollection())
        if (wkbFlatten(p->getGeometryType()) == wkbPolygon) add_polygon(*p->toPolygon(), out);
    }
  }
  std::erase_if(out, [](const area_ring& r) { return r.vertices.size() < 3; });
  if (out.empty())
    throw std::runtime_error("raster '" + g.path + "': no part of the valid-data area is wider than 2(inset + rounding) = " +
                             std::to_string(2 * (inset + rounding)) +
                             " (nothing left to close): lower bed.closure_inset or bed.closure_rounding, or set "
                             "bed.closure = \"none\"");
  return out;
}

}  // namespace swsph::systems::raster
