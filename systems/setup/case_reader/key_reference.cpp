/// \file key_reference.cpp
/// The case file's key table (see key_reference.hpp) and its Markdown rendering.

#include "systems/setup/case_reader/key_reference.hpp"

#include <array>
#include <sstream>

namespace swsph::systems::case_reader {

namespace {

// clang-format off
constexpr std::array keys{
  // Top level: the tables themselves, and the plug-in list.
  key_entry{"", "case", "table, required", "the case's name and dimension"},
  key_entry{"", "domain", "table, required", "the rectangle the particles live in"},
  key_entry{"", "time", "table, required", "end time and output stops"},
  key_entry{"", "physics", "table", "gravity and water density"},
  key_entry{"", "numerics", "table", "kernel, stabiliser and the solver's numerical parameters"},
  key_entry{"", "fluid", "array of tables, required", "the water at t = 0: one region per [[fluid]]"},
  key_entry{"", "wall", "array of tables", "walls of virtual boundary particles"},
  key_entry{"", "bed", "table", "the bed (absent: a flat frictionless bed at 0)"},
  key_entry{"", "manning", "array of tables", "Manning's n inside polygons (land use, 2-D), over the bed's own"},
  key_entry{"", "open_boundary", "array of tables", "inflow and outflow boundaries (2-D)"},
  key_entry{"", "splitting", "table", "particle splitting"},
  key_entry{"", "merging", "table", "particle merging"},
  key_entry{"", "mpi", "table", "the load balance of a run over several MPI ranks"},
  key_entry{"", "gauge", "array of tables", "point gauges written to gauges.csv"},
  key_entry{"", "probe", "array of tables", "lines of points written to probe_<name>.csv"},
  key_entry{"", "output", "table", "field output: VTU, rasters, flood maps, gauge columns"},
  key_entry{"", "reference", "table", "the analytical or measured reference the metrics compare with"},
  key_entry{"", "plugins", "array of strings, []", "plug-ins whose systems join the step pipeline, in this order"},
  key_entry{"", "plugin", "tables [plugin.<name>]", "a plug-in's own keys (booleans, integers, numbers, strings, arrays of numbers), handed to its systems as parameters and checked against the system registry; the plug-in must be in `plugins`"},

  key_entry{"case", "name", "string, required", "the case's name (logs, run_summary.json)"},
  key_entry{"case", "description", "string, \"\"", "free text"},
  key_entry{"case", "dimension", "1 or 2, required", "1-D or 2-D"},

  key_entry{"domain", "x", "[min, max] m, required", "extent in x"},
  key_entry{"domain", "y", "[min, max] m, required in 2-D", "extent in y (not in 1-D)"},

  key_entry{"time", "end", "s > 0, required", "end time"},
  key_entry{"time", "output_interval", "s > 0, default end", "output every this long"},
  key_entry{"time", "output_times", "[t, ...] s", "extra output stops"},

  key_entry{"physics", "gravity", "m/s², 9.81", "g"},
  key_entry{"physics", "water_density", "kg/m³, 1000", "ρw"},

  key_entry{"numerics", "kernel", "cubic_spline | quadratic | quartic_spline | quintic_spline | gaussian | super_gaussian | bell, cubic_spline", "the SPH kernel"},
  key_entry{"numerics", "stabiliser", "riemann | lax_friedrichs | artificial_viscosity, riemann", "the stabilisation of the momentum equation"},
  key_entry{"numerics", "muscl", "bool, true", "MUSCL reconstruction of the Riemann states"},
  key_entry{"numerics", "riemann_weight", "particle | pair, pair", "two-shocks Riemann: p* over each half's own density, p*/(Omega_i rho_i^2) (the seed's), or over the pair's, p*/(rho_i rho_j sqrt(Omega_i Omega_j)) on both halves (a thin front or film particle next to deep water is not pushed by its own small density)"},
  key_entry{"numerics", "viscosity_alpha", "number, 2.0", "Monaghan α of the artificial viscosity"},
  key_entry{"numerics", "cfl", "number, 0.4", "Courant number of the time step"},
  key_entry{"numerics", "dt_max", "s, 10", "largest step (the step of a fixed-step run)"},
  key_entry{"numerics", "fixed_step", "bool, false", "run at dt_max instead of the CFL step"},
  key_entry{"numerics", "newton_tolerance", "number, 1e-3", "relative tolerance of the depth Newton-Raphson iterations"},
  key_entry{"numerics", "newton_max_iterations", "integer, 50", "most Newton iterations per step"},
  key_entry{"numerics", "newton_every", "integer, 1", "run the Newton iterations every N steps"},
  key_entry{"numerics", "h_over_dx", "number, 1.2", "c_h: initial smoothing length over spacing"},
  key_entry{"numerics", "friction_min_depth", "m, 1e-3", "depth floor of the Manning friction term"},
  key_entry{"numerics", "friction", "implicit | explicit, implicit", "Manning friction point-implicit in the kick, or explicit (seed)"},
  key_entry{"numerics", "pressure", "symmetric | surface_gradient, symmetric", "pressure term: the seed's symmetric pair form, or −g(∇̃η − ∇b) from the corrected surface gradient (well balanced at shorelines)"},
  key_entry{"numerics", "surface_gradient_slope", "number > 0, 0.01", "surface_gradient: s0 of the weight 1/(1 + (|grad eta|/s0)^2) of the balanced pressure (the symmetric one where the surface is steeper)"},
  key_entry{"numerics", "fit_tolerance", "m > 0, 2 mm + 1e-5 of the deepest target", "fit_depth: the masses are refitted until the SPH depth is within this of the target"},
  key_entry{"numerics", "sort_every", "integer, 20", "re-sort the particles by cell every N steps"},
  key_entry{"numerics", "sort_displacement", "number, 0.5", "or when a particle moved this fraction of a cell"},
  key_entry{"numerics", "sort_new_fraction", "number, 0.01", "or after a split or exchange that created more than this share of rows (0: after every structural change)"},
  key_entry{"numerics", "search_skin", "factor >= 1, 1.05", "neighbour lists are built with κ·skin·h"},
  key_entry{"numerics", "canonical_order", "bool, false",
            "sum each particle's neighbours in id order: the same bits for any store order and rank count (always on over several MPI ranks; about a quarter of the search)"},
  key_entry{"numerics", "h_cap_factor", "factor >= 1, none", "h <= h_cap_factor·h0 (a depth floor of about 0.3 d0/h_cap_factor^d_m); given without min_depth, the cap alone (the seed's)"},
  key_entry{"numerics", "min_depth", "m > 0, 1e-3 (none when only h_cap_factor is given)", "h follows the density law down to this depth: h <= h0·max(1, (d0/min_depth)^(1/d_m)) (no depth floor relative to d0)"},
  key_entry{"numerics", "h_growth_limit", "factor >= 1, 2 with min_depth (none with h_cap_factor alone)", "h grows at most by this factor in a step (over the larger of its starting and predicted values)"},

  key_entry{"mpi", "rebalance_every", "integer, 20", "measure the ranks' load imbalance every N steps (0: never rebalance; one rank ignores [mpi])"},
  key_entry{"mpi", "rebalance_threshold", "number >= 0, 0.10", "repartition the fluid when max/mean − 1 of the ranks' loads exceeds this"},
  key_entry{"mpi", "balance_by", "particles | neighbours, particles", "a particle's load: 1, or 1 + its pair count in the last search"},
  key_entry{"mpi", "halo_margin", "number >= 0, 0.1", "choose the halo's rows this fraction wider than the search's reach and send the same rows again in the next steps while they still cover it (0: choose them every step)"},
  key_entry{"mpi", "decomposition", "bisection | hilbert, bisection", "how the plane is cut among the ranks (at set-up and every rebalance): recursive coordinate bisection, each cut in a gap between the particles (between a lattice's columns), or Zoltan's Hilbert space-filling curve"},

  key_entry{"fluid", "x", "[min, max] m", "rectangle: extent in x"},
  key_entry{"fluid", "y", "[min, max] m", "rectangle (2-D): extent in y"},
  key_entry{"fluid", "polygon", "[[x, y], ...]", "polygon region (2-D, >= 3 points, either winding, closed implicitly, not self-intersecting)"},
  key_entry{"fluid", "centre", "[x, y] m", "circle region (2-D): centre"},
  key_entry{"fluid", "radius", "m > 0", "circle region: radius"},
  key_entry{"fluid", "polygon_file", "vector file", "polygon regions from any vector file OGR opens (GeoJSON, shapefile, GeoPackage, ...; 2-D): one region per polygon (per part of a multipolygon), its holes dry"},
  key_entry{"fluid", "layer", "string, the file's only layer", "polygon_file: the layer (needed when the file holds several)"},
  key_entry{"fluid", "where", "OGR SQL condition, all features", "polygon_file: an attribute filter, e.g. \"kind = 'lake'\""},
  key_entry{"fluid", "surface_file", "raster file", "water where this surface raster has data and lies above the bed raster (2-D, no depth or surface then)"},
  key_entry{"fluid", "spacing", "m > 0, required", "particle spacing Δ"},
  key_entry{"fluid", "depth", "m >= 0", "initial depth (or surface)"},
  key_entry{"fluid", "surface", "m, or [left, right] (1-D) / [sw, se, nw, ne] (2-D rectangle)", "initial surface elevation, constant or linear/bilinear"},
  key_entry{"fluid", "velocity", "[u] or [u, v] m/s, 0", "initial velocity"},
  key_entry{"fluid", "lattice", "square | hexagonal", "the lattice rule (2-D; polygons and circles default to square, a rectangle without it keeps the fitted lattice N = floor(L/Δ) + 1 per axis)"},
  key_entry{"fluid", "min_depth", "m, 0", "lattice points whose initial depth is at most this start dry (shoreline points a few mm deep)"},
  key_entry{"fluid", "fit_depth", "bool, true for surface-given water over a raster or file bed", "fit the masses so the SPH depth reproduces the given surface (water at rest on real terrain)"},

  key_entry{"wall", "x", "m", "1-D: the wall's position"},
  key_entry{"wall", "normal", "1-D: +1 or -1; 2-D: [nx, ny]", "the normal into the fluid"},
  key_entry{"wall", "start", "[x, y] m", "straight wall: first end"},
  key_entry{"wall", "end", "[x, y] m", "straight wall: second end"},
  key_entry{"wall", "extend_start", "bool, false", "one extra particle beyond that end (corners with an interior angle <= 180°)"},
  key_entry{"wall", "extend_end", "bool, false", "the same at the other end"},
  key_entry{"wall", "polyline", "[[x, y], ...]", "a wall along a path (2-D)"},
  key_entry{"wall", "closed", "bool, false", "the polyline closes on itself (it must not intersect itself)"},
  key_entry{"wall", "fluid_side", "left | right", "the side of the direction of travel the fluid is on (an open polyline needs it)"},
  key_entry{"wall", "fluid", "inside | outside", "closed polyline or circle: which side holds the fluid (absent: inside when the polygon covers a whole fluid region, else outside, e.g. a building)"},
  key_entry{"wall", "polygon_file", "vector file", "closed walls along the polygons of a vector file (buildings, any winding; 2-D): the fluid side per polygon from `fluid` or the geometry; holes of a tank are islands, holes of a building are left solid"},
  key_entry{"wall", "polyline_file", "vector file", "walls along the lines of a vector file (2-D): open lines need fluid_side, a line whose last point repeats its first is a closed wall"},
  key_entry{"wall", "layer", "string, the file's only layer", "polygon_file / polyline_file: the layer"},
  key_entry{"wall", "where", "OGR SQL condition, all features", "polygon_file / polyline_file: an attribute filter, e.g. \"kind = 'building'\""},
  key_entry{"wall", "centre", "[x, y] m", "circular wall: centre"},
  key_entry{"wall", "radius", "m > 0", "circular wall: radius"},
  key_entry{"wall", "arc", "[from, to] degrees", "circular wall: only this arc, counter-clockwise from +x (an arc is open and needs `fluid`)"},
  key_entry{"wall", "spacing", "m, half the first fluid spacing", "virtual particle spacing Δv"},

  key_entry{"bed", "profile", "flat | plane | blocks | cosine_hump | paraboloid | file | raster, required", "the bed's shape"},
  key_entry{"bed", "spacing", "m > 0", "bed particle spacing (raster: absent = one particle at the centre of every valid cell)"},
  key_entry{"bed", "h_over_dx", "number, 1.2", "c_b: bed smoothing length over spacing"},
  key_entry{"bed", "manning", "number >= 0, 0", "Manning's n (replaces a file bed's column; a raster's nodata cells)"},
  key_entry{"bed", "x", "[min, max] m, the domain plus two spacings", "extent of the generated bed in x"},
  key_entry{"bed", "y", "[min, max] m, the domain plus two spacings", "extent in y (2-D)"},
  key_entry{"bed", "particles", "bool, false", "flat: generate bed particles anyway (as the seed does; same results up to round-off, slower)"},
  key_entry{"bed", "elevation", "m, 0", "flat: the elevation; plane: b at x = y = 0; blocks: the base"},
  key_entry{"bed", "slope", "[∂b/∂x, ∂b/∂y] (1-D: a number)", "plane: the slope"},
  key_entry{"bed", "block", "array of tables [[bed.block]]", "blocks: rectangles or polygons raised above the base"},
  key_entry{"bed", "centre", "m (cosine_hump), [x, y] (paraboloid)", "the hump's or paraboloid's centre"},
  key_entry{"bed", "width", "m > 0", "cosine_hump: b = height/2·(1 + cos(2π(x − centre)/width)) for |x − centre| < width/2"},
  key_entry{"bed", "height", "m", "cosine_hump: its height; paraboloid: z0 in b = z0 r²/a²"},
  key_entry{"bed", "radius", "m > 0", "paraboloid: a"},
  key_entry{"bed", "file", "file", "file: a CSV with columns x, y, elevation, manning, spacing; raster: any raster GDAL opens (GeoTIFF, ESRI ASCII, ...), relative to the case"},
  key_entry{"bed", "band", "integer >= 1, 1", "raster: the band"},
  key_entry{"bed", "manning_file", "raster file", "raster: a raster of n, the cell under each bed particle (nodata cells take `manning`)"},
  key_entry{"bed", "closure", "walls | none, walls", "raster: closed walls along the valid-data area"},
  key_entry{"bed", "closure_spacing", "m, half the first fluid spacing", "raster: spacing of the closure walls"},
  key_entry{"bed", "closure_inset", "m, closure_spacing", "raster: the closure runs this far inside the valid area (also the simplification tolerance)"},
  key_entry{"bed", "closure_rounding", "m >= 0, the first fluid spacing", "raster: radius of the opening that rounds the closure's corners"},

  key_entry{"bed.block", "x", "[min, max] m, required without a polygon", "extent in x"},
  key_entry{"bed.block", "y", "[min, max] m, required in 2-D without a polygon", "extent in y"},
  key_entry{"bed.block", "polygon", "[[x, y], ...]", "a polygon block instead of the rectangle (2-D)"},
  key_entry{"bed.block", "polygon_file", "vector file", "polygon blocks from a vector file (2-D)"},
  key_entry{"bed.block", "layer", "string, the file's only layer", "polygon_file: the layer"},
  key_entry{"bed.block", "where", "OGR SQL condition, all features", "polygon_file: an attribute filter"},
  key_entry{"bed.block", "height", "m > 0, required", "raised this much above the base"},

  key_entry{"manning", "polygon", "[[x, y], ...]", "the zone: bed particles strictly inside take `n` (either winding, not self-intersecting)"},
  key_entry{"manning", "polygon_file", "vector file", "the zone's polygons from a vector file (land-use parcels; holes excluded)"},
  key_entry{"manning", "layer", "string, the file's only layer", "polygon_file: the layer"},
  key_entry{"manning", "where", "OGR SQL condition, all features", "polygon_file: an attribute filter, e.g. \"landuse = 'forest'\""},
  key_entry{"manning", "n", "number >= 0, required", "Manning's n inside (over the constant, raster or file value; a later [[manning]] wins; needs bed particles)"},

  key_entry{"open_boundary", "kind", "inflow | outflow, required", "inflow imposes velocity or discharge (and depth if supercritical), outflow imposes depth"},
  key_entry{"open_boundary", "start", "[x, y] m, required", "first end of the boundary segment"},
  key_entry{"open_boundary", "end", "[x, y] m, required", "second end"},
  key_entry{"open_boundary", "normal", "[nx, ny], required", "unit normal into the domain, perpendicular to the segment"},
  key_entry{"open_boundary", "spacing", "m, fluid[0].spacing", "buffer spacing Δ_k"},
  key_entry{"open_boundary", "min_distance", "m, spacing/2", "δ_min"},
  key_entry{"open_boundary", "depth", "m", "a constant depth"},
  key_entry{"open_boundary", "velocity", "m/s > 0 into the domain", "a constant normal velocity"},
  key_entry{"open_boundary", "discharge", "m²/s > 0 into the domain", "a constant discharge per unit width"},
  key_entry{"open_boundary", "series", "CSV file", "a time series instead: header `time` plus any of depth, velocity, discharge; times increasing from <= 0 to >= [time].end"},

  key_entry{"splitting", "eta", "number, 0.4", "daughter distance ratio ε"},
  key_entry{"splitting", "alpha", "number, 0.9", "daughter smoothing ratio α_s"},
  key_entry{"splitting", "min_depth", "m, 1e-4", "no splitting below this depth"},
  key_entry{"splitting", "area_ratio", "number, 0.9", "split when the area exceeds ratio × the reference area"},
  key_entry{"splitting", "reference", "largest_initial | lattice, largest_initial", "the reference area: the largest initial area m/ρ among the block's particles (the seed's), or the block's lattice cell Δ² (Δ in 1-D; for fitted masses, whose largest areas are outliers at the walls)"},
  key_entry{"splitting", "velocity_ratio", "factor >= 1, 1", "bound r on the depth ratio d_c/d_k of the daughters' velocity rescale (u_k ∝ clamp(d_c/d_k, 1/r, r), momentum exact): 1 gives every daughter its parent's velocity; the seed's rescale (a large r) flings daughters placed on a thin film, compounding over generations of splits"},
  key_entry{"splitting", "zone", "array of tables [[splitting.zone]]", "split only inside these rectangles or polygons"},
  key_entry{"splitting.zone", "x", "[min, max] m, required without a polygon", "extent in x"},
  key_entry{"splitting.zone", "y", "[min, max] m, required in 2-D without a polygon", "extent in y"},
  key_entry{"splitting.zone", "polygon", "[[x, y], ...]", "a polygon zone instead of the rectangle (2-D): split strictly inside"},
  key_entry{"splitting.zone", "polygon_file", "vector file", "the zone's polygons from a vector file (2-D; points in their holes are outside)"},
  key_entry{"splitting.zone", "layer", "string, the file's only layer", "polygon_file: the layer"},
  key_entry{"splitting.zone", "where", "OGR SQL condition, all features", "polygon_file: an attribute filter"},
  key_entry{"splitting.zone", "area_ratio", "number, the table's", "this zone's trigger"},

  key_entry{"merging", "area_ratio", "number, 0.5", "merge pairs smaller than ratio × the largest initial area"},
  key_entry{"merging", "zone", "array of tables [[merging.zone]]", "merge only inside these rectangles or polygons (they may not overlap splitting zones)"},
  key_entry{"merging.zone", "x", "[min, max] m, required without a polygon", "extent in x"},
  key_entry{"merging.zone", "y", "[min, max] m, required in 2-D without a polygon", "extent in y"},
  key_entry{"merging.zone", "polygon", "[[x, y], ...]", "a polygon zone instead of the rectangle (2-D): merge strictly inside"},
  key_entry{"merging.zone", "polygon_file", "vector file", "the zone's polygons from a vector file (2-D; points in their holes are outside)"},
  key_entry{"merging.zone", "layer", "string, the file's only layer", "polygon_file: the layer"},
  key_entry{"merging.zone", "where", "OGR SQL condition, all features", "polygon_file: an attribute filter"},
  key_entry{"merging.zone", "area_ratio", "number, the table's", "this zone's trigger"},

  key_entry{"gauge", "name", "snake_case string, required", "the gauge's name (column and metric prefix)"},
  key_entry{"gauge", "x", "m, required", "position"},
  key_entry{"gauge", "y", "m, required in 2-D", "position"},
  key_entry{"gauge", "measured", "string, <name>_m", "the column of the reference file compared with it"},
  key_entry{"gauge", "file", "CSV or vector file", "instead of the keys above: a CSV with one gauge per row (header with name|gauge, x|x_m, y|y_m), or (2-D) a vector file OGR opens with one gauge per point; names lower-cased"},
  key_entry{"gauge", "layer", "string, the file's only layer", "vector file: the layer"},
  key_entry{"gauge", "where", "OGR SQL condition, all features", "vector file: an attribute filter"},
  key_entry{"gauge", "name_field", "string, name", "vector file: the field holding each gauge's name"},

  key_entry{"probe", "name", "snake_case string, required", "the probe's name (file probe_<name>.csv)"},
  key_entry{"probe", "start", "[x, y] m (1-D: x), required", "first end of the line"},
  key_entry{"probe", "end", "[x, y] m (1-D: x), required", "second end"},
  key_entry{"probe", "points", "integer >= 2, required", "evenly spaced points, written at every output (time, s, x, y, depth, surface, u, v)"},

  key_entry{"output", "vtu", "bool, true", "write fluid_NNNN.vtu and fluid.pvd"},
  key_entry{"output", "vtu_times", "[t, ...] s, every output", "the output stops that write VTU files"},
  key_entry{"output", "columns", "[name, ...], particle_id depth surface_elevation velocity_x velocity_y bed_elevation smoothing_length mass density area", "fluid columns of the VTU and particle CSV files ([] = all; surface_elevation and area are computed at each output; correction_matrix is kept only when named or with [])"},
  key_entry{"output", "walls", "bool, false", "also write the virtual particles once (virtual.vtu)"},
  key_entry{"output", "raster_cell", "m, 0", "2-D: ESRI ASCII depth/speed rasters at each VTU time and their maxima (0 = none)"},
  key_entry{"output", "gauge_columns", "[name, ...]", "extra fluid columns (e.g. a plug-in's) sampled at every gauge: <gauge>_<column> in gauges.csv"},
  key_entry{"output", "gauge_interval", "s, 0", "gauges sampled at least this far apart (0 = every step)"},
  key_entry{"output", "flood_maps", "bool, false", "2-D: maximum depth, speed and surface, arrival time, final depth and hazard maps"},
  key_entry{"output", "map_format", "geotiff | asc, geotiff", "the flood maps' format"},
  key_entry{"output", "map_interval", "s, 0", "maps also sampled this often (0 = outputs only)"},
  key_entry{"output", "map_arrival_depth", "m, 0.01", "the depth that marks the arrival on flood_arrival_time"},
  key_entry{"output", "map_origin", "[x, y] m, the bed raster's", "the map grid's lower-left corner"},
  key_entry{"output", "map_cell", "m, the bed raster's", "the map grid's cell"},
  key_entry{"output", "map_size", "[nx, ny], the bed raster's", "the map grid's size"},

  key_entry{"reference", "type", "none | ritter | stoker | lake_at_rest | thacker | gauges | gauge_peaks | uniform_flow | steady_flow | weir_drain, none", "what the metrics compare with"},
  key_entry{"reference", "file", "CSV file", "gauges: time_s and <name>_m columns; gauge_peaks: gauge, max_surface_m, arrival_s"},
  key_entry{"reference", "arrival_depth", "m, 0.005", "gauges, gauge_peaks: the depth that marks the arrival"},
  key_entry{"reference", "dam", "m", "ritter, stoker: the dam's position x0"},
  key_entry{"reference", "depth_left", "m", "ritter, stoker: the reservoir depth"},
  key_entry{"reference", "depth_right", "m", "stoker: the downstream depth"},
  key_entry{"reference", "min_depth", "m, 0", "ritter, stoker: samples where the exact depth is below are left out"},
  key_entry{"reference", "surface", "m", "lake_at_rest: the surface; weir_drain: the reservoir's surface at t = 0"},
  key_entry{"reference", "crest_gauge", "string", "weir_drain: the [[gauge]] at the crest (its bed is the crest elevation)"},
  key_entry{"reference", "reservoir", "[x0, x1] m", "weir_drain: the reservoir upstream of the crest (its wet length from the bed)"},
  key_entry{"reference", "centre", "[x, y] m", "thacker: the basin's centre"},
  key_entry{"reference", "radius", "m", "thacker: a"},
  key_entry{"reference", "height", "m", "thacker: h0"},
  key_entry{"reference", "amplitude", "number", "thacker: ζ"},
  key_entry{"reference", "depth", "m", "uniform_flow: the normal depth"},
  key_entry{"reference", "velocity", "m/s", "uniform_flow: the normal velocity"},
  key_entry{"reference", "discharge", "m²/s", "steady_flow: q (the frictionless subcritical steady state over the bed, by Bernoulli)"},
  key_entry{"reference", "downstream_depth", "m", "steady_flow: the depth at the downstream end"},
  key_entry{"reference", "x", "[min, max] m", "uniform_flow, steady_flow: the stretch compared, along y = domain centre"},
  key_entry{"reference", "after", "s, 0", "uniform_flow, steady_flow, weir_drain: compare observations from then on"},
};
// clang-format on

/// A Markdown table cell: '|' escaped.
std::string cell(std::string_view s) {
  std::string out;
  for (char ch : s) {
    if (ch == '|') out += '\\';
    out += ch;
  }
  return out;
}

}  // namespace

std::span<const key_entry> case_keys() { return keys; }

std::string table_name(std::string_view prefix) {
  std::string out;
  int depth = 0;
  for (char ch : prefix) {
    if (ch == '[') ++depth;
    else if (ch == ']') --depth;
    else if (depth == 0) out += ch;
  }
  return out;
}

const key_entry* find_case_key(std::string_view table, std::string_view key) {
  const std::string name = table_name(table);
  for (const auto& e : keys)
    if (e.table == name && e.key == key) return &e;
  return nullptr;
}

std::string key_reference_markdown() {
  std::ostringstream os;
  os << "# Case-file key reference\n\n"
        "Every table and key the case reader accepts. Generated from the reader's own key table\n"
        "(`systems/setup/case_reader/key_reference.cpp`) by `swsph info --keys`; the reader refuses to read a key\n"
        "that is not in it, and a test keeps this file equal to the command's output. The README's case-file\n"
        "section has an example per feature. Any other key is an input error naming the file and the key.\n";
  std::string_view current = "-";
  for (const auto& e : keys) {
    if (e.table != current) {
      current = e.table;
      if (current.empty()) os << "\n## Top level\n";
      else os << "\n## [" << current << "]\n";
      os << "\n| key | form, default | meaning |\n|---|---|---|\n";
    }
    os << "| `" << e.key << "` | " << cell(e.form) << " | " << cell(e.meaning) << " |\n";
  }
  return os.str();
}

}  // namespace swsph::systems::case_reader
