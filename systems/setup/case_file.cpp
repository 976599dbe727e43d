/// \file case_file.cpp
/// Strict case-file reader.

#include "systems/setup/case_file.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <tuple>
#include <toml++/toml.h>

#include "engine/error.hpp"
#include "systems/kernels/kernels.hpp"

namespace swsph::systems {

namespace {

using engine::input_error;

/// Reads one table, remembering which keys were used so leftovers are reported as unknown.
class table_reader {
 public:
  table_reader(const std::string& file, std::string prefix, const toml::table& t)
      : file_(file), prefix_(std::move(prefix)), table_(t) {}

  std::string key(const std::string& k) const { return prefix_.empty() ? k : prefix_ + "." + k; }
  [[noreturn]] void fail(const std::string& k, const std::string& expected) const {
    throw input_error(file_ + ": key '" + key(k) + "': expected " + expected);
  }
  bool has(const std::string& k) const { return table_.contains(k); }
  /// Marks a key as known (read elsewhere).
  void mark(const std::string& k) { used_.insert(k); }
  /// An array of exactly `count` finite numbers.
  std::optional<std::vector<double>> numbers(const std::string& k, std::size_t count) {
    used_.insert(k);
    auto node = table_.get(k);
    if (!node) return std::nullopt;
    const std::string what = "an array of " + std::to_string(count) + " numbers";
    auto* arr = node->as_array();
    if (!arr || arr->size() != count) fail(k, what);
    std::vector<double> out;
    for (const auto& e : *arr) {
      auto d = e.value<double>();
      if (!d || !std::isfinite(*d)) fail(k, what);
      out.push_back(*d);
    }
    return out;
  }

  std::optional<double> number(const std::string& k, const std::string& expected = "a number") {
    used_.insert(k);
    auto node = table_.get(k);
    if (!node) return std::nullopt;
    double v;
    if (auto d = node->value_exact<double>()) v = *d;
    else if (auto i = node->value_exact<std::int64_t>()) v = static_cast<double>(*i);
    else fail(k, expected + ", got " + type_name(*node));
    if (!std::isfinite(v)) fail(k, expected + ", got a non-finite value");
    return v;
  }
  double required_number(const std::string& k, const std::string& expected) {
    auto v = number(k, expected);
    if (!v) fail(k, expected + " (the key is missing)");
    return *v;
  }
  double positive(const std::string& k, std::optional<double> fallback = std::nullopt) {
    auto v = number(k, "a number > 0");
    if (!v) {
      if (fallback) return *fallback;
      fail(k, "a number > 0 (the key is missing)");
    }
    if (!(*v > 0)) fail(k, "a number > 0, got " + fmt(*v));
    return *v;
  }
  std::optional<std::int64_t> integer(const std::string& k, const std::string& expected) {
    used_.insert(k);
    auto node = table_.get(k);
    if (!node) return std::nullopt;
    auto i = node->value_exact<std::int64_t>();
    if (!i) fail(k, expected + ", got " + type_name(*node));
    return *i;
  }
  std::optional<std::string> text(const std::string& k) {
    used_.insert(k);
    auto node = table_.get(k);
    if (!node) return std::nullopt;
    auto s = node->value_exact<std::string>();
    if (!s) fail(k, "a string, got " + type_name(*node));
    return *s;
  }
  /// A rectangle from the required keys x = [min, max] and, in 2-D, y = [min, max] (y spans [-1, 1] in 1-D):
  /// (x_min, x_max, y_min, y_max).
  std::tuple<double, double, double, double> rectangle(bool two_d) {
    auto x = range("x");
    if (!x) fail("x", "an array [min, max] (the key is missing)");
    std::pair<double, double> y{-1, 1};
    if (two_d) {
      auto yr = range("y");
      if (!yr) fail("y", "an array [min, max] (the key is missing)");
      y = *yr;
    }
    return {x->first, x->second, y.first, y.second};
  }

  /// A two-number array [a, b] with a < b (or a <= b if `allow_equal`).
  std::optional<std::pair<double, double>> range(const std::string& k, bool allow_equal = false) {
    used_.insert(k);
    auto node = table_.get(k);
    if (!node) return std::nullopt;
    const std::string what = allow_equal ? "an array [min, max] of two numbers with min <= max"
                                         : "an array [min, max] of two numbers with min < max";
    auto* arr = node->as_array();
    if (!arr || arr->size() != 2) fail(k, what);
    double v[2];
    for (int i = 0; i < 2; ++i) {
      const auto& e = (*arr)[static_cast<std::size_t>(i)];
      if (auto d = e.value_exact<double>()) v[i] = *d;
      else if (auto n = e.value_exact<std::int64_t>()) v[i] = static_cast<double>(*n);
      else fail(k, what);
      if (!std::isfinite(v[i])) fail(k, what);
    }
    if (allow_equal ? v[0] > v[1] : v[0] >= v[1]) fail(k, what + ", got [" + fmt(v[0]) + ", " + fmt(v[1]) + "]");
    return std::pair{v[0], v[1]};
  }
  /// Rejects keys that were never asked for.
  void finish() const {
    for (const auto& [k, v] : table_)
      if (!used_.count(std::string(k.str())))
        throw input_error(file_ + ": unknown key '" + key(std::string(k.str())) + "'");
  }

