#pragma once
/// \file case_file.hpp
/// Case files (`cases/<name>/case.toml`, toml++), read strictly: every key is known, typed and range
/// checked, and every error names the file, the key and the expected form. The readers of the tables live in
/// systems/setup/case_reader/ (one file per group of tables, listed in its tables.hpp). Nothing the user wrote wrongly
/// is silently defaulted; keys the user did not write take the documented defaults.
///
/// Tables and keys:
///   [case]       name (string), description (string), dimension (1 or 2)
///   [domain]     x = [min, max], y = [min, max] (2-D only)
///   [time]       end (s, > 0), output_interval (s, > 0, default end), output_times = [t, ...] (extra stops)
///   [physics]    gravity (9.81), water_density (1000)
///   [numerics]   kernel (cubic_spline | quadratic | quartic_spline | quintic_spline | gaussian | super_gaussian
///                | bell), stabiliser (riemann | lax_friedrichs | artificial_viscosity), muscl (bool, true),
///                riemann_weight (particle | pair, pair: p* over each particle's own ρ² or the pair's ρ_iρ_j),
///                viscosity_alpha (2.0), cfl (0.4), dt_max (s, 10), fixed_step (bool, false),
///                newton_tolerance (1e-3), newton_max_iterations (50), newton_every (1), h_over_dx (1.2),
///                friction_min_depth (m, 1e-3), friction (implicit | explicit, implicit: Manning friction
///                point-implicit in the leap-frog kick, or explicit in the source term as the seed), pressure
///                (symmetric | surface_gradient, symmetric: the seed's pair form, or −g(∇̃η − ∇b) from the corrected
///                surface gradient where the surface is flatter than surface_gradient_slope (0.01), well balanced
///                at shorelines; with open boundaries too), fit_tolerance (m, 2 mm
///                + 1e-5 of the deepest target: where fit_depth stops), sort_every (20), sort_displacement (0.5), sort_new_fraction
///                (0.01: re-sort after a split/exchange that created more than this share of rows; 0 = after
///                every structural change), search_skin (1.05),
///                min_depth (m, 1e-3: h follows the density law down to this depth,
///                h <= h0·max(1, (d0/min_depth)^{1/d_m}); systems/depth_newton/smoothing_length_cap.hpp),
///                h_cap_factor (none: h <= h_cap_factor·h0, a depth floor of about 0.3 d0/h_cap_factor^d_m; given
///                without min_depth it is the only bound, the seed's, and min_depth is off),
///                h_growth_limit (2 with min_depth, none with h_cap_factor alone: h at most this times the larger
///                of its starting and predicted values, per step)
///   [bed]        profile = flat | plane | blocks | cosine_hump | paraboloid | file | raster; spacing (m); h_over_dx (c_b, 1.2);
///                manning (0); x, y = extent (default: the domain plus two spacings); particles (flat only,
///                default false: a flat bed is applied exactly without bed particles; true generates them as
///                the seed does, same results up to round-off, slower);
///                flat: elevation; plane: elevation (b at x = y = 0), slope = [∂b/∂x, ∂b/∂y] (1-D: a number);
///                blocks: elevation (base) and [[bed.block]] x = [min, max], y = [min, max] (2-D), or (2-D) polygon =
///                [[x, y], ...] or polygon_file (+ layer, where, as for [[fluid]]), height (m > 0): rectangles or
///                polygons raised above the base, e.g. an obstacle the flow may overtop;
///                cosine_hump: centre, width, height (b = height/2·(1 + cos(2π(x−centre)/width))
///                for |x − centre| < width/2, in x); paraboloid: centre = [x, y], radius (a), height (z0)
///                (b = z0 r²/a²); file: file = "bed.csv" (columns x, y, elevation, manning, spacing; relative to
///                the case); raster: file = "dem.tif" (any raster GDAL opens: GeoTIFF, ESRI ASCII, ...; relative
///                to the case), band (1), spacing (absent: one bed particle at the centre of every valid cell,
///                area = the cell's; given: a square lattice from the raster's corner, bilinear between valid
///                cell centres, points next to nodata left out), manning (constant; also where the Manning raster
///                has no data), manning_file (a raster of n: the cell under each bed particle), closure = walls |
///                none (walls: closed walls along the valid-data area, systems/setup/raster/valid_area.hpp),
///                closure_spacing (m, default half the first fluid spacing), closure_inset (m, default
///                closure_spacing: the walls run this far inside the valid area; also the simplification
///                tolerance), closure_rounding (m, default the first fluid spacing: the opening radius). A file
///                bed's manning column is replaced by `manning` when that key is written
///   [[manning]]  (2-D) polygon = [[x, y], ...] or polygon_file (+ layer, where), n (>= 0): Manning's n at the bed
///                particles strictly inside (land use), over the bed's own; a later table wins; needs bed particles
///   [[fluid]]    a region, one of: a rectangle x = [min, max], y = [min, max] (2-D); polygon = [[x, y], ...]
///                (2-D, >= 3 points, either winding, closed implicitly, not self-intersecting); polygon_file =
///                "areas.gpkg" (2-D, any vector file OGR opens, systems/setup/vector/vector_file.hpp) with layer
///                (the layer's name; needed when the file holds several) and where (an OGR SQL attribute filter,
///                e.g. "kind = 'lake'"): one region per polygon (per part of a multipolygon), its holes dry; a circle centre =
///                [x, y], radius (2-D); surface_file = "surface.tif" (2-D, a raster of the surface: water where it
///                has data, inside the bed raster's valid area; no depth or surface then). fit_depth (bool; default
///                true for surface-given water over a raster or file bed: masses fitted to the SPH depth, water at
///                rest, systems/solver/initial_depth_fit.cpp). min_depth (m, default 0: points whose initial depth is
///                at most this start dry, counted with the dry ones; a shoreline point millimetres deep on a
///                steep bank carries a particle thousands of times lighter than its neighbours). spacing (> 0), depth (>= 0) or surface (m, a number, or for a rectangle
///                [left, right] in 1-D / [sw, se, nw, ne] in 2-D for a linear/bilinear surface), velocity =
///                [u(, v)], lattice (2-D: square | hexagonal; polygons and circles default to square, a rectangle
///                without it keeps the fitted lattice N = floor(L/Δ) + 1 per axis). Lattice rule: points at
///                (x0 + (i + ½)Δ, y0 + (j + ½)Δ) (hexagonal: rows Δ√3/2 apart, odd rows shifted Δ/2) for integer
///                i, j from the domain's lower-left corner, strictly inside the region. Every region's points
///                are clipped: outside the domain, on the solid side of a closed wall, or closer than Δ/4 to a
///                wall (the set-up log counts each)
///   [[wall]]     1-D: x (m), normal (+1 or -1). 2-D: start = [x, y], end = [x, y], normal = [nx, ny] (into the
///                fluid), extend_start / extend_end (bool: one extra particle beyond that end, for corners with
///                an interior angle <= 180 deg); or polyline = [[x, y], ...] with closed (bool, false) and
///                fluid_side = "left" | "right" (of the direction of travel; an open polyline needs it), or for
///                a closed polyline fluid = "inside" | "outside" (or neither: inside when the polygon covers a
///                whole fluid region, else outside, e.g. a building); or a circle centre = [x, y], radius,
///                optional arc = [from, to] (degrees, counter-clockwise from +x; an arc is open), fluid =
///                "inside" | "outside" (as for a closed polyline; an arc needs it). Closed polylines must not
///                intersect themselves. Or polygon_file (+ layer, where): each polygon's outer ring a closed wall,
///                fluid = "inside" | "outside" for all or neither (per polygon from the geometry, as for a closed
///                polyline); the holes of a polygon with the fluid inside are walls with the fluid outside
///                (islands), those of one with the fluid outside are left solid (courtyards). Or polyline_file (+
///                layer, where): each line an open wall (fluid_side needed; extend_start / extend_end), or a closed
///                one where its last point repeats the first (fluid_side or fluid or neither, as for a closed
///                polyline). Both: spacing (m, default half the first fluid spacing). Vector files must share the
///                bed raster's CRS (or, without one, the first vector file's): a mismatch is an input error, a file
///                without a CRS is taken as it is (a warning).
///   [[open_boundary]] (2-D) kind = inflow | outflow; start = [x, y], end = [x, y], normal = [nx, ny] (unit,
///                into the domain, perpendicular to the segment); spacing (buffer Δ_k, default fluid[0].spacing);
///                min_distance (δ_min, default spacing/2); condition, constant or a time series: depth (m),
///                velocity (m/s, normal, > 0 into the domain) or discharge (m²/s per unit width, > 0 into the
///                domain); or series = "file.csv" (relative to the case; header "time" plus any of depth,
///                velocity, discharge; times increasing from <= 0 up to >= [time].end). Inflow needs velocity
///                or discharge (and depth if supercritical), outflow needs depth.
///   [splitting]  eta (0.4), alpha (0.9), min_depth (1e-4 m), area_ratio (0.9), reference
///                ("largest_initial" or "lattice"), velocity_ratio (1);
///                [[splitting.zone]] x, y,
///                area_ratio (default the table's)
///   [merging]    area_ratio (0.5); [[merging.zone]] x, y, area_ratio (default the table's): pairs of particles
///                smaller than ratio × the largest initial area inside a zone are merged; zones may not overlap
///                splitting zones
///   [mpi]        runs over several MPI ranks only (one rank ignores it): rebalance_every (steps, 20; 0 = never:
///                the set-up's partition is kept), rebalance_threshold (0.10: the fluid is repartitioned when
///                max/mean − 1 of the ranks' loads exceeds it), balance_by (particles | neighbours: each particle
///                weighs 1, or 1 + its pair count; engine/load_balance.hpp), decomposition (bisection |
///                hilbert: recursive coordinate bisection with its cuts between the particles, or Zoltan's
///                Hilbert space-filling curve, for the set-up's partition and every rebalance), halo_margin (0.1: the halo's rows are chosen this
///                fraction wider than the search's reach and sent again in the next steps while they still
///                cover it; 0: chosen every step; engine/halo_exchange.hpp)
///   [[gauge]]    name, x, y (2-D), measured (column in the reference file, default "<name>_m"): depth /
///                surface / velocity series written to gauges.csv after every step and at every output; or file =
///                "points.csv" alone (header with name|gauge, x|x_m, y|y_m: one gauge per row, names lower-cased), or (2-D)
///                file = a vector point file (any other extension, through OGR) with layer, where and name_field
///                (default "name"): one gauge per point
///   [[probe]]    name, start = [x, y] (1-D: x), end, points (>= 2): a line of points written to
///                probe_<name>.csv (time, s, x, y, depth, surface, u, v) at every output
///   [output]     vtu (true), vtu_times (default every output), columns (fluid columns of the VTU and particle
///                CSV files, default particle_id, depth, surface_elevation (b + d, computed for output),
///                velocity_x, velocity_y, bed_elevation, smoothing_length, mass, density, area (m/ρ, computed
///                for output); [] = all; the correction matrix is kept only when listed or with []),
///                walls (false: also write the virtual particles once), raster_cell (m, 2-D; 0 = none:
///                depth/speed at each VTU time and max depth/speed over all outputs as ESRI .asc),
///                gauge_columns (fluid columns but depth, e.g. a plug-in's, sampled at every [[gauge]]: a column
///                <gauge>_<column> in gauges.csv; needs [[gauge]] tables), gauge_interval (s, 0 = every step),
///                flood_maps (bool, 2-D: systems/output/flood_maps.hpp), map_format (geotiff | asc), map_interval
///                (s, 0 = outputs only), map_arrival_depth (m, 0.01), map_origin = [x, y], map_cell, map_size =
///                [nx, ny] (the map grid; default the bed raster's)
///   plugins      (top level) = ["name", ...]: plug-ins whose systems join the step pipeline, in this order
///   [plugin.<name>]  that plug-in's keys (booleans, integers, numbers, strings or arrays of numbers), handed
///                to its systems as parameters; the plug-in must be in `plugins`. Which keys a plug-in
///                accepts and their types are checked against the system registry by the simulation.
///   [reference]  type = none | ritter | stoker | lake_at_rest | thacker | gauges | gauge_peaks | uniform_flow |
///                steady_flow; gauge_peaks: file (CSV: gauge, max_surface_m, arrival_s), arrival_depth (0.005 m);
///                uniform_flow: depth, velocity (the normal flow), steady_flow: discharge, downstream_depth (the
///                frictionless subcritical steady state over the bed, by Bernoulli); both: x = [min, max] (the
///                stretch compared, along y = domain centre), after (s: observations from then on are compared); gauges: file (CSV with
///                time_s and <name>_m columns, relative to the case), arrival_depth (0.005 m);
///                ritter/stoker: dam (x0), depth_left,
///                depth_right (stoker), min_depth (m: samples where the exact depth is below are left out);
///                lake_at_rest: surface; thacker: centre = [x, y], radius (a), height (h0), amplitude (ζ).
/// Command-line overrides `--set table.key=value` are applied before validation (value parsed as TOML,
/// or taken as a string when it is not valid TOML).

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/system_registry.hpp"
#include "systems/setup/geometry/polygon.hpp"
#include "systems/setup/raster/raster_grid.hpp"

