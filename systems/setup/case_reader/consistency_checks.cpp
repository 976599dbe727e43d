/// \file consistency_checks.cpp
/// Checks across tables, once every table is read: gauges, walls and the dam inside the domain, sizes that would exhaust memory, measured columns present.

#include "systems/setup/case_reader/tables.hpp"

#include <algorithm>
#include <fstream>

namespace swsph::systems::case_reader {

namespace {
/// A gauge_peaks reference: a header with a name column (`gauge` or `name`), max_surface_m and arrival_s, and a
/// row for every listed gauge that names a case gauge (lower-cased).
void check_gauge_peaks(const std::string& path, const case_config& c) {
  const auto rows = read_gauge_peaks(c.reference.file);
  if (!rows.error.empty()) throw input_error(path + ": key 'reference.file': " + rows.error);
  for (const auto& r : rows.rows)
    if (std::none_of(c.gauges.begin(), c.gauges.end(), [&](const gauge_config& g) { return g.name == r.name; }))
      throw input_error(path + ": key 'reference.file': '" + c.reference.file + "' lists gauge '" + r.name +
                        "', which is not a [[gauge]] of the case");
}
}  // namespace

void check_consistency(const std::string& path, const case_config& c) {
  const bool two_d = c.dimension == 2;
  if ((c.reference.type == "gauges" || c.reference.type == "gauge_peaks") && c.gauges.empty())
    throw input_error(path + ": [reference] type = \"" + c.reference.type + "\" needs [[gauge]] tables");
  if (!c.output.gauge_columns.empty() && c.gauges.empty())
    throw input_error(path + ": key 'output.gauge_columns': expected [[gauge]] tables to sample the columns at");
  // Consistency checks across tables.
  const double ex = 1e-9 * std::max({1.0, std::abs(c.x_max - c.x_min), std::abs(c.y_max - c.y_min)});
  auto inside = [&](double x, double y) {
    return x >= c.x_min - ex && x <= c.x_max + ex && (!two_d || (y >= c.y_min - ex && y <= c.y_max + ex));
  };
  for (std::size_t g = 0; g < c.gauges.size(); ++g) {
    const auto& gc = c.gauges[g];
    const bool from_file = gc.key.find(".file") != std::string::npos;
    if (!inside(gc.x, gc.y))
      throw input_error(path + ": key '" + gc.key + (from_file ? "" : ".x") + "': the gauge lies outside the [domain]");
    if (c.bed && c.bed->grid && !c.bed->grid->cell_value(gc.x, gc.y))
      throw input_error(path + ": key '" + gc.key + (from_file ? "" : ".x") +
                        "': the gauge lies on a nodata cell of the bed raster '" + c.bed->grid->path +
                        "' (bed.file), outside the domain's valid area");
    for (std::size_t h = 0; h < g; ++h)
      if (c.gauges[h].name == gc.name)
        throw input_error(path + ": key '" + gc.key + (from_file ? "" : ".name") + "': '" + gc.name +
                          "' is used by " + c.gauges[h].key + " too");
  }
  for (const auto& s : c.walls) {
    if (!inside(s.x0, s.y0) || !inside(s.x1, s.y1))
      throw input_error(path + ": " + wall_name(s) + " (from (" + table_reader::fmt(s.x0) + ", " +
                        table_reader::fmt(s.y0) + ") to (" + table_reader::fmt(s.x1) + ", " + table_reader::fmt(s.y1) +
                        ")) lies outside the [domain]");
    const double len = std::hypot(s.x1 - s.x0, s.y1 - s.y0);
    if (two_d && len > 0 && std::abs((s.x1 - s.x0) * s.nx + (s.y1 - s.y0) * s.ny) > 0.99 * len)
      throw input_error(path + ": " + wall_name(s) + ": the normal is (nearly) parallel to the wall");
  }
  if ((c.reference.type == "ritter" || c.reference.type == "stoker") &&
      (c.reference.dam <= c.x_min || c.reference.dam >= c.x_max))
    throw input_error(path + ": key 'reference.dam': expected a position inside the [domain]");
  if (c.reference.type == "weir_drain") {
    if (two_d) throw input_error(path + ": key 'reference.type': weir_drain is a 1-D reference ([case] dimension = 1)");
    if (std::none_of(c.gauges.begin(), c.gauges.end(), [&](const auto& g) { return g.name == c.reference.crest_gauge; }))
      throw input_error(path + ": key 'reference.crest_gauge': no [[gauge]] named '" + c.reference.crest_gauge + "'");
    if (!(c.reference.x_min < c.reference.x_max) || !inside(c.reference.x_min, 0) || !inside(c.reference.x_max, 0))
      throw input_error(path + ": key 'reference.reservoir': expected x0 < x1 inside the [domain]");
  }
  // Sizes that would exhaust memory: refuse them with the key at fault instead of failing to allocate.
  constexpr double max_particles = 2e8, max_outputs = 1e6;
  for (std::size_t b = 0; b < c.fluid.size(); ++b) {
    const auto& f = c.fluid[b];
    const double n = (std::floor((f.x_max - f.x_min) / f.spacing) + 1) *
                     (two_d ? std::floor((f.y_max - f.y_min) / f.spacing) + 1 : 1.0);
    if (n > max_particles)
      throw input_error(path + ": key '" + f.table_key(b) + ".spacing': gives " + table_reader::fmt(n) +
                        " particles (more than " + table_reader::fmt(max_particles) + ")");
  }
  if (c.bed && c.bed->profile != "file" && c.bed->profile != "raster" && (c.bed->profile != "flat" || c.bed->particles)) {
    const auto& b = *c.bed;
    const double n = (std::floor((b.x_max - b.x_min) / b.spacing) + 1) *
                     (two_d ? std::floor((b.y_max - b.y_min) / b.spacing) + 1 : 1.0);
    if (n > max_particles)
      throw input_error(path + ": key 'bed.spacing': gives " + table_reader::fmt(n) + " bed particles (more than " +
                        table_reader::fmt(max_particles) + ")");
  }
  if (c.t_end / c.output_interval > max_outputs)
    throw input_error(path + ": key 'time.output_interval': gives " + table_reader::fmt(c.t_end / c.output_interval) +
                      " outputs (more than " + table_reader::fmt(max_outputs) + ")");
  if (c.reference.type == "gauge_peaks") check_gauge_peaks(path, c);
  if (c.reference.type == "gauges") {
    std::ifstream mf(c.reference.file);
    std::string header;
    std::getline(mf, header);
    for (std::size_t g = 0; g < c.gauges.size(); ++g) {
      const auto& want = c.gauges[g].measured;
      bool found = false;
      std::stringstream ss(header);
      std::string col;
      while (std::getline(ss, col, ',')) found = found || col == want;
      if (!found)
        throw input_error(path + ": key 'gauge[" + std::to_string(g) + "].measured': no column '" + want + "' in '" +
                          c.reference.file + "'");
    }
  }
}

}  // namespace swsph::systems::case_reader