  static std::string fmt(double v) {
    std::ostringstream os;
    os << v;
    return os.str();
  }
  static std::string type_name(const toml::node& n) {
    switch (n.type()) {
      case toml::node_type::string: return "a string";
      case toml::node_type::integer: return "an integer";
      case toml::node_type::floating_point: return "a number";
      case toml::node_type::boolean: return "a boolean";
      case toml::node_type::array: return "an array";
      case toml::node_type::table: return "a table";
      default: return "a date/time";
    }
  }

 private:
  const std::string& file_;
  std::string prefix_;
  const toml::table& table_;
  std::set<std::string> used_;
};

/// Applies one "a.b.c=value" override to the parsed document.
void apply_override(toml::table& root, const std::string& file, const std::string& ov) {
  const auto eq = ov.find('=');
  if (eq == std::string::npos || eq == 0)
    throw input_error("--set '" + ov + "': expected table.key=value");
  const std::string path = ov.substr(0, eq), text = ov.substr(eq + 1);
  toml::table* table = &root;
  std::size_t start = 0;
  for (;;) {
    const auto dot = path.find('.', start);
    if (dot == std::string::npos) break;
    std::string part = path.substr(start, dot - start);
    // "fluid[1]" addresses one table of an array of tables; "fluid" alone means every one of them is not
    // supported (ambiguous): the index is required there.
    std::optional<std::size_t> index;
    if (const auto lb = part.find('['); lb != std::string::npos && part.back() == ']') {
      const std::string num = part.substr(lb + 1, part.size() - lb - 2);
      if (num.empty() || num.find_first_not_of("0123456789") != std::string::npos)
        throw input_error("--set '" + ov + "': bad index in '" + part + "'");
      index = std::stoul(num);
      part = part.substr(0, lb);
    }
    auto* sub = table->get(part);
    if (!sub) {
      if (index) throw input_error(file + ": --set '" + ov + "': there is no [[" + part + "]] table");
      table->insert(part, toml::table{});
      sub = table->get(part);
    }
    if (index) {
      auto* arr = sub->as_array();
      if (!arr || !arr->is_array_of_tables() || *index >= arr->size())
        throw input_error(file + ": --set '" + ov + "': no table " + part + "[" + std::to_string(*index) + "]");
      sub = arr->get(*index);
    }
    if (!sub->is_table())
      throw input_error(file + ": --set '" + ov + "': '" + part + "' is not a table (use " + part +
                        "[N] for one of several [[" + part + "]] tables)");
    table = sub->as_table();
    start = dot + 1;
  }
  const std::string leaf = path.substr(start);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + text);
  } catch (const toml::parse_error&) {
    parsed.insert("v", text);  // not TOML: a bare string such as lax_friedrichs
  }
  table->insert_or_assign(leaf, *parsed.get("v"));
}

}  // namespace

