#pragma once
/// \file raster_output.hpp
/// Gridded output of the fluid state: Shepard SPH interpolation (scatter form, kernel h_j, weights
/// V_j W(r, h_j) with V_j = m_j/ρ_j, through systems::shepard_sampler) of depth and speed at the nodes of a square
/// raster, the running maxima over all samples (flood-hazard maps), and ESRI ASCII grid files (.asc).
///
/// A node whose Shepard sum Σ V_j W is ≤ 0.5 (less than half covered by particles) is dry and reads NODATA
/// (-9999 in the file, NaN in memory). Speed is the magnitude of the interpolated velocity, |(ū, v̄)|.

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "systems/output/shepard_sampler.hpp"
#include "engine/parallel.hpp"
#include "engine/real.hpp"
#include "systems/kernels/kernels.hpp"

namespace swsph::systems {

/// A raster of nx × ny square cells of side `cell`; node (i, j) lies at the cell centre
/// (x0 + i·cell, y0 + j·cell), j = 0 the southernmost row.
struct raster_grid {
  double x0 = 0;       ///< x of the first node (centre of the south-west cell) [m]
  double y0 = 0;       ///< y of the first node [m]
  double cell = 1;     ///< cell side [m]
  std::size_t nx = 0;  ///< nodes along x
  std::size_t ny = 0;  ///< nodes along y
};

/// The raster over [x_min, x_max] × [y_min, y_max] with cells close to `cell`: per axis n = lattice_count(L,
/// cell) (the particle lattice rule, scheme.md §4), nodes at cell centres. The cells must be square, so the
/// side is the larger of L_x/n_x and L_y/n_y (≤ `cell`); the raster covers the domain exactly along that
/// axis and, centred, overhangs it by at most `cell`/2 at each end of the other. y_min = y_max gives one
/// row (1-D). Throws engine::input_error for a non-positive cell or an inverted or non-finite extent.
raster_grid raster_for_domain(double x_min, double x_max, double y_min, double y_max, double cell);

/// Which grid of a raster_accumulator to write.
enum class raster_field {
  depth,      ///< depth d at the last sample [m]
  speed,      ///< speed |u| at the last sample [m/s]
  max_depth,  ///< max of d over all samples [m]
  max_speed   ///< max of |u| over all samples [m/s]
};

/// Samples the fluid onto a raster_grid (2-D) and keeps the last and the maximum depth and speed per node.
class raster_accumulator {
 public:
  /// NODATA value written to .asc files for dry nodes.
  static constexpr double nodata = -9999;

  /// A raster on `grid`, interpolating with kernel `kernel` of support factor `support` (radius κ·h_j).
  /// Throws engine::input_error for an empty grid or a non-positive cell or support.
  raster_accumulator(const raster_grid& grid, kernel_kind kernel, real support);

  /// Interpolates depth and speed at every node from the particles (x, y, h, mass, density, depth, u, v:
  /// one entry per particle, all the same length), replacing the current grids and updating the maxima.
  /// A particle with density ≤ 0 is ignored. Throws std::invalid_argument if the lengths differ.
  void sample(engine::parallel& par, std::span<const real> x, std::span<const real> y,
              std::span<const real> h, std::span<const real> mass, std::span<const real> density,
              std::span<const real> depth, std::span<const real> u, std::span<const real> v);

  /// Writes grid `which` as an ESRI ASCII grid (rows north to south, NODATA_value -9999) at `path`,
  /// atomically (tmp + rename); throws engine::input_error naming the file if it cannot be written.
  void write_asc(const std::string& path, raster_field which) const;

  /// A restart: takes the maxima over the earlier samples from the max_depth and max_speed grids that an
  /// accumulator on the same raster wrote (write_asc); NODATA reads as never wet. Throws engine::input_error
  /// naming the file if it cannot be read or is of another raster.
  void resume_maxima(const std::string& max_depth_path, const std::string& max_speed_path);

  /// The raster.
  const raster_grid& grid() const { return grid_; }
  /// Node values of grid `which`, row by row from the south (index j·nx + i); NaN = dry / never wet.
  std::span<const double> values(raster_field which) const;
  /// Value of grid `which` at node (i, j), j = 0 the south row; NaN = dry.
  double at(raster_field which, std::size_t i, std::size_t j) const {
    return values(which)[j * grid_.nx + i];
  }
  /// Number of samples taken.
  std::size_t samples() const { return samples_; }

 private:
  raster_grid grid_;
  kernel_kind kernel_;
  real support_;
  std::size_t samples_ = 0;
  std::vector<double> depth_, speed_, max_depth_, max_speed_;
  shepard_sampler sampler_;  // particle binning, reused between samples
};

}  // namespace swsph::systems
