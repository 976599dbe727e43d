#pragma once
/// \file valid_area.hpp
/// The valid-data area of a raster (the cells that hold data) as closed rings, for the walls that close a raster
/// domain: GDALPolygonize of the valid mask (4-connected cells), shrunk by `inset` and opened with radius
/// `rounding` (GEOS buffers of −(inset + rounding), then +rounding: spikes and arms narrower than 2(inset +
/// rounding) are cut off and every corner of the fluid side gets a radius of at least `rounding`, so no acute
/// wedge of wall can trap and squeeze particles), then simplified at `tolerance` (Douglas-Peucker preserving
/// topology, OGRGeometry::SimplifyPreserveTopology). The simplified rings stay within `tolerance` of the opened
/// area, which lies inside the area shrunk by `inset`, so with tolerance <= inset they run inside the valid
/// cells: whatever they enclose has data under it. Parts that vanish (valid patches narrower than 2(inset +
/// rounding)) are left out. This header does not include GDAL (library swsph_setup_gdal).

#include <vector>

#include "systems/setup/geometry/polygon.hpp"
#include "systems/setup/raster/raster_grid.hpp"

namespace swsph::systems::raster {

/// A ring of the valid area: its vertices (closed implicitly, no repeated point) and its role.
struct area_ring {
  std::vector<geometry::point> vertices;  ///< the ring, counter-clockwise when outer, clockwise when a hole
  bool outer = true;                      ///< bounds a valid part from outside (false: a nodata hole inside it)
};

/// The rings of `g`'s valid area, shrunk by `inset`, opened with radius `rounding` and simplified at `tolerance`
/// (all in the raster's units). Throws std::runtime_error naming the raster when GDAL or GEOS fails, or when no
/// part survives.
std::vector<area_ring> valid_area_rings(const raster_grid& g, double inset, double tolerance, double rounding = 0);

}  // namespace swsph::systems::raster