namespace {

/// Reads the numbers of a surface specification: a number or an array of `want` numbers.
std::vector<double> read_surface(table_reader& t, const toml::table& tab, std::size_t want) {
  t.mark("surface");
  auto* node = tab.get("surface");
  if (!node) return {};
  if (auto d = node->value<double>()) {
    if (!std::isfinite(*d)) t.fail("surface", "a finite surface elevation");
    return {*d};
  }
  auto v = t.numbers("surface", want);
  return *v;
}

bool read_bool(table_reader& t, const toml::table& tab, const std::string& k, bool fallback) {
  t.mark(k);
  auto* node = tab.get(k);
  if (!node) return fallback;
  auto b = node->value_exact<bool>();
  if (!b) t.fail(k, "true or false, got " + table_reader::type_name(*node));
  return *b;
}

int read_count(table_reader& t, const std::string& k, int fallback, int min) {
  auto v = t.integer(k, "an integer >= " + std::to_string(min));
  if (!v) return fallback;
  const std::int64_t max = 1'000'000'000;
  if (*v < min || *v > max)
    t.fail(k, "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "], got " + std::to_string(*v));
  return static_cast<int>(*v);
}

double read_nonneg(table_reader& t, const std::string& k, double fallback) {
  auto v = t.number(k, "a number >= 0");
  if (!v) return fallback;
  if (*v < 0) t.fail(k, "a number >= 0, got " + table_reader::fmt(*v));
  return *v;
}

std::pair<double, double> read_point(table_reader& t, const std::string& k) {
  auto v = t.numbers(k, 2);
  if (!v) t.fail(k, "an array [x, y] (the key is missing)");
  return {(*v)[0], (*v)[1]};
}

/// A snake_case name (a-z, 0-9, _), as gauges, probes and plug-ins are named.
bool snake_case(const std::string& s) {
  return !s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") == std::string::npos;
}

/// An array of strings (`what` names its elements in messages).
std::vector<std::string> read_strings(table_reader& t, const toml::table& tab, const std::string& k,
                                      const std::string& what) {
  t.mark(k);
  std::vector<std::string> out;
  auto* node = tab.get(k);
  if (!node) return out;
  auto* arr = node->as_array();
  if (!arr) t.fail(k, "an array of " + what + " (strings), got " + table_reader::type_name(*node));
  for (const auto& e : *arr) {
    auto s = e.value_exact<std::string>();
    if (!s) t.fail(k, "an array of " + what + " (strings)");
    out.push_back(*s);
  }
  return out;
}

/// `plugins = [...]` and the [plugin.<name>] tables: names are snake_case and unique, every table belongs to
/// an enabled plug-in, and values become parameters (which keys each plug-in accepts is checked later,
/// against the registry).
void read_plugins(table_reader& top, const toml::table& root, const std::string& path, case_config& c) {
  c.plugins = read_strings(top, root, "plugins", "plug-in names");
  for (std::size_t k = 0; k < c.plugins.size(); ++k) {
    const auto& name = c.plugins[k];
    if (!snake_case(name)) top.fail("plugins", "snake_case plug-in names (a-z, 0-9, _), got '" + name + "'");
    for (std::size_t j = 0; j < k; ++j)
      if (c.plugins[j] == name) top.fail("plugins", "each plug-in once, but '" + name + "' is listed twice");
    c.plugin_parameters[name].set_source(path, "plugin." + name + ".");
  }
  top.mark("plugin");
  auto* node = root.get("plugin");
  if (!node) return;
  auto* tab = node->as_table();
  if (!tab) top.fail("plugin", "[plugin.<name>] tables");
  for (const auto& [key, sub] : *tab) {
    const std::string name(key.str());
    const std::string where = path + ": key 'plugin." + name + "'";
    auto* pt = sub.as_table();
    if (!pt) throw input_error(where + ": expected a table [plugin." + name + "]");
    auto it = c.plugin_parameters.find(name);
    if (it == c.plugin_parameters.end())
      throw input_error(where + ": plug-in '" + name + "' is not enabled (add it to plugins = [...])");
    auto& p = it->second;
    for (const auto& [vkey, v] : *pt) {
      const std::string k(vkey.str());
      if (auto b = v.value_exact<bool>()) {
        p.set(k, *b);
      } else if (auto i = v.value_exact<std::int64_t>()) {
        p.set(k, *i);
      } else if (auto d = v.value_exact<double>()) {
        if (!std::isfinite(*d)) p.fail(k, "a finite number");
        p.set(k, *d);
      } else if (auto s = v.value_exact<std::string>()) {
        p.set(k, *s);
      } else if (auto* arr = v.as_array()) {
        std::vector<double> nums;
        for (const auto& e : *arr) {
          auto x = e.value<double>();
          if (!x || !std::isfinite(*x)) p.fail(k, "an array of finite numbers");
          nums.push_back(*x);
        }
        p.set(k, std::move(nums));
      } else {
        p.fail(k, "true or false, a number, a string or an array of numbers, got " + table_reader::type_name(v));
      }
    }
  }
}

/// A polyline wall: points = [[x, y], ...], fluid_side = "left" | "right" (of the direction of travel),
/// closed (bool), spacing, extend_start / extend_end (open ends). Each segment gets its normal towards the
/// fluid; at every interior vertex whose corner is concave seen from the fluid (interior angle <= 180 deg,
/// i.e. the next segment turns towards the fluid) both segments get one extra particle beyond the vertex
/// (scheme.md §4 corner markers).
void read_polyline(table_reader& t, const toml::table& tab, case_config& c) {
  t.mark("polyline");
  auto* arr = tab.get("polyline")->as_array();
  if (!arr || arr->size() < 2) t.fail("polyline", "an array of at least two [x, y] points");
  std::vector<std::pair<double, double>> pts;
  for (const auto& e : *arr) {
    auto* p = e.as_array();
    auto x = p && p->size() == 2 ? (*p)[0].value<double>() : std::nullopt;
    auto y = p && p->size() == 2 ? (*p)[1].value<double>() : std::nullopt;
    if (!x || !y || !std::isfinite(*x) || !std::isfinite(*y)) t.fail("polyline", "an array of [x, y] points");
    pts.emplace_back(*x, *y);
  }
  const std::string side = t.text("fluid_side").value_or("");
  if (side != "left" && side != "right") t.fail("fluid_side", "\"left\" or \"right\" of the direction of travel");
  const bool closed = read_bool(t, tab, "closed", false);
  const double spacing = t.positive("spacing", 0.5 * c.fluid.front().spacing);
  const bool ext_start = read_bool(t, tab, "extend_start", false);
  const bool ext_end = read_bool(t, tab, "extend_end", false);
  t.finish();
  if (closed && pts.size() < 3) t.fail("polyline", "at least three points for a closed polyline");
  const std::size_t nseg = closed ? pts.size() : pts.size() - 1;
  const double sgn = side == "left" ? 1.0 : -1.0;
  std::vector<wall_segment> segs;
  for (std::size_t k = 0; k < nseg; ++k) {
    const auto [x0, y0] = pts[k];
    const auto [x1, y1] = pts[(k + 1) % pts.size()];
    const double len = std::hypot(x1 - x0, y1 - y0);
    if (!(len > 0)) t.fail("polyline", "distinct consecutive points (point " + std::to_string(k + 1) + " repeats)");
    wall_segment s;
    s.x0 = x0;
    s.y0 = y0;
    s.x1 = x1;
    s.y1 = y1;
    s.nx = -sgn * (y1 - y0) / len;  // left normal of the direction (-ty, tx)
    s.ny = sgn * (x1 - x0) / len;
    s.spacing = spacing;
    segs.push_back(s);
  }
  for (std::size_t k = 0; k < nseg; ++k) {
    const bool has_next = closed || k + 1 < nseg;
    if (!has_next) continue;
    auto& a = segs[k];
    auto& b = segs[(k + 1) % nseg];
    const double tbx = b.x1 - b.x0, tby = b.y1 - b.y0;
    if (a.nx * tbx + a.ny * tby > 1e-12 * std::hypot(tbx, tby)) {
      a.extend_end = true;
      b.extend_start = true;
    }
  }
  if (!closed) {
    segs.front().extend_start = segs.front().extend_start || ext_start;
    segs.back().extend_end = segs.back().extend_end || ext_end;
  }
  for (auto& s : segs) c.walls.push_back(s);
}

/// The [[<table>.zone]] rectangles of [splitting] / [merging] (x, y, area_ratio defaulting to `ratio`).
std::vector<splitting_config::zone> read_zones(table_reader& t, const toml::table& tab, const std::string& path,
                                               const std::string& table, double ratio, bool two_d) {
  std::vector<splitting_config::zone> zones;
  t.mark("zone");
  auto* node = tab.get("zone");
  if (!node) return zones;
  auto* arr = node->as_array();
  if (!arr || !arr->is_array_of_tables()) t.fail("zone", "[[" + table + ".zone]] tables");
  for (std::size_t z = 0; z < arr->size(); ++z) {
    table_reader zt(path, table + ".zone[" + std::to_string(z) + "]", *(*arr)[z].as_table());
    splitting_config::zone zone{};
    std::tie(zone.x_min, zone.x_max, zone.y_min, zone.y_max) = zt.rectangle(two_d);
    zone.area_ratio = zt.positive("area_ratio", ratio);
    zt.finish();
    zones.push_back(zone);
  }
  return zones;
}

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

double open_boundary_config::length() const { return std::hypot(x1 - x0, y1 - y0); }

double open_boundary_config::at(const std::vector<double>& column, double t) const {
  if (times.size() == 1 || t <= times.front()) return column.front();
  if (t >= times.back()) return column.back();
  const auto it = std::upper_bound(times.begin(), times.end(), t);
  const std::size_t k = static_cast<std::size_t>(it - times.begin());
  const double f = (t - times[k - 1]) / (times[k] - times[k - 1]);
  return column[k - 1] + f * (column[k] - column[k - 1]);
}

case_config load_case(const std::string& path, const std::vector<std::string>& overrides) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw input_error("case file '" + path + "' does not exist");
  if (fs::is_directory(path, ec)) throw input_error("case file '" + path + "' is a directory, not a case.toml");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw input_error("case file '" + path + "' cannot be read");
  std::stringstream text;
  text << f.rdbuf();
  return load_case_text(text.str(), path, overrides);
}

