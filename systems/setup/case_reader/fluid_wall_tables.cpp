/// \file fluid_wall_tables.cpp
/// The [[fluid]] blocks and the [[wall]] tables (straight segments and polylines).

#include "systems/setup/case_reader/tables.hpp"

namespace swsph::systems::case_reader {

namespace {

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

}  // namespace

void read_fluid_tables(const std::string& path, const toml::array& arr, case_config& c) {
  const bool two_d = c.dimension == 2;
  for (std::size_t b = 0; b < arr.size(); ++b) {
    const auto& tab = *arr[b].as_table();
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

void read_wall_tables(const std::string& path, const toml::array& arr, case_config& c) {
  const bool two_d = c.dimension == 2;
  for (std::size_t w = 0; w < arr.size(); ++w) {
    const auto& tab = *arr[w].as_table();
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

}  // namespace swsph::systems::case_reader
