#pragma once
/// \file flood_maps.hpp
/// Flood maps of a 2-D run ([output] flood_maps = true): on a grid of nodes at cell centres, the Shepard SPH
/// interpolation of the fluid (systems/output/shepard_sampler; a node whose Σ V_j W is ≤ 0.5 is dry, as for the
/// ESRI rasters) sampled at every output and, with [output] map_interval > 0, at least that often in between:
///   flood_max_depth      max d over the samples [m]
///   flood_max_speed      max |u| [m/s]
///   flood_max_surface    max b + d, b the bed as the fluid sees it (Shepard interpolation of the bed particles
///                        at the node) [m]
///   flood_arrival_time   the first sample with d > map_arrival_depth [s]
///   flood_final_depth    d at the latest sample (the end, once the run is over) [m]
///   flood_max_hazard     max d·|u| [m²/s]
/// NaN / nodata where never wet. The grid is the bed raster's (its geotransform and CRS) or the one the case
/// sets exactly: map_origin (lower-left corner), map_cell, map_size = [nx, ny]. The maps are written as GeoTIFF
/// (map_format = "geotiff", through GDAL: systems/output/geotiff.hpp) or ESRI ASCII ("asc"), rewritten at every
/// output, so a stopped run keeps them up to its last output. A restarted run starts its maps again from the
/// restart time.

#include <string>
#include <vector>

#include "systems/output/geotiff.hpp"
#include "systems/output/shepard_sampler.hpp"
#include "systems/setup/case_file.hpp"

namespace swsph::systems {

class simulation;

/// The map grid of a case: the bed raster's, or the case's map_origin, map_cell, map_size.
raster_image flood_map_grid(const case_config& c);

/// Accumulates and writes the flood maps.
class flood_maps {
 public:
  /// The six maps.
  enum field { max_depth, max_speed, max_surface, arrival_time, final_depth, max_hazard, count };
  /// File stem of each map ("flood_max_depth", ...).
  static const char* stem(field f);

  /// Maps of case `c` into `dir`; the bed at the nodes is interpolated once from the simulation's bed.
  flood_maps(const case_config& c, simulation& sim, std::string dir);
  /// Samples the fluid at time `t`.
  void sample(simulation& sim, double t);
  /// Whether map_interval has passed since the last sample (false when map_interval is 0).
  bool due(double t) const;
  /// Writes the six maps; returns their file names. Throws engine::input_error naming a file it cannot write.
  std::vector<std::string> write() const;
  /// Node values of one map, row 0 north (NaN = never wet).
  const std::vector<double>& values(field f) const { return maps_[f]; }
  /// The grid.
  const raster_image& grid() const { return grid_; }

 private:
  case_config case_;
  std::string dir_;
  raster_image grid_;
  std::vector<double> bed_;                        // the bed at each node
  std::vector<std::vector<double>> maps_;          // one per field
  double last_ = -1;                               // time of the last sample
  shepard_sampler sampler_;
};

}  // namespace swsph::systems