case_config load_case_text(const std::string& source, const std::string& path,
                           const std::vector<std::string>& overrides) {
  namespace fs = std::filesystem;
  std::error_code ec;
  toml::table root;
  try {
    root = toml::parse(source, path);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << path << ":" << e.source().begin.line << ":" << e.source().begin.column << ": TOML syntax error: "
       << e.description();
    throw input_error(os.str());
  }
  for (const auto& ov : overrides) apply_override(root, path, ov);

  case_config c;
  c.path = path;
  c.source = source;
  c.overrides = overrides;
  table_reader top(path, "", root);
  auto section = [&](const std::string& name, bool required) -> const toml::table* {
    top.mark(name);
    auto* node = root.get(name);
    if (!node) {
      if (required) throw input_error(path + ": missing table [" + name + "]");
      return nullptr;
    }
    if (!node->is_table()) throw input_error(path + ": '" + name + "' must be a table [" + name + "]");
    return node->as_table();
  };
  auto table_array = [&](const std::string& name) -> const toml::array* {
    top.mark(name);
    auto* node = root.get(name);
    if (!node) return nullptr;
    auto* arr = node->as_array();
    if (!arr || !arr->is_array_of_tables())
      throw input_error(path + ": '" + name + "' must be one or more [[" + name + "]] tables");
    return arr;
  };

  {
    table_reader t(path, "case", *section("case", true));
    c.name = t.text("name").value_or("");
    if (c.name.empty()) t.fail("name", "a non-empty string");
    c.description = t.text("description").value_or("");
    auto dim = t.integer("dimension", "1 or 2");
    if (!dim) t.fail("dimension", "1 or 2 (the key is missing)");
    if (*dim != 1 && *dim != 2) t.fail("dimension", "1 or 2, got " + std::to_string(*dim));
    c.dimension = static_cast<int>(*dim);
    t.finish();
  }
  const bool two_d = c.dimension == 2;
  {
    table_reader t(path, "domain", *section("domain", true));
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
  {
    const auto* tab = section("time", true);
    table_reader t(path, "time", *tab);
    c.t_end = t.positive("end");
    c.output_interval = t.positive("output_interval", c.t_end);
    t.mark("output_times");
    if (auto* node = tab->get("output_times")) {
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
  if (auto* n = section("physics", false)) {
    table_reader t(path, "physics", *n);
    c.gravity = t.positive("gravity", 9.81);
    c.water_density = t.positive("water_density", 1000.0);
    t.finish();
  }
  if (auto* n = section("numerics", false)) {
    table_reader t(path, "numerics", *n);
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
    c.muscl = read_bool(t, *n, "muscl", true);
    c.viscosity_alpha = read_nonneg(t, "viscosity_alpha", 2.0);
    c.cfl = t.positive("cfl", 0.4);
    if (c.cfl > 1) t.fail("cfl", "a Courant number in (0, 1], got " + table_reader::fmt(c.cfl));
    c.dt_max = t.positive("dt_max", 10.0);
    c.fixed_step = read_bool(t, *n, "fixed_step", false);
    c.newton_tolerance = t.positive("newton_tolerance", 1e-3);
    c.newton_max_iterations = read_count(t, "newton_max_iterations", 50, 0);
    c.newton_every = read_count(t, "newton_every", 1, 1);
    c.h_over_dx = t.positive("h_over_dx", 1.2);
    c.friction_min_depth = t.positive("friction_min_depth", 1e-3);
    c.sort_every = read_count(t, "sort_every", 20, 0);
    c.sort_displacement = read_nonneg(t, "sort_displacement", 0.5);
    c.sort_new_fraction = read_nonneg(t, "sort_new_fraction", 0.01);
    c.search_skin = t.positive("search_skin", 1.1);
    if (c.search_skin < 1) t.fail("search_skin", "a factor >= 1, got " + table_reader::fmt(c.search_skin));
    c.h_cap_factor = t.positive("h_cap_factor", 4.0);
    if (c.h_cap_factor < 1) t.fail("h_cap_factor", "a factor >= 1, got " + table_reader::fmt(c.h_cap_factor));
    t.finish();
  }
  {
    auto* arr = table_array("fluid");
    if (!arr || arr->empty()) throw input_error(path + ": missing [[fluid]] blocks");
    for (std::size_t b = 0; b < arr->size(); ++b) {
      const auto& tab = *(*arr)[b].as_table();
      table_reader t(path, "fluid[" + std::to_string(b) + "]", tab);
      fluid_block f;
      auto x = t.range("x");
      if (!x) t.fail("x", "an array [min, max] (the key is missing)");
      std::tie(f.x_min, f.x_max) = *x;
      if (two_d) {
        auto y = t.range("y");
        if (!y) t.fail("y", "an array [min, max] (the key is missing; dimension = 2)");
        std::tie(f.y_min, f.y_max) = *y;
      } else if (t.has("y")) {
        t.fail("y", "nothing in a 1-D case");
      }
      f.spacing = t.positive("spacing");
      f.depth = t.number("depth", "a depth in m (>= 0)");
      f.surface = read_surface(t, tab, two_d ? 4 : 2);
      if (f.depth && !f.surface.empty()) t.fail("depth", "either depth or surface, not both");
      if (!f.depth && f.surface.empty()) t.fail("depth", "a depth (or a surface elevation) (both keys are missing)");
      if (f.depth && *f.depth < 0) t.fail("depth", "a depth >= 0, got " + table_reader::fmt(*f.depth));
      if (auto vel = t.numbers("velocity", static_cast<std::size_t>(c.dimension))) {
        f.u = (*vel)[0];
        f.v = two_d ? (*vel)[1] : 0.0;
      }
      t.finish();
      const double eps = 1e-9 * std::max(1.0, std::abs(c.x_max - c.x_min));
      if (f.x_min < c.x_min - eps || f.x_max > c.x_max + eps ||
          (two_d && (f.y_min < c.y_min - eps || f.y_max > c.y_max + eps)))
        throw input_error(path + ": fluid[" + std::to_string(b) + "] lies (partly) outside the [domain]");
      c.fluid.push_back(f);
    }
  }
  if (auto* arr = table_array("wall")) {
    for (std::size_t w = 0; w < arr->size(); ++w) {
      const auto& tab = *(*arr)[w].as_table();
      table_reader t(path, "wall[" + std::to_string(w) + "]", tab);
      if (two_d && tab.contains("polyline")) {
        read_polyline(t, tab, c);
        continue;
      }
      wall_segment s;
      if (two_d) {
        std::tie(s.x0, s.y0) = read_point(t, "start");
        std::tie(s.x1, s.y1) = read_point(t, "end");
        std::tie(s.nx, s.ny) = read_point(t, "normal");
        s.extend_start = read_bool(t, tab, "extend_start", false);
        s.extend_end = read_bool(t, tab, "extend_end", false);
        const double len = std::hypot(s.x1 - s.x0, s.y1 - s.y0);
        if (!(len > 0)) t.fail("end", "an end point different from start");
      } else {
        auto x = t.number("x", "a wall position in m");
        if (!x) t.fail("x", "a wall position in m (the key is missing)");
        s.x0 = s.x1 = *x;
        auto nrm = t.number("normal", "+1 or -1");
        if (!nrm || (*nrm != 1 && *nrm != -1)) t.fail("normal", "+1 or -1 (the side the fluid is on)");
        s.nx = *nrm;
      }
      const double nl = std::hypot(s.nx, s.ny);
      if (!(nl > 0)) t.fail("normal", "a non-zero vector");
      s.nx /= nl;
      s.ny /= nl;
      s.spacing = t.positive("spacing", 0.5 * c.fluid.front().spacing);
      t.finish();
      c.walls.push_back(s);
    }
  }
  if (auto* tab = section("bed", false)) {
    table_reader t(path, "bed", *tab);
    bed_config b;
    b.profile = t.text("profile").value_or("");
    if (b.profile != "flat" && b.profile != "plane" && b.profile != "blocks" && b.profile != "cosine_hump" &&
        b.profile != "paraboloid" && b.profile != "file")
      t.fail("profile", "flat, plane, blocks, cosine_hump, paraboloid or file, got '" + b.profile + "'");
    b.h_over_dx = t.positive("h_over_dx", 1.2);
    b.manning = read_nonneg(t, "manning", 0.0);
    if (b.profile == "file") {
      auto f = t.text("file");
      if (!f) t.fail("file", "a CSV file name (the key is missing)");
      b.file = (fs::path(path).parent_path() / *f).string();
      if (!fs::exists(b.file, ec)) t.fail("file", "an existing file, but '" + b.file + "' does not exist");
    } else {
      b.spacing = b.profile == "flat" ? t.positive("spacing", c.fluid.empty() ? 1.0 : c.fluid.front().spacing)
                                      : t.positive("spacing");
      const double margin = 2 * b.spacing;
      auto x = t.range("x");
      std::tie(b.x_min, b.x_max) = x ? *x : std::pair{c.x_min - margin, c.x_max + margin};
      if (two_d) {
        auto y = t.range("y");
        std::tie(b.y_min, b.y_max) = y ? *y : std::pair{c.y_min - margin, c.y_max + margin};
      }
    }
    if (b.profile == "flat") {
      b.elevation = t.number("elevation", "an elevation in m").value_or(0.0);
      b.particles = read_bool(t, *tab, "particles", false);
    }
    if (b.profile == "blocks") {
      b.elevation = t.number("elevation", "the base elevation in m").value_or(0.0);
      t.mark("block");
      auto* node = tab->get("block");
      auto* arr = node ? node->as_array() : nullptr;
      if (!arr || !arr->is_array_of_tables() || arr->empty()) t.fail("block", "one or more [[bed.block]] tables");
      for (std::size_t k = 0; k < arr->size(); ++k) {
        table_reader bt(path, "bed.block[" + std::to_string(k) + "]", *(*arr)[k].as_table());
        bed_config::block blk{};
        std::tie(blk.x_min, blk.x_max, blk.y_min, blk.y_max) = bt.rectangle(two_d);
        blk.height = bt.positive("height");
        bt.finish();
        b.blocks.push_back(blk);
      }
    }
    if (b.profile == "plane") {
      b.elevation = t.number("elevation", "the elevation at x = y = 0 in m").value_or(0.0);
      if (two_d) {
        auto sl = t.numbers("slope", 2);
        if (!sl) t.fail("slope", "an array [db/dx, db/dy] (the key is missing)");
        b.slope_x = (*sl)[0];
        b.slope_y = (*sl)[1];
      } else {
        b.slope_x = t.required_number("slope", "the slope db/dx");
      }
    }
    if (b.profile == "cosine_hump") {
      b.centre_x = t.required_number("centre", "the hump centre x in m");
      b.width = t.positive("width");
      b.height = t.required_number("height", "the hump height in m");
    }
    if (b.profile == "paraboloid") {
      std::tie(b.centre_x, b.centre_y) = two_d ? read_point(t, "centre")
                                               : std::pair{t.required_number("centre", "the centre x in m"), 0.0};
      b.radius = t.positive("radius");
      b.height = t.required_number("height", "z0 in m");
    }
    t.finish();
    c.bed = b;
  }
  if (auto* tab = section("reference", false)) {
    table_reader t(path, "reference", *tab);
    auto& r = c.reference;
    r.type = t.text("type").value_or("none");
    if (r.type == "ritter" || r.type == "stoker") {
      r.dam = t.required_number("dam", "the dam position x0 in m");
      r.depth_left = t.positive("depth_left");
      r.depth_right = r.type == "stoker" ? t.positive("depth_right") : 0.0;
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
    } else if (r.type != "none") {
      t.fail("type", "none, ritter, stoker, lake_at_rest, thacker, gauges, uniform_flow or steady_flow, got '" +
                         r.type + "'");
    }
    t.finish();
  }
  if (auto* tab = section("output", false)) {
    table_reader t(path, "output", *tab);
    auto& o = c.output;
    o.vtu = read_bool(t, *tab, "vtu", true);
    o.walls = read_bool(t, *tab, "walls", false);
    t.mark("vtu_times");
    if (auto* node = tab->get("vtu_times")) {
      auto* arr = node->as_array();
      if (!arr) t.fail("vtu_times", "an array of times in s");
      for (const auto& e : *arr) {
        auto d = e.value<double>();
        if (!d || !(*d >= 0)) t.fail("vtu_times", "times >= 0 in s");
        o.vtu_times.push_back(*d);
      }
    }
    t.mark("columns");
    if (auto* node = tab->get("columns")) {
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
    o.gauge_columns = read_strings(t, *tab, "gauge_columns", "fluid column names");
    for (std::size_t k = 0; k < o.gauge_columns.size(); ++k) {
      if (o.gauge_columns[k] == "depth")
        t.fail("gauge_columns", "columns other than depth (every gauge writes <gauge>_depth already)");
      for (std::size_t j = 0; j < k; ++j)
        if (o.gauge_columns[j] == o.gauge_columns[k])
          t.fail("gauge_columns", "each column once, but '" + o.gauge_columns[k] + "' is listed twice");
    }
    t.finish();
  }
  if (auto* tab = section("splitting", false)) {
    table_reader t(path, "splitting", *tab);
    auto& sp = c.splitting;
    sp.enabled = true;
    sp.eta = t.positive("eta", 0.4);
    sp.alpha = t.positive("alpha", 0.9);
    sp.min_depth = read_nonneg(t, "min_depth", 1e-4);
    sp.area_ratio = t.positive("area_ratio", 0.9);
    sp.zones = read_zones(t, *tab, path, "splitting", sp.area_ratio, two_d);
    if (sp.zones.empty()) t.fail("zone", "at least one [[splitting.zone]]");
    t.finish();
  }
  if (auto* tab = section("merging", false)) {
    table_reader t(path, "merging", *tab);
    auto& mg = c.merging;
    mg.enabled = true;
    mg.area_ratio = t.positive("area_ratio", 0.5);
    mg.zones = read_zones(t, *tab, path, "merging", mg.area_ratio, two_d);
    for (std::size_t z = 0; z < mg.zones.size(); ++z)
      for (std::size_t k = 0; k < c.splitting.zones.size(); ++k) {
        const auto& zone = mg.zones[z];
        const auto& sz = c.splitting.zones[k];
        if (zone.x_min < sz.x_max && sz.x_min < zone.x_max && zone.y_min < sz.y_max && sz.y_min < zone.y_max)
          throw input_error(path + ": key 'merging.zone[" + std::to_string(z) +
                            "].x': expected a zone that does not overlap splitting.zone[" + std::to_string(k) +
                            "] (particles would be split and merged back)");
      }
    if (mg.zones.empty()) t.fail("zone", "at least one [[merging.zone]]");
    t.finish();
  }
  if (auto* arr = table_array("gauge")) {
    for (std::size_t g = 0; g < arr->size(); ++g) {
      table_reader t(path, "gauge[" + std::to_string(g) + "]", *(*arr)[g].as_table());
      gauge_config gc;
      gc.name = t.text("name").value_or("");
      if (!snake_case(gc.name))
        t.fail("name", "a snake_case name (a-z, 0-9, _)");
      gc.x = t.required_number("x", "the gauge x in m");
      gc.y = two_d ? t.required_number("y", "the gauge y in m") : 0.0;
      gc.measured = t.text("measured").value_or(gc.name + "_m");
      t.finish();
      c.gauges.push_back(gc);
    }
  }
  if (auto* arr = table_array("probe")) {
    for (std::size_t k = 0; k < arr->size(); ++k) {
      table_reader t(path, "probe[" + std::to_string(k) + "]", *(*arr)[k].as_table());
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
  if (auto* arr = table_array("open_boundary")) {
    if (!two_d) throw input_error(path + ": [[open_boundary]] needs dimension = 2");
    for (std::size_t k = 0; k < arr->size(); ++k) {
      const std::string name = "open_boundary[" + std::to_string(k) + "]";
      table_reader t(path, name, *(*arr)[k].as_table());
      c.open_boundaries.push_back(read_open_boundary(t, name, path, c));
    }
  }
  if (c.reference.type == "gauges" && c.gauges.empty())
    throw input_error(path + ": [reference] type = \"gauges\" needs [[gauge]] tables");
  if (!c.output.gauge_columns.empty() && c.gauges.empty())
    throw input_error(path + ": key 'output.gauge_columns': expected [[gauge]] tables to sample the columns at");
  read_plugins(top, root, path, c);
  // Consistency checks across tables.
  const double ex = 1e-9 * std::max({1.0, std::abs(c.x_max - c.x_min), std::abs(c.y_max - c.y_min)});
  auto inside = [&](double x, double y) {
    return x >= c.x_min - ex && x <= c.x_max + ex && (!two_d || (y >= c.y_min - ex && y <= c.y_max + ex));
  };
  for (std::size_t g = 0; g < c.gauges.size(); ++g) {
    const auto& gc = c.gauges[g];
    if (!inside(gc.x, gc.y))
      throw input_error(path + ": key 'gauge[" + std::to_string(g) + "].x': the gauge lies outside the [domain]");
    for (std::size_t h = 0; h < g; ++h)
      if (c.gauges[h].name == gc.name)
        throw input_error(path + ": key 'gauge[" + std::to_string(g) + "].name': '" + gc.name +
                          "' is used by gauge[" + std::to_string(h) + "] too");
  }
  for (std::size_t w = 0; w < c.walls.size(); ++w) {
    const auto& s = c.walls[w];
    if (!inside(s.x0, s.y0) || !inside(s.x1, s.y1))
      throw input_error(path + ": [[wall]] " + std::to_string(w) + " (segment from (" + table_reader::fmt(s.x0) +
                        ", " + table_reader::fmt(s.y0) + ")) lies outside the [domain]");
    const double len = std::hypot(s.x1 - s.x0, s.y1 - s.y0);
    if (two_d && len > 0 && std::abs((s.x1 - s.x0) * s.nx + (s.y1 - s.y0) * s.ny) > 0.99 * len)
      throw input_error(path + ": [[wall]] " + std::to_string(w) + ": the normal is (nearly) parallel to the wall");
  }
  if ((c.reference.type == "ritter" || c.reference.type == "stoker") &&
      (c.reference.dam <= c.x_min || c.reference.dam >= c.x_max))
    throw input_error(path + ": key 'reference.dam': expected a position inside the [domain]");
  // Sizes that would exhaust memory: refuse them with the key at fault instead of failing to allocate.
  constexpr double max_particles = 2e8, max_outputs = 1e6;
  for (std::size_t b = 0; b < c.fluid.size(); ++b) {
    const auto& f = c.fluid[b];
    const double n = (std::floor((f.x_max - f.x_min) / f.spacing) + 1) *
                     (two_d ? std::floor((f.y_max - f.y_min) / f.spacing) + 1 : 1.0);
    if (n > max_particles)
      throw input_error(path + ": key 'fluid[" + std::to_string(b) + "].spacing': gives " + table_reader::fmt(n) +
                        " particles (more than " + table_reader::fmt(max_particles) + ")");
  }
  if (c.bed && c.bed->profile != "file" && (c.bed->profile != "flat" || c.bed->particles)) {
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
  top.finish();
  return c;
}

std::vector<double> output_stops(const case_config& c) {
  std::vector<double> t = c.output_times;
  const auto n = static_cast<long>(std::floor(c.t_end / c.output_interval + 1e-9));
  for (long k = 1; k <= n; ++k) t.push_back(static_cast<double>(k) * c.output_interval);
  t.push_back(c.t_end);
  std::sort(t.begin(), t.end());
  std::vector<double> out;
  for (double v : t)
    if (v <= c.t_end * (1 + 1e-12) && (out.empty() || v - out.back() > 1e-9 * c.t_end)) out.push_back(v);
  return out;
}

}  // namespace swsph::systems