namespace swsph::systems {

/// A fluid region: a rectangle (by default on the fitted generator lattice of scheme.md §4), a polygon or a
/// circle (on the lattice rule of systems/setup/geometry/lattice.hpp), clipped against the domain and the walls.
struct fluid_block {
  std::string shape = "rectangle";                    ///< rectangle | polygon | circle | surface_file
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;  ///< rectangle extent; polygon and circle: bounding box [m]
  std::vector<geometry::point> polygon;               ///< polygon: vertices (either winding)
  std::vector<std::vector<geometry::point>> holes;    ///< polygon (from a polygon_file): its holes (dry)
  geometry::circle circle;                            ///< circle: centre and radius
  std::string lattice;                                ///< "" (rectangle: fitted lattice) | square | hexagonal
  double spacing = 0;                                 ///< requested spacing Δ [m]
  std::optional<double> depth;                        ///< depth [m], or
  std::vector<double> surface;                        ///< η: one value, [left, right] (1-D) or [sw, se, nw, ne]
  double u = 0, v = 0;                                ///< initial velocity [m/s]
  /// Fit the particle masses so that the SPH depth reproduces the given depth/surface (water at rest on real
  /// terrain); absent in the file: true for a region given by its surface (surface, surface_file) over a raster or
  /// file bed, false otherwise (resolved by the reader).
  std::optional<bool> fit_depth;
  double min_depth = 0;  ///< lattice points whose initial depth is at most this start dry [m]
  std::string surface_file;  ///< surface_file region: the raster of the surface elevation (water where η > b)
  std::shared_ptr<const raster::raster_grid> surface_grid;  ///< surface_file: the raster as read
  std::string key;     ///< the table it came from, e.g. "fluid[2]" ("" : "fluid[<index in case_config::fluid>]")
  std::string source;  ///< one polygon of a polygon_file: "lakes.geojson feature 4" ("" otherwise)
  /// The table's key ("fluid[2]"; `index` is its place in case_config::fluid, used when `key` is empty).
  std::string table_key(std::size_t index) const { return key.empty() ? "fluid[" + std::to_string(index) + "]" : key; }
  /// How messages name it: "fluid[2]" or "fluid[2] (lakes.geojson feature 4)".
  std::string name(std::size_t index) const { return table_key(index) + (source.empty() ? "" : " (" + source + ")"); }
};

/// A straight wall of virtual boundary particles.
struct wall_segment {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< end points (1-D: x0 = x1 = wall position, y = 0)
  double nx = 0, ny = 0;                  ///< unit normal into the fluid
  double spacing = 0;                     ///< requested spacing Δv
  bool extend_start = false, extend_end = false;  ///< corner markers
  /// At a convex joint of a polyline (the next segment turns towards the fluid: extend_* set by the reader),
  /// the unit fluid-side normal of the segment meeting this one at (x0, y0) resp. (x1, y1); 0 elsewhere. The
  /// images this segment's virtual particles put behind that other wall count half (virtual_images.hpp).
  double start_other_nx = 0, start_other_ny = 0, end_other_nx = 0, end_other_ny = 0;
  std::size_t table = 0;                  ///< index of the [[wall]] table it comes from (messages)
  std::size_t part = 0;                   ///< segment of that table's polyline (0 for a straight wall)
  std::size_t ring = 0;                   ///< closure walls (table == closure_wall): the ring of the valid area
  std::string source;                     ///< walls from a vector file: "buildings.geojson feature 3" (messages)
};

/// wall_segment::table of the walls that close a raster domain along its valid-data area ([bed] closure).
inline constexpr std::size_t closure_wall = static_cast<std::size_t>(-1);

/// A closed wall polygon and the side its fluid is on (the fluid regions are clipped against it).
struct wall_outline {
  std::vector<geometry::point> vertices;  ///< the polygon (either winding)
  bool fluid_inside = true;               ///< a tank (fluid inside) or an obstacle (fluid outside)
  std::string key;                        ///< the table it came from, e.g. "wall[2]" (messages, the set-up log)
};

/// The bed definition.
struct bed_config {
  std::string profile;                     ///< flat | plane | blocks | cosine_hump | paraboloid | file
  double spacing = 0;                      ///< bed particle spacing (raster: 0 = one particle per valid cell)
  double h_over_dx = 1.2;                  ///< c_b
  double manning = 0;                      ///< n
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;  ///< extent
  double elevation = 0;                    ///< flat; plane: b at the origin
  double slope_x = 0, slope_y = 0;         ///< plane: ∂b/∂x, ∂b/∂y
  double centre_x = 0, centre_y = 0;       ///< hump (x) / paraboloid centre
  double width = 0, height = 0, radius = 0;  ///< hump width/height; paraboloid radius a and height z0
  std::string file;                        ///< file / raster profile: path resolved against the case folder
  int band = 1;                            ///< raster profile: the band (1-based)
  std::shared_ptr<const raster::raster_grid> grid;  ///< raster profile: the raster as read (shared by copies)
  std::string closure = "walls";           ///< raster: walls along the valid-data area | none
  double closure_spacing = 0;              ///< raster: particle spacing of the closure walls [m]
  double closure_inset = 0;                ///< raster: the closure runs this far inside the valid area [m]
  double closure_rounding = 0;             ///< raster: radius of the opening that rounds its corners [m]
  bool manning_given = false;              ///< `manning` was written (a file bed's column is then replaced)
  std::string manning_file;                ///< raster: a raster of Manning's n (nodata cells take `manning`)
  std::shared_ptr<const raster::raster_grid> manning_grid;  ///< that raster as read
  bool particles = false;                  ///< flat: generate bed particles anyway (as the seed does)
  /// blocks: rectangles (or polygons) raised by `height` above the base elevation (overtoppable obstacles).
  struct block {
    double x_min, x_max, y_min, y_max, height;  ///< the rectangle (a polygon block: its polygons' bounding box)
    std::vector<geometry::holed_polygon> shapes;  ///< polygon blocks: the polygons (empty: the rectangle)
  };
  std::vector<block> blocks;               ///< blocks profile
};

/// A [[manning]] table: Manning's n inside polygons (land use), overriding the bed's n at the bed particles inside.
struct manning_zone {
  std::vector<geometry::holed_polygon> shapes;  ///< the polygons (a polygon_file may give many)
  double n = 0;                                 ///< Manning's n inside them
  std::string key;                              ///< "manning[2]" (the set-up log, messages)
};

/// A vector file a case reads (its CRS is checked against the case's rasters and other vector files).
struct vector_source {
  std::string key;      ///< the key that names it, e.g. "wall[3].polygon_file"
  std::string file;     ///< the file (resolved against the case folder)
  std::string crs_wkt;  ///< its layer's CRS ("" : none)
};

/// The analytical or measured reference a case is compared with.
struct reference_config {
  std::string type = "none";               ///< none | ritter | stoker | lake_at_rest | thacker | gauges | gauge_peaks |
                                           ///< uniform_flow | steady_flow | weir_drain
  std::string file;                        ///< gauges: measured series (CSV time_s, <gauge>_m ...); gauge_peaks:
                                           ///< per gauge the measured maximum surface and arrival time
  double arrival_depth = 0.005;            ///< gauges: depth that marks the wave's arrival [m]
  double dam = 0, depth_left = 0, depth_right = 0, min_depth = 0;  ///< dam breaks
  double surface = 0;                      ///< lake at rest; weir_drain: the reservoir's surface at t = 0
  std::string crest_gauge;                 ///< weir_drain: the gauge at the crest (its bed is the crest elevation)
  double centre_x = 0, centre_y = 0, radius = 0, height = 0, amplitude = 0;  ///< Thacker
  double depth = 0, velocity = 0;          ///< uniform_flow: normal depth and velocity
  double discharge = 0, downstream_depth = 0;  ///< steady_flow: q and the depth at the downstream end
  double x_min = 0, x_max = 0;             ///< uniform_flow / steady_flow: compared stretch; weir_drain: reservoir
  double after = 0;                        ///< uniform_flow / steady_flow / weir_drain: compare from then on
};

/// An open boundary (scheme.md §16): a segment with two layers of buffer particles outside it, driven by a
/// constant or tabulated condition (linear in time; NaN = not given at all).
struct open_boundary_config {
  std::string kind;                         ///< inflow (velocity or discharge imposed) | outflow (depth imposed)
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;    ///< segment end points
  double nx = 0, ny = 0;                    ///< unit normal into the domain
  double spacing = 0;                       ///< buffer spacing Δ_k (normal to the boundary)
  double min_distance = 0;                  ///< δ_min
  std::vector<double> times;                ///< table times (one row for a constant condition)
  std::vector<double> depth, velocity, discharge;  ///< table columns (NaN where not given)
  std::string series;                       ///< the series file, if any (for messages)
  /// Length of the segment.
  double length() const;
  /// Linear interpolation of a column at time t (clamped to the table).
  double at(const std::vector<double>& column, double t) const;
};

/// Particle splitting (scheme.md §17).
struct splitting_config {
  bool enabled = false;        ///< a [splitting] table is present
  double eta = 0.4;            ///< daughter distance ratio ε
  double alpha = 0.9;          ///< smoothing ratio α_s
  double min_depth = 1e-4;     ///< minimum depth for splitting [m]
  double area_ratio = 0.9;     ///< default trigger: area > ratio × the reference area
  /// The reference area: "largest_initial" (the seed's: the largest initial m/ρ among the particles of the
  /// block) or "lattice" (the block's lattice cell, Δ² or Δ in 1-D: a block whose masses were fitted, e.g. water
  /// from a surface raster, has outliers of several Δ² at its walls that would otherwise set every trigger).
  std::string reference = "largest_initial";
  double velocity_ratio = 1;   ///< bound on d_c/d_k in the daughters' velocity rescale (1: the parent's velocity)
  struct zone {
    double x_min, x_max, y_min, y_max, area_ratio;  ///< rectangle (a polygon zone: its bounding box) and trigger ratio
    std::vector<geometry::polygon_rings> polygons;  ///< a polygon zone (`polygon` / `polygon_file`); empty: the rectangle
  };
  std::vector<zone> zones;     ///< refinement zones
};

/// Load balance of a run over several MPI ranks ([mpi]; engine/load_balance.hpp).
struct mpi_config {
  int rebalance_every = 20;            ///< measure the imbalance every N steps (0: never rebalance)
  double rebalance_threshold = 0.10;   ///< repartition when max/mean − 1 exceeds this
  std::string balance_by = "particles";  ///< particles | neighbours (1 + the pair count)
  std::string decomposition = "bisection";  ///< bisection (engine::make_bisection) | hilbert (Zoltan HSFC)
  double halo_margin = 0.1;            ///< the halo chosen this fraction wider and kept between steps (0: rebuilt)
};

/// Particle merging (scheme.md §18).
struct merging_config {
  bool enabled = false;        ///< a [merging] table is present
  double area_ratio = 0.5;     ///< default trigger: area < ratio × largest initial area
  std::vector<splitting_config::zone> zones;  ///< merge zones (rectangle and trigger ratio)
};

/// A point gauge (depth, surface, velocity time series).
struct gauge_config {
  std::string name;  ///< snake_case name (column prefix, metric prefix)
  double x = 0, y = 0;  ///< position [m]
  std::string measured;  ///< column of the measured series compared with it (default <name>_m)
  std::string key;       ///< where it was given, for messages: "gauge[2]" or "gauge[0].file (points.csv:4, ...)"
};

/// Field output (ParaView files and rasters).
struct output_config {
  bool vtu = true;                  ///< write fluid_NNNN.vtu + fluid.pvd
  std::vector<double> vtu_times;    ///< when (empty: every output stop)
  /// Fluid columns of the VTU and particle CSV files (`area` = m/ρ is computed for output).
  std::vector<std::string> columns = {"particle_id", "depth", "surface_elevation", "velocity_x", "velocity_y",
                                      "bed_elevation", "smoothing_length", "mass", "density", "area"};
  bool walls = false;               ///< also write virtual.vtu (once)
  double raster_cell = 0;           ///< 2-D: ESRI ASCII rasters with this cell (0: none)
  std::vector<std::string> gauge_columns;  ///< extra fluid columns sampled at every gauge
  double gauge_interval = 0;        ///< gauges are sampled at least this far apart in time [s] (0: every step)
  bool flood_maps = false;          ///< 2-D: flood maps (max depth, speed, surface, arrival, final depth, hazard)
  std::string map_format = "geotiff";  ///< geotiff | asc
  double map_interval = 0;          ///< maps sampled at every output and at least this often [s] (0: outputs only)
  double map_arrival_depth = 0.01;  ///< depth that marks the arrival on flood_arrival_time [m]
  double map_x0 = 0, map_y0 = 0, map_cell = 0;  ///< the map grid's lower-left corner and cell (0: the bed raster's)
  int map_nx = 0, map_ny = 0;       ///< the map grid's size
};

/// A probe line: depth, surface and velocity at evenly spaced points between two ends, at every output.
struct probe_config {
  std::string name;                     ///< snake_case name (file probe_<name>.csv)
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< end points
  int points = 0;                       ///< number of points (>= 2)
};

/// A parsed, validated case.
struct case_config {
  std::string path;         ///< file it came from
  std::string source;       ///< the case file's text (stored in checkpoints)
  std::vector<std::string> overrides;  ///< --set overrides applied
  std::string name;         ///< [case].name
  std::string description;  ///< [case].description
  int dimension = 2;        ///< 1 or 2
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;  ///< domain
  double t_end = 0;                     ///< end time [s]
  double output_interval = 0;           ///< output interval [s]
  std::vector<double> output_times;     ///< extra output times [s]
  double gravity = 9.81;                ///< g
  double water_density = 1000;          ///< ρw
  std::string kernel = "cubic_spline";  ///< kernel name
  std::string stabiliser = "riemann";   ///< stabiliser name
  bool muscl = true;                    ///< MUSCL reconstruction
  std::string riemann_weight = "pair";  ///< the Riemann pressure's density weight: particle | pair
  double viscosity_alpha = 2.0;         ///< Monaghan α
  double cfl = 0.4;                     ///< Courant number
  double dt_max = 10;                   ///< maximum / fixed step
  bool fixed_step = false;              ///< fixed step
  double newton_tolerance = 1e-3;       ///< Newton tolerance
  int newton_max_iterations = 50;       ///< Newton k_max
  int newton_every = 1;                 ///< Newton every N steps
  double h_over_dx = 1.2;               ///< smoothing-length coefficient c_h
  double friction_min_depth = 1e-3;     ///< friction floor
  std::string friction = "implicit";    ///< Manning friction: "implicit" (leap-frog kick) | "explicit" (seed)
  std::string pressure = "symmetric";   ///< pressure term: "symmetric" (seed) | "surface_gradient"
  double surface_gradient_slope = 0.01;  ///< s0 of the surface-gradient pressure's weight
  double fit_tolerance = -1;            ///< fit_depth stops below this error [m]; < 0: 2 mm + 1e-5 of the deepest
  int sort_every = 20;                  ///< cell re-sort every N steps
  double sort_displacement = 0.5;       ///< or when a particle moved this fraction of a cell
  double sort_new_fraction = 0.01;      ///< or after a structural change that created this share of rows
  double search_skin = 1.05;            ///< neighbour-list skin
  bool canonical_order = false;         ///< neighbours summed in id order (forced on over several ranks)
  double min_depth = 1e-3;              ///< h <= h0·max(1, (d0/min_depth)^{1/d_m}) (the law down to it; 0: off)
  double h_cap_factor = 0;              ///< h <= h_cap_factor·h0 (0: none; given alone, min_depth is off)
  double h_growth_limit = 2;            ///< per step h <= h_growth_limit·max(starting h, predicted h) (0: none)
  std::optional<bed_config> bed;        ///< bed particles (none: flat frictionless bed at 0)
  std::vector<manning_zone> manning_zones;  ///< [[manning]] polygons, in file order (a later one wins)
  std::vector<vector_source> vector_files;  ///< the vector files read (CRS checks)
  std::vector<fluid_block> fluid;       ///< fluid blocks
  std::vector<wall_segment> walls;      ///< walls
  std::vector<wall_outline> wall_outlines;  ///< the closed wall polygons (walls holds their segments too)
  reference_config reference;           ///< reference for metrics
  splitting_config splitting;           ///< particle splitting
  merging_config merging;               ///< particle merging
  mpi_config mpi;                       ///< load balance over MPI ranks
  std::vector<gauge_config> gauges;     ///< point gauges
  output_config output;                 ///< field output
  std::vector<probe_config> probes;     ///< probe lines
  std::vector<open_boundary_config> open_boundaries;  ///< open boundaries (2-D)
  std::vector<std::string> plugins;     ///< enabled plug-ins, in order
  /// [plugin.<name>] tables of the enabled plug-ins (an empty table for one without), each with its source
  /// set to this file and the prefix "plugin.<name>." so errors name the key.
  std::map<std::string, engine::parameters> plugin_parameters;
};

/// The reference of every table and key (Markdown, docs/case_reference.md), from the reader's own key table.
std::string case_key_reference();

/// Reads and validates `path` with `overrides` ("table.key=value"); throws engine::input_error.
case_config load_case(const std::string& path, const std::vector<std::string>& overrides = {});
/// Same from the case text itself (checkpoints carry it); `path` names it in errors and resolves data files.
case_config load_case_text(const std::string& text, const std::string& path,
                           const std::vector<std::string>& overrides = {});

/// One gauge of a gauge_peaks reference: the measured maximum surface elevation and arrival time.
struct gauge_peak {
  std::string name;          ///< lower-cased ("S6" → "s6"), as [[gauge]] file names gauges
  double max_surface = 0;    ///< measured maximum water-surface elevation [m]
  double arrival = 0;        ///< measured arrival time of the front [s]
};
/// The rows of a gauge_peaks file, or why it cannot be read.
struct gauge_peaks_file {
  std::vector<gauge_peak> rows;
  std::string error;  ///< "" when read; else names the file (and line) and what is wrong
};
/// Reads a CSV with a header naming `gauge` (or `name`), `max_surface_m` and `arrival_s` columns (others ignored).
gauge_peaks_file read_gauge_peaks(const std::string& file);

/// Output stop times of a case: every output_interval, the output_times, and the end, sorted and unique.
std::vector<double> output_stops(const case_config& c);

}  // namespace swsph::systems
