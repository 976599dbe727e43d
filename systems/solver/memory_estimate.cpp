/// \file memory_estimate.cpp
/// A case's memory at its start, from the case alone (see memory_estimate.hpp).

#include "systems/solver/memory_estimate.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <numbers>

#include "engine/error.hpp"
#include "engine/particle_store.hpp"
#include "systems/setup/initial_particles.hpp"
#include "systems/solver/simulation.hpp"

namespace swsph::systems {

namespace {
/// lattice_count in doubles (no overflow for absurd spacings).
double points(double length, double spacing) { return std::floor(length / spacing * (1 + 1e-12)) + 1; }

/// Bytes of one row of a set whose columns `add` registers.
template <class F>
double row_bytes(F&& add) {
  engine::particle_store s("probe");
  add(s);
  return static_cast<double>(s.row_bytes());
}
}  // namespace

double memory_estimate::total() const {
  double t = 0;
  for (const auto& p : parts) t += p.bytes;
  return t;
}

memory_estimate estimate_memory(const case_config& c) {
  memory_estimate e;
  const bool two_d = c.dimension == 2;
  const auto st = settings_from_case(c);
  const double kappa = static_cast<double>(st.support), skin = static_cast<double>(st.search_skin);
  const double fluid_row = row_bytes([&](engine::particle_store& s) {
    add_fluid_columns(s);
    add_solver_fluid_columns(s, stores_correction_matrix(c.output), c.pressure == "surface_gradient");
  });
  // Neighbours per particle of a lattice inside radius ρ·Δ: πρ² (2-D), 2ρ (1-D).
  auto within = [&](double rho) { return two_d ? std::numbers::pi * rho * rho : 2 * rho; };
  const double ff = within(kappa * skin * c.h_over_dx);
  const double fb = c.bed && (c.bed->profile != "flat" || c.bed->particles) ? within(kappa * c.bed->h_over_dx) : 0.0;
  // Per fluid particle besides its columns: the shared work arrays (engine/scratch.hpp), as large as their
  // largest user, the search (copies of x, y and h in its grid's order; its grid's keys, order and cell
  // starts, which cell_sort's grid reuses), and cell_sort's displacement baseline (x, y at the last sort).
  const double per_fluid_scratch = 3.0 * sizeof(real) + 3.0 * sizeof(std::uint32_t) + 2.0 * sizeof(real);
  // The lists exist once (each block writes its region in place), with a margin of 1/16 per block
  // (neighbour_search.cpp), and one offset per particle per list.
  const double list_margin = 1.0 + 1.0 / 16.0;
  for (std::size_t b = 0; b < c.fluid.size(); ++b) {
    const auto& f = c.fluid[b];
    const double n = points(f.x_max - f.x_min, f.spacing) * (two_d ? points(f.y_max - f.y_min, f.spacing) : 1.0);
    const std::string key = f.table_key(b) + ".spacing";
    e.parts.push_back({"fluid particles of " + f.name(b), key, n, n * (fluid_row + per_fluid_scratch)});
    e.parts.push_back({"neighbour lists of " + f.name(b), key, n * (ff + fb),
                       n * ((ff + fb) * sizeof(std::uint32_t) * list_margin + 2 * sizeof(std::uint32_t))});
  }
  // A raster bed: one particle per valid cell, or the valid area over spacing² (the raster was read with the case).
  // A file bed: one particle per data line of its CSV (counted without parsing).
  if (c.bed && c.bed->profile == "raster" && c.bed->grid) {
    const auto& g = *c.bed->grid;
    double valid = 0;
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) valid += g.valid(i, j);
    const double n = c.bed->spacing > 0 ? valid * g.cell_area() / (c.bed->spacing * c.bed->spacing) : valid;
    e.parts.push_back({"bed particles (raster)", c.bed->spacing > 0 ? "bed.spacing" : "bed.file", n,
                       n * (row_bytes(add_bed_columns) + 3.0 * sizeof(std::uint32_t))});
  } else if (c.bed && c.bed->profile == "file") {
    std::ifstream in(c.bed->file, std::ios::binary);
    const auto lines = std::count(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>(), '\n');
    const double n = std::max(0.0, static_cast<double>(lines) - 1);  // less the header
    e.parts.push_back({"bed particles (file)", "bed.file", n, n * (row_bytes(add_bed_columns) + 3.0 * sizeof(std::uint32_t))});
  }
  if (c.bed && c.bed->profile != "file" && c.bed->profile != "raster" && (c.bed->profile != "flat" || c.bed->particles)) {
    const auto& b = *c.bed;
    const double n = points(b.x_max - b.x_min, b.spacing) * (two_d ? points(b.y_max - b.y_min, b.spacing) : 1.0);
    e.parts.push_back({"bed particles", "bed.spacing", n, n * (row_bytes(add_bed_columns) + 3.0 * sizeof(std::uint32_t))});
  }
  double walls = 0, wall_bytes = row_bytes(add_wall_columns);
  std::size_t widest = 0;
  double widest_n = 0;
  for (std::size_t w = 0; w < c.walls.size(); ++w) {
    const auto& s = c.walls[w];
    const double n = !two_d ? 1.0
                            : points(std::hypot(s.x1 - s.x0, s.y1 - s.y0), s.spacing) + 1 + s.extend_start + s.extend_end;
    walls += n;
    if (n > widest_n) widest_n = n, widest = w;
  }
  // The generator holds a point list and a sort entry per particle besides the store.
  if (walls > 0)
    e.parts.push_back({"wall particles",
                       c.walls[widest].table == closure_wall ? std::string("bed.closure_spacing")
                                                             : "wall[" + std::to_string(c.walls[widest].table) + "].spacing",
                       walls,
                       walls * (wall_bytes + 5.0 * sizeof(double) + 3.0 * sizeof(std::uint64_t))});
  double buffers = 0;
  std::size_t widest_ob = 0;
  double widest_ob_n = 0;
  for (std::size_t k = 0; k < c.open_boundaries.size(); ++k) {
    const double n = 2 * points(c.open_boundaries[k].length(), c.open_boundaries[k].spacing);
    buffers += n;
    if (n > widest_ob_n) widest_ob_n = n, widest_ob = k;
  }
  if (buffers > 0)
    e.parts.push_back({"open-boundary buffer particles", "open_boundary[" + std::to_string(widest_ob) + "].spacing",
                       buffers, buffers * row_bytes(add_open_boundary_columns)});
  if (two_d && c.output.raster_cell > 0) {
    const double n = points(c.x_max - c.x_min, c.output.raster_cell) * points(c.y_max - c.y_min, c.output.raster_cell);
    e.parts.push_back({"output rasters", "output.raster_cell", n, n * 4 * sizeof(double)});
  }
  std::sort(e.parts.begin(), e.parts.end(), [](const auto& a, const auto& b) { return a.bytes > b.bytes; });
  return e;
}

double physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  double bytes = pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
  // A job's memory limit (cgroup v2, then v1), as batch schedulers and containers set it, when it is smaller.
  for (const char* f : {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
    std::ifstream in(f);
    double limit = 0;
    if (in >> limit && limit > 0 && (bytes == 0 || limit < bytes)) bytes = limit;
  }
  return bytes;
}

double parse_memory_size(const std::string& text, const std::string& option) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (...) {
    used = 0;
  }
  double scale = 1;
  const std::string rest = text.substr(used);
  if (rest == "k" || rest == "K") scale = 1024.0;
  else if (rest == "M") scale = 1024.0 * 1024;
  else if (rest == "G") scale = 1024.0 * 1024 * 1024;
  else if (rest == "T") scale = 1024.0 * 1024 * 1024 * 1024;
  else if (!rest.empty()) used = 0;
  if (used == 0 || !(v > 0) || !std::isfinite(v))
    throw engine::input_error(option + ": expected a size in bytes > 0 such as 8G, 512M or 2e9, got '" + text + "'");
  return v * scale;
}

std::string format_bytes(double bytes) {
  const char* unit[] = {"B", "kB", "MB", "GB", "TB", "PB", "EB"};
  int k = 0;
  while (bytes >= 1000 && k < 6) bytes /= 1000, ++k;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g %s", bytes, unit[k]);
  return buf;
}

void check_memory(const case_config& c, double limit, const std::string& limit_name) {
  if (!(limit > 0)) return;
  const auto e = estimate_memory(c);
  const double total = e.total();
  if (!(total > limit) && std::isfinite(total)) return;
  std::string parts;
  for (std::size_t k = 0; k < e.parts.size() && k < 3; ++k) {
    char count[32];
    std::snprintf(count, sizeof count, "%.3g", e.parts[k].count);
    parts += (k ? "; " : "") + e.parts[k].what + ": " + format_bytes(e.parts[k].bytes) + " (" + count + ")";
  }
  throw engine::input_error(c.path + ": key '" + e.parts.front().key + "': the case needs about " +
                            format_bytes(total) + " of memory at its start (" + parts + "), more than the " +
                            format_bytes(limit) + " of " + limit_name +
                            " (coarsen the spacing, or set swsph run --max-memory)");
}

}  // namespace swsph::systems
