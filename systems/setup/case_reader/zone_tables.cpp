/// \file zone_tables.cpp
/// [splitting] and [merging] with their zones, [[gauge]] and [[probe]] tables.

#include "systems/setup/case_reader/tables.hpp"

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace swsph::systems::case_reader {

namespace {

/// The [[<table>.zone]] tables of [splitting] / [merging]: a rectangle (x, y), or in 2-D a polygon
/// (`polygon`, or `polygon_file` with `layer` and `where`: every polygon of the file, holes excluded), with
/// area_ratio defaulting to `ratio`.
std::vector<splitting_config::zone> read_zones(table_reader& t, const toml::table& tab, const std::string& path,
                                               const std::string& table, double ratio, case_config& c) {
  const bool two_d = c.dimension == 2;
  std::vector<splitting_config::zone> zones;
  t.mark("zone");
  auto* node = tab.get("zone");
  if (!node) return zones;
  auto* arr = node->as_array();
  if (!arr || !arr->is_array_of_tables()) t.fail("zone", "[[" + table + ".zone]] tables");
  for (std::size_t z = 0; z < arr->size(); ++z) {
    const auto& ztab = *(*arr)[z].as_table();
    table_reader zt(path, table + ".zone[" + std::to_string(z) + "]", ztab);
    splitting_config::zone zone{};
    const auto polys = two_d ? read_polygons(zt, ztab, path, c) : std::vector<named_polygon>{};
    if (polys.empty()) {
      std::tie(zone.x_min, zone.x_max, zone.y_min, zone.y_max) = zt.rectangle(two_d);
    } else {
      if (zt.has("x") || zt.has("y")) zt.fail(zt.has("x") ? "x" : "y", "nothing beside a polygon (its extent is the polygon's)");
      zone.x_min = zone.y_min = std::numeric_limits<double>::infinity();
      zone.x_max = zone.y_max = -std::numeric_limits<double>::infinity();
      for (const auto& p : polys) {
        for (const auto& v : p.rings.outer) {
          zone.x_min = std::min(zone.x_min, v.x), zone.x_max = std::max(zone.x_max, v.x);
          zone.y_min = std::min(zone.y_min, v.y), zone.y_max = std::max(zone.y_max, v.y);
        }
        zone.polygons.push_back(p.rings);
      }
    }
    zone.area_ratio = zt.positive("area_ratio", ratio);
    zt.finish();
    zones.push_back(zone);
  }
  return zones;
}

/// A 2-D zone as polygons: its own, or its rectangle.
std::vector<geometry::holed_polygon> zone_polygons(const splitting_config::zone& z) {
  std::vector<geometry::holed_polygon> out;
  if (z.polygons.empty()) {
    out.emplace_back(geometry::polygon_rings{
        {{z.x_min, z.y_min}, {z.x_max, z.y_min}, {z.x_max, z.y_max}, {z.x_min, z.y_max}}, {}});
    return out;
  }
  for (const auto& r : z.polygons) out.emplace_back(r);
  return out;
}

}  // namespace

void read_splitting_table(const std::string& path, const toml::table& tab, case_config& c) {
  const bool two_d = c.dimension == 2;
  table_reader t(path, "splitting", tab);
  auto& sp = c.splitting;
  sp.enabled = true;
  sp.eta = t.positive("eta", 0.4);
  sp.alpha = t.positive("alpha", 0.9);
  sp.min_depth = read_nonneg(t, "min_depth", 1e-4);
  sp.area_ratio = t.positive("area_ratio", 0.9);
  if (auto k = t.text("reference")) {
    if (*k != "largest_initial" && *k != "lattice")
      t.fail("reference", "largest_initial or lattice, got '" + *k + "'");
    sp.reference = *k;
  }
  sp.velocity_ratio = t.positive("velocity_ratio", 1.0);
  if (sp.velocity_ratio < 1)
    t.fail("velocity_ratio", "a factor >= 1, got " + table_reader::fmt(sp.velocity_ratio));
  sp.zones = read_zones(t, tab, path, "splitting", sp.area_ratio, c);
  if (sp.zones.empty()) t.fail("zone", "at least one [[splitting.zone]]");
  t.finish();
}

void read_merging_table(const std::string& path, const toml::table& tab, case_config& c) {
  table_reader t(path, "merging", tab);
  auto& mg = c.merging;
  mg.enabled = true;
  mg.area_ratio = t.positive("area_ratio", 0.5);
  mg.zones = read_zones(t, tab, path, "merging", mg.area_ratio, c);
  for (std::size_t z = 0; z < mg.zones.size(); ++z)
    for (std::size_t k = 0; k < c.splitting.zones.size(); ++k) {
      const auto& zone = mg.zones[z];
      const auto& sz = c.splitting.zones[k];
      bool overlap = zone.x_min < sz.x_max && sz.x_min < zone.x_max && zone.y_min < sz.y_max && sz.y_min < zone.y_max;
      if (overlap && (!zone.polygons.empty() || !sz.polygons.empty())) {
        // Polygon zones whose boxes overlap: the area they share (touching is allowed).
        double shared = 0;
        for (const auto& a : zone_polygons(zone))
          for (const auto& b : zone_polygons(sz)) shared += geometry::intersection_area(a, b);
        overlap = shared > 0;
      }
      if (overlap)
        throw input_error(path + ": key 'merging.zone[" + std::to_string(z) + "]." +
                          (zone.polygons.empty() ? "x" : "polygon") +
                          "': expected a zone that does not overlap splitting.zone[" + std::to_string(k) +
                          "] (particles would be split and merged back)");
    }
  if (mg.zones.empty()) t.fail("zone", "at least one [[merging.zone]]");
  t.finish();
}

namespace {
/// `s` in lower case ("S6" → "s6").
std::string lower_case(std::string s) {
  for (auto& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

/// The gauges of a point file (`[[gauge]] file = ...`): a CSV with a header naming a `name` (or `gauge`) column
/// and `x`, `y` (or `x_m`, `y_m`) columns, one gauge per row; names are lower-cased ("S6" → "s6") and must then
/// be snake_case. `key` names the table in messages.
void read_gauge_file(const std::string& path, const std::string& key, const std::string& file, bool two_d,
                     const std::string& measured_suffix, case_config& c) {
  std::ifstream f(file);
  std::string line;
  if (!f || !std::getline(f, line)) throw input_error(path + ": key '" + key + ".file': cannot read '" + file + "'");
  std::vector<std::string> cols;
  {
    std::stringstream ss(line);
    std::string col;
    while (std::getline(ss, col, ',')) cols.push_back(col);
  }
  auto column = [&](std::initializer_list<const char*> names) -> std::size_t {
    for (const char* n : names)
      for (std::size_t k = 0; k < cols.size(); ++k)
        if (cols[k] == n) return k;
    std::string want;
    for (const char* n : names) want += (want.empty() ? "'" : " or '") + std::string(n) + "'";
    throw input_error(path + ": key '" + key + ".file': '" + file + "' has no column " + want + " in its header");
  };
  const std::size_t cn = column({"name", "gauge"}), cx = column({"x", "x_m"});
  const std::size_t cy = two_d ? column({"y", "y_m"}) : 0;
  std::size_t lineno = 1;
  while (std::getline(f, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    const std::string where = path + ": key '" + key + ".file': " + file + ":" + std::to_string(lineno) + ": ";
    if (cells.size() < cols.size()) throw input_error(where + "expected " + std::to_string(cols.size()) + " columns");
    gauge_config gc;
    gc.name = lower_case(cells[cn]);
    if (!snake_case(gc.name)) throw input_error(where + "the gauge name '" + cells[cn] + "' is not a snake_case name once lower-cased");
    char* end = nullptr;
    gc.x = std::strtod(cells[cx].c_str(), &end);
    const bool x_ok = end != cells[cx].c_str() && std::isfinite(gc.x);
    gc.y = two_d ? std::strtod(cells[cy].c_str(), &end) : 0.0;
    if (!x_ok || (two_d && (end == cells[cy].c_str() || !std::isfinite(gc.y))))
      throw input_error(where + "expected numbers in the x and y columns");
    gc.measured = gc.name + measured_suffix;
    gc.key = key + ".file (" + file + ":" + std::to_string(lineno) + ", gauge '" + gc.name + "')";
    c.gauges.push_back(gc);
  }
}

/// The gauges of a vector point file: one per point, named by its `name_field` (default "name") lower-cased.
void read_gauge_points(table_reader& t, const std::string& path, const std::string& key, case_config& c) {
  const auto name_field = t.text("name_field").value_or("name");
  const auto v = read_vector_keys(t, path, "file", vector::geometry_kind::points, c, name_field);
  t.finish();
  const std::string file = std::filesystem::path(v.path).filename().string();
  for (const auto& p : v.points) {
    gauge_config gc;
    gc.name = lower_case(p.geometry.name);
    const std::string where = file + " " + vector::feature_name(p);
    if (!snake_case(gc.name))
      throw input_error(path + ": key '" + key + ".file': " + where + ": the gauge name '" + p.geometry.name +
                        "' (field '" + name_field + "') is not a snake_case name once lower-cased");
    gc.x = p.geometry.at.x;
    gc.y = p.geometry.at.y;
    gc.measured = gc.name + "_m";
    gc.key = key + ".file (" + where + ", gauge '" + gc.name + "')";
    c.gauges.push_back(gc);
  }
}
}  // namespace

void read_gauge_tables(const std::string& path, const toml::array& arr, case_config& c) {
  const bool two_d = c.dimension == 2;
  for (std::size_t g = 0; g < arr.size(); ++g) {
    const std::string key = "gauge[" + std::to_string(g) + "]";
    table_reader t(path, key, *arr[g].as_table());
    if (t.has("file")) {
      for (const char* k : {"name", "x", "y", "measured"})
        if (t.has(k)) t.fail(k, "nothing beside file (the file gives every gauge's name and position)");
      const auto file = read_data_file(t, path, "file", "a CSV or vector file of gauge points");
      if (std::filesystem::path(file).extension() == ".csv") {
        for (const char* k : {"layer", "where", "name_field"})
          if (t.has(k)) t.fail(k, "nothing for a CSV file (it selects from a vector file)");
        t.finish();
        read_gauge_file(path, key, file, two_d, "_m", c);
        continue;
      }
      if (!two_d) t.fail("file", "a CSV file in a 1-D case (vector files are 2-D)");
      read_gauge_points(t, path, key, c);
      continue;
    }
    gauge_config gc;
    gc.name = t.text("name").value_or("");
    if (!snake_case(gc.name))
      t.fail("name", "a snake_case name (a-z, 0-9, _)");
    gc.x = t.required_number("x", "the gauge x in m");
    gc.y = two_d ? t.required_number("y", "the gauge y in m") : 0.0;
    gc.measured = t.text("measured").value_or(gc.name + "_m");
    gc.key = key;
    t.finish();
    c.gauges.push_back(gc);
  }
}

void read_probe_tables(const std::string& path, const toml::array& arr, case_config& c) {
  const bool two_d = c.dimension == 2;
  for (std::size_t k = 0; k < arr.size(); ++k) {
    table_reader t(path, "probe[" + std::to_string(k) + "]", *arr[k].as_table());
    probe_config pc;
    pc.name = t.text("name").value_or("");
    if (!snake_case(pc.name))
      t.fail("name", "a snake_case name (a-z, 0-9, _)");
    if (two_d) {
      std::tie(pc.x0, pc.y0) = read_point(t, "start");
      std::tie(pc.x1, pc.y1) = read_point(t, "end");
    } else {
      pc.x0 = t.required_number("start", "the start x in m");
      pc.x1 = t.required_number("end", "the end x in m");
    }
    pc.points = read_count(t, "points", 0, 2);
    if (pc.points < 2) t.fail("points", "an integer >= 2 (the key is missing)");
    if (pc.points > 100000) t.fail("points", "at most 100000 points");
    t.finish();
    for (std::size_t h = 0; h < c.probes.size(); ++h)
      if (c.probes[h].name == pc.name)
        throw input_error(path + ": key 'probe[" + std::to_string(k) + "].name': '" + pc.name + "' is used twice");
    c.probes.push_back(pc);
  }
}

}  // namespace swsph::systems::case_reader
