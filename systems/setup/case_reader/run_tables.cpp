/// \file run_tables.cpp
/// The tables that set up the run: [case], [domain], [time], [physics], [numerics], [reference], [output].

#include "systems/setup/case_reader/tables.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "systems/kernels/kernels.hpp"

namespace swsph::systems::case_reader {

void read_case_table(const std::string& path, const toml::table& tab, case_config& c) {
  table_reader t(path, "case", tab);
  c.name = t.text("name").value_or("");
  if (c.name.empty()) t.fail("name", "a non-empty string");
  // It names the default output folder out/<name>: never a path that leaves it.
  const bool plain = c.name.size() <= 100 && c.name != "." && c.name != ".." &&
                     std::all_of(c.name.begin(), c.name.end(), [](char ch) {
                       return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.';
                     });
  if (!plain)
    t.fail("name", "a plain name of at most 100 letters, digits, '_', '-' or '.' (it names the output folder out/<name>), got '" +
                       c.name + "'");
  c.description = t.text("description").value_or("");
  auto dim = t.integer("dimension", "1 or 2");
  if (!dim) t.fail("dimension", "1 or 2 (the key is missing)");
  if (*dim != 1 && *dim != 2) t.fail("dimension", "1 or 2, got " + std::to_string(*dim));
  c.dimension = static_cast<int>(*dim);
  t.finish();
}

void read_domain_table(const std::string& path, const toml::table& tab, case_config& c) {
  const bool two_d = c.dimension == 2;
  table_reader t(path, "domain", tab);
  auto x = t.range("x");
  if (!x) t.fail("x", "an array [min, max] (the key is missing)");
  std::tie(c.x_min, c.x_max) = *x;
  if (two_d) {
    auto y = t.range("y");
    if (!y) t.fail("y", "an array [min, max] (the key is missing; dimension = 2)");
    std::tie(c.y_min, c.y_max) = *y;
  } else if (t.has("y")) {
    t.fail("y", "nothing in a 1-D case");
  }
  t.finish();
}

void read_time_table(const std::string& path, const toml::table& tab, case_config& c) {
  table_reader t(path, "time", tab);
  c.t_end = t.positive("end");
  c.output_interval = t.positive("output_interval", c.t_end);
  t.mark("output_times");
  if (auto* node = tab.get("output_times")) {
    auto* arr = node->as_array();
    if (!arr) t.fail("output_times", "an array of times in s");
    for (const auto& e : *arr) {
      auto d = e.value<double>();
      if (!d || !(*d > 0)) t.fail("output_times", "times > 0 in s (times after the end are not reached)");
      c.output_times.push_back(*d);
    }
  }
  t.finish();
}

void read_physics_table(const std::string& path, const toml::table& tab, case_config& c) {
  table_reader t(path, "physics", tab);
  c.gravity = t.positive("gravity", 9.81);
  c.water_density = t.positive("water_density", 1000.0);
  t.finish();
}

void read_numerics_table(const std::string& path, const toml::table& tab, case_config& c) {
  table_reader t(path, "numerics", tab);
  if (auto k = t.text("kernel")) {
    try {
      (void)kernel_from_name(*k);
    } catch (const std::invalid_argument& e) {
      t.fail("kernel", std::string("a kernel name: ") + e.what());
    }
    c.kernel = *k;
  }
  if (auto k = t.text("stabiliser")) {
    if (*k != "riemann" && *k != "lax_friedrichs" && *k != "artificial_viscosity")
      t.fail("stabiliser", "riemann, lax_friedrichs or artificial_viscosity, got '" + *k + "'");
    c.stabiliser = *k;
  }
  c.muscl = read_bool(t, tab, "muscl", true);
  if (auto k = t.text("riemann_weight")) {
    if (*k != "particle" && *k != "pair") t.fail("riemann_weight", "particle or pair, got '" + *k + "'");
    c.riemann_weight = *k;
  }
  c.viscosity_alpha = read_nonneg(t, "viscosity_alpha", 2.0);
  c.cfl = t.positive("cfl", 0.4);
  if (c.cfl > 1) t.fail("cfl", "a Courant number in (0, 1], got " + table_reader::fmt(c.cfl));
  c.dt_max = t.positive("dt_max", 10.0);
  c.fixed_step = read_bool(t, tab, "fixed_step", false);
  c.newton_tolerance = t.positive("newton_tolerance", 1e-3);
  c.newton_max_iterations = read_count(t, "newton_max_iterations", 50, 0);
  c.newton_every = read_count(t, "newton_every", 1, 1);
  c.h_over_dx = t.positive("h_over_dx", 1.2);
  c.friction_min_depth = t.positive("friction_min_depth", 1e-3);
  if (auto k = t.text("friction")) {
    if (*k != "implicit" && *k != "explicit") t.fail("friction", "implicit or explicit, got '" + *k + "'");
    c.friction = *k;
  }
  if (auto k = t.text("pressure")) {
    if (*k != "symmetric" && *k != "surface_gradient") t.fail("pressure", "symmetric or surface_gradient, got '" + *k + "'");
    c.pressure = *k;
  }
  c.surface_gradient_slope = t.positive("surface_gradient_slope", 0.01);
  if (t.has("fit_tolerance")) c.fit_tolerance = t.positive("fit_tolerance");
  c.sort_every = read_count(t, "sort_every", 20, 0);
  c.sort_displacement = read_nonneg(t, "sort_displacement", 0.5);
  c.sort_new_fraction = read_nonneg(t, "sort_new_fraction", 0.01);
  c.search_skin = t.positive("search_skin", 1.05);
  c.canonical_order = read_bool(t, tab, "canonical_order", false);
  if (c.search_skin < 1) t.fail("search_skin", "a factor >= 1, got " + table_reader::fmt(c.search_skin));
  // The h bounds (depth_newton/smoothing_length_cap.hpp): by default h follows the density law down to min_depth
  // = 1 mm, with no h_cap_factor unless given and a growth limit of 2; an h_cap_factor given without min_depth is
  // the fixed cap alone (the seed's depth floor, no growth bound unless given).
  const bool by_depth = tab.contains("min_depth") || !tab.contains("h_cap_factor");
  c.min_depth = by_depth ? t.positive("min_depth", 1e-3) : 0.0;
  c.h_cap_factor = by_depth && !tab.contains("h_cap_factor") ? 0.0 : t.positive("h_cap_factor", 4.0);
  if (c.h_cap_factor != 0 && c.h_cap_factor < 1)
    t.fail("h_cap_factor", "a factor >= 1, got " + table_reader::fmt(c.h_cap_factor));
  c.h_growth_limit = by_depth || tab.contains("h_growth_limit") ? t.positive("h_growth_limit", 2.0) : 0.0;
  if (c.h_growth_limit != 0 && c.h_growth_limit < 1)
    t.fail("h_growth_limit", "a factor >= 1, got " + table_reader::fmt(c.h_growth_limit));
  t.finish();
}

void read_mpi_table(const std::string& path, const toml::table& tab, case_config& c) {
  table_reader t(path, "mpi", tab);
  c.mpi.rebalance_every = read_count(t, "rebalance_every", 20, 0);
  c.mpi.rebalance_threshold = read_nonneg(t, "rebalance_threshold", 0.10);
  if (auto k = t.text("balance_by")) {
    if (*k != "particles" && *k != "neighbours") t.fail("balance_by", "particles or neighbours, got '" + *k + "'");
    c.mpi.balance_by = *k;
  }
  if (auto k = t.text("decomposition")) {
    if (*k != "hilbert" && *k != "bisection") t.fail("decomposition", "hilbert or bisection, got '" + *k + "'");
    c.mpi.decomposition = *k;
  }
  t.finish();
}

void read_reference_table(const std::string& path, const toml::table& tab, case_config& c) {
  namespace fs = std::filesystem;
  std::error_code ec;
  table_reader t(path, "reference", tab);
  auto& r = c.reference;
  r.type = t.text("type").value_or("none");
  if (r.type == "ritter" || r.type == "stoker") {
    r.dam = t.required_number("dam", "the dam position x0 in m");
    r.depth_left = t.positive("depth_left");
    r.depth_right = r.type == "stoker" ? t.positive("depth_right") : 0.0;
    if (r.depth_right > r.depth_left)
      t.fail("depth_right", "at most depth_left (" + table_reader::fmt(r.depth_left) + " m: Stoker's wet dam break runs "
             "from the deeper side), got " + table_reader::fmt(r.depth_right));
    r.min_depth = read_nonneg(t, "min_depth", 0.0);
  } else if (r.type == "lake_at_rest") {
    r.surface = t.required_number("surface", "the still surface elevation in m");
  } else if (r.type == "thacker") {
    std::tie(r.centre_x, r.centre_y) = read_point(t, "centre");
    r.radius = t.positive("radius");
    r.height = t.positive("height");
    r.amplitude = t.positive("amplitude");
  } else if (r.type == "gauges") {
    auto f = t.text("file");
    if (!f) t.fail("file", "a CSV file of measured gauge series (the key is missing)");
    r.file = (fs::path(path).parent_path() / *f).string();
    if (!fs::exists(r.file, ec)) t.fail("file", "an existing file, but '" + r.file + "' does not exist");
    r.arrival_depth = t.positive("arrival_depth", 0.005);
  } else if (r.type == "gauge_peaks") {
    r.file = read_data_file(t, path, "file", "a CSV of measured gauge maxima and arrival times");
    r.arrival_depth = t.positive("arrival_depth", 0.005);
  } else if (r.type == "uniform_flow" || r.type == "steady_flow") {
    if (r.type == "uniform_flow") {
      r.depth = t.positive("depth");
      r.velocity = t.required_number("velocity", "the normal-flow velocity in m/s");
    } else {
      r.discharge = t.positive("discharge");
      r.downstream_depth = t.positive("downstream_depth");
    }
    auto x = t.range("x");
    std::tie(r.x_min, r.x_max) = x ? *x : std::pair{c.x_min, c.x_max};
    r.after = read_nonneg(t, "after", 0.0);
  } else if (r.type == "weir_drain") {
    auto g = t.text("crest_gauge");
    if (!g) t.fail("crest_gauge", "the name of the [[gauge]] at the crest (the key is missing)");
    r.crest_gauge = *g;
    auto x = t.range("reservoir");
    if (!x) t.fail("reservoir", "the reservoir's stretch [x0, x1] in m, upstream of the crest (the key is missing)");
    std::tie(r.x_min, r.x_max) = *x;
    r.surface = t.required_number("surface", "the reservoir's still surface elevation at t = 0 in m");
    r.after = read_nonneg(t, "after", 0.0);
  } else if (r.type != "none") {
    t.fail("type", "none, ritter, stoker, lake_at_rest, thacker, gauges, gauge_peaks, uniform_flow, steady_flow or "
                   "weir_drain, got '" + r.type + "'");
  }
  t.finish();
}

void read_output_table(const std::string& path, const toml::table& tab, case_config& c) {
  const bool two_d = c.dimension == 2;
  table_reader t(path, "output", tab);
  auto& o = c.output;
  o.vtu = read_bool(t, tab, "vtu", true);
  o.walls = read_bool(t, tab, "walls", false);
  t.mark("vtu_times");
  if (auto* node = tab.get("vtu_times")) {
    auto* arr = node->as_array();
    if (!arr) t.fail("vtu_times", "an array of times in s");
    for (const auto& e : *arr) {
      auto d = e.value<double>();
      if (!d || !(*d >= 0)) t.fail("vtu_times", "times >= 0 in s");
      o.vtu_times.push_back(*d);
    }
  }
  t.mark("columns");
  if (auto* node = tab.get("columns")) {
    auto* arr = node->as_array();
    if (!arr) t.fail("columns", "an array of column names");
    o.columns.clear();
    for (const auto& e : *arr) {
      auto sname = e.value<std::string>();
      if (!sname) t.fail("columns", "an array of column names (strings)");
      o.columns.push_back(*sname);
    }
  }
  o.raster_cell = read_nonneg(t, "raster_cell", 0.0);
  if (o.raster_cell > 0 && !two_d) t.fail("raster_cell", "0 in a 1-D case (rasters are 2-D)");
  o.gauge_interval = read_nonneg(t, "gauge_interval", 0.0);
  o.flood_maps = read_bool(t, tab, "flood_maps", false);
  if (o.flood_maps && !two_d) t.fail("flood_maps", "false in a 1-D case (maps are 2-D)");
  o.map_format = t.text("map_format").value_or("geotiff");
  if (o.map_format != "geotiff" && o.map_format != "asc")
    t.fail("map_format", "\"geotiff\" or \"asc\", got '" + o.map_format + "'");
  o.map_interval = read_nonneg(t, "map_interval", 0.0);
  o.map_arrival_depth = t.positive("map_arrival_depth", 0.01);
  if (t.has("map_origin") || t.has("map_cell") || t.has("map_size")) {
    std::tie(o.map_x0, o.map_y0) = read_point(t, "map_origin");
    o.map_cell = t.positive("map_cell");
    auto size = t.numbers("map_size", 2);
    if (!size || !((*size)[0] >= 1 && (*size)[1] >= 1 && (*size)[0] <= 1e5 && (*size)[1] <= 1e5) ||
        (*size)[0] != std::floor((*size)[0]) || (*size)[1] != std::floor((*size)[1]))
      t.fail("map_size", "[nx, ny], whole numbers of cells from 1 to 100000 (with map_origin and map_cell)");
    o.map_nx = static_cast<int>((*size)[0]);
    o.map_ny = static_cast<int>((*size)[1]);
  }
  o.gauge_columns = read_strings(t, tab, "gauge_columns", "fluid column names");
  for (std::size_t k = 0; k < o.gauge_columns.size(); ++k) {
    if (o.gauge_columns[k] == "depth")
      t.fail("gauge_columns", "columns other than depth (every gauge writes <gauge>_depth already)");
    for (std::size_t j = 0; j < k; ++j)
      if (o.gauge_columns[j] == o.gauge_columns[k])
        t.fail("gauge_columns", "each column once, but '" + o.gauge_columns[k] + "' is listed twice");
  }
  t.finish();
}

}  // namespace swsph::systems::case_reader
