/// \file open_boundary_tables.cpp
/// The [[open_boundary]] tables and their series files.

#include "systems/setup/case_reader/tables.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>

namespace swsph::systems::case_reader {

namespace {

/// Reads an open-boundary series file: header "time" plus any of depth, velocity, discharge.
void read_series(table_reader& t, const std::string& file, open_boundary_config& ob) {
  std::ifstream f(file);
  if (!f) t.fail("series", "a readable CSV file, but '" + file + "' cannot be read");
  std::string line;
  std::vector<std::string> cols;
  std::size_t lineno = 0;
  while (cols.empty() && std::getline(f, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    std::string col;
    while (std::getline(ss, col, ',')) {
      col.erase(0, col.find_first_not_of(" \t\r"));
      col.erase(col.find_last_not_of(" \t\r") + 1);
      if (col != "time" && col != "depth" && col != "velocity" && col != "discharge")
        throw input_error(file + ":" + std::to_string(lineno) + ": unknown column '" + col +
                          "' (expected time, depth, velocity, discharge)");
      if (std::find(cols.begin(), cols.end(), col) != cols.end())
        throw input_error(file + ":" + std::to_string(lineno) + ": column '" + col + "' appears twice");
      cols.push_back(col);
    }
  }
  if (std::find(cols.begin(), cols.end(), "time") == cols.end())
    throw input_error(file + ": no 'time' column in the header line");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  while (std::getline(f, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::stringstream ss(line);
    std::string cell;
    std::size_t k = 0;
    double tv = nan, dv = nan, uv = nan, qv = nan;
    while (std::getline(ss, cell, ',')) {
      if (k >= cols.size())
        throw input_error(file + ":" + std::to_string(lineno) + ": more values than header columns");
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      if (end == cell.c_str() || !std::isfinite(v))
        throw input_error(file + ":" + std::to_string(lineno) + ": '" + cell + "' is not a number (column " +
                          cols[k] + ")");
      const auto& col = cols[k++];
      if (col == "time") tv = v;
      else if (col == "depth") dv = v;
      else if (col == "velocity") uv = v;
      else qv = v;
    }
    if (k != cols.size())
      throw input_error(file + ":" + std::to_string(lineno) + ": " + std::to_string(k) + " values, expected " +
                        std::to_string(cols.size()));
    if (!ob.times.empty() && !(tv > ob.times.back()))
      throw input_error(file + ":" + std::to_string(lineno) + ": times must increase");
    ob.times.push_back(tv);
    ob.depth.push_back(dv);
    ob.velocity.push_back(uv);
    ob.discharge.push_back(qv);
  }
  if (ob.times.empty()) throw input_error(file + ": no data rows");
}

/// One [[open_boundary]] table.
open_boundary_config read_open_boundary(table_reader& t, const std::string& name, const std::string& path,
                                        const case_config& c) {
  namespace fs = std::filesystem;
  open_boundary_config ob;
  ob.kind = t.text("kind").value_or("");
  if (ob.kind != "inflow" && ob.kind != "outflow") t.fail("kind", "\"inflow\" or \"outflow\"");
  std::tie(ob.x0, ob.y0) = read_point(t, "start");
  std::tie(ob.x1, ob.y1) = read_point(t, "end");
  std::tie(ob.nx, ob.ny) = read_point(t, "normal");
  const double len = std::hypot(ob.x1 - ob.x0, ob.y1 - ob.y0);
  if (!(len > 0)) t.fail("end", "an end point different from start");
  const double nl = std::hypot(ob.nx, ob.ny);
  if (!(nl > 0)) t.fail("normal", "a non-zero vector into the domain");
  ob.nx /= nl;
  ob.ny /= nl;
  if (std::abs((ob.x1 - ob.x0) * ob.nx + (ob.y1 - ob.y0) * ob.ny) > 1e-6 * len)
    t.fail("normal", "a vector perpendicular to the segment from start to end");
  ob.spacing = t.positive("spacing", c.fluid.front().spacing);
  ob.min_distance = t.positive("min_distance", 0.5 * ob.spacing);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto d = t.number("depth", "a depth in m"), u = t.number("velocity", "a normal velocity in m/s"),
       q = t.number("discharge", "a discharge per unit width in m²/s");
  auto file = t.text("series");
  t.finish();
  if (file) {
    if (d || u || q) t.fail("series", "either a series file or constant depth/velocity/discharge, not both");
    ob.series = (fs::path(path).parent_path() / *file).string();
    std::error_code ec;
    if (!fs::exists(ob.series, ec)) t.fail("series", "an existing file, but '" + ob.series + "' does not exist");
    const std::string where_key = path + ": key '" + name + ".series': ";
    try {
      read_series(t, ob.series, ob);
    } catch (const input_error& e) {
      throw input_error(where_key + e.what());
    }
    if (ob.times.front() > 0)
      throw input_error(where_key + ob.series + ": the series starts at t = " + table_reader::fmt(ob.times.front()) +
                        " s, after the start (t = 0)");
    if (ob.times.back() < c.t_end)
      throw input_error(where_key + ob.series + ": the series ends at t = " + table_reader::fmt(ob.times.back()) +
                        " s, before [time].end = " + table_reader::fmt(c.t_end) + " s");
  } else {
    ob.times = {0.0};
    ob.depth = {d.value_or(nan)};
    ob.velocity = {u.value_or(nan)};
    ob.discharge = {q.value_or(nan)};
  }
  const std::string where = ob.series.empty() ? "" : " (in '" + ob.series + "')";
  auto given = [](const std::vector<double>& v) { return std::any_of(v.begin(), v.end(), [](double x) { return !std::isnan(x); }); };
  auto complete = [](const std::vector<double>& v) { return std::none_of(v.begin(), v.end(), [](double x) { return std::isnan(x); }); };
  for (std::size_t r = 0; r < ob.times.size(); ++r) {
    if (!std::isnan(ob.depth[r]) && !(ob.depth[r] > 0)) t.fail("depth", "a depth > 0" + where);
    if (!std::isnan(ob.velocity[r]) && !(ob.velocity[r] > 0))
      t.fail("velocity", "a velocity > 0 (normal, into the domain)" + where);
    if (!std::isnan(ob.discharge[r]) && !(ob.discharge[r] > 0))
      t.fail("discharge", "a discharge > 0 (into the domain)" + where);
  }
  if (ob.kind == "inflow") {
    if (given(ob.velocity) == given(ob.discharge))
      t.fail("velocity", "an inflow needs exactly one of velocity and discharge" + where);
    if (!complete(given(ob.velocity) ? ob.velocity : ob.discharge))
      t.fail("velocity", "a value in every row of the series" + where);
    if (given(ob.depth) && !complete(ob.depth)) t.fail("depth", "a value in every row of the series" + where);
  } else {
    if (!complete(ob.depth)) t.fail("depth", "an outflow needs the depth it imposes" + where);
    if (given(ob.velocity) || given(ob.discharge))
      t.fail("velocity", "nothing at an outflow (it imposes the depth only)" + where);
  }
  const double ex = 1e-9 * std::max({1.0, c.x_max - c.x_min, c.y_max - c.y_min});
  for (auto [x, y] : {std::pair{ob.x0, ob.y0}, std::pair{ob.x1, ob.y1}})
    if (x < c.x_min - ex || x > c.x_max + ex || y < c.y_min - ex || y > c.y_max + ex)
      t.fail("start", "end points inside the [domain]");
  return ob;
}

}  // namespace

void read_open_boundary_tables(const std::string& path, const toml::array& arr, case_config& c) {
  const bool two_d = c.dimension == 2;
  if (!two_d) throw input_error(path + ": [[open_boundary]] needs dimension = 2");
  for (std::size_t k = 0; k < arr.size(); ++k) {
    const std::string name = "open_boundary[" + std::to_string(k) + "]";
    table_reader t(path, name, *arr[k].as_table());
    c.open_boundaries.push_back(read_open_boundary(t, name, path, c));
  }
}

}  // namespace swsph::systems::case_reader

namespace swsph::systems {

double open_boundary_config::length() const { return std::hypot(x1 - x0, y1 - y0); }

double open_boundary_config::at(const std::vector<double>& column, double t) const {
  if (times.size() == 1 || t <= times.front()) return column.front();
  if (t >= times.back()) return column.back();
  const auto it = std::upper_bound(times.begin(), times.end(), t);
  const std::size_t k = static_cast<std::size_t>(it - times.begin());
  const double f = (t - times[k - 1]) / (times[k] - times[k - 1]);
  return column[k - 1] + f * (column[k] - column[k - 1]);
}

}  // namespace swsph::systems
