#pragma once
/// \file cell_grid.hpp
/// Uniform cell binning (Cabana's linked cell list): a counting sort by cell key gives a permutation
/// (`order`: particles listed cell by cell) and per-cell offsets. Computing the order is separate from
/// applying it: the cell-sort system hands `order` to particle_store::reorder, the neighbour search walks
/// cell ranges. Cells are square, at least the requested size, over the points' bounding box; no fixed-size
/// per-cell arrays, and the cell count is capped near the point count so a stray particle cannot make the
/// grid explode.

#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "engine/parallel.hpp"
#include "engine/real.hpp"
#include "engine/scratch.hpp"

namespace swsph::engine {

/// A binned point set.
class cell_grid {
 public:
  /// Bins the points (x[i], y[i]) into cells of side >= min_cell. `what` names the set in errors
  /// (a non-finite coordinate is reported with the particle index).
  void build(std::span<const real> x, std::span<const real> y, real min_cell, parallel& par,
             const std::string& what = "particles");

  /// Cell side.
  real cell_size() const { return cell_; }
  /// Cells along x and y.
  int nx() const { return nx_; }
  /// Cells along y (1 for 1-D data).
  int ny() const { return ny_; }
  /// Lower-left corner.
  real x0() const { return x0_; }
  /// Lower-left corner.
  real y0() const { return y0_; }
  /// Point indices, cell by cell (stable inside a cell).
  std::span<const std::uint32_t> order() const { return order_; }
  /// start[c] .. start[c+1] is cell c's range in order(); size nx*ny + 1.
  std::span<const std::uint32_t> cell_start() const { return start_; }
  /// Cell key (cy*nx + cx) of each point.
  std::span<const std::uint32_t> keys() const { return key_; }

  /// For a grid that lives for one pass: takes its arrays (keys, order, cell starts) from the std::uint32_t
  /// slots 0-2 of `pool` before build(), so the pass reuses the capacity another system's grid left there.
  void borrow(scratch& pool) {
    key_ = pool.take<std::uint32_t>(0);
    order_ = pool.take<std::uint32_t>(1);
    start_ = pool.take<std::uint32_t>(2);
  }
  /// Gives the arrays back to `pool` after the pass; the grid is then empty (no points).
  void give_back(scratch& pool) {
    pool.give<std::uint32_t>(0, std::move(key_));
    pool.give<std::uint32_t>(1, std::move(order_));
    pool.give<std::uint32_t>(2, std::move(start_));
    key_.clear();
    order_.clear();
    start_.clear();
  }

  /// Cell coordinates (unclamped, may lie outside the grid) of a point.
  std::pair<long, long> cell_of(real x, real y) const {
    return {static_cast<long>(std::floor((x - x0_) * inv_cell_)), static_cast<long>(std::floor((y - y0_) * inv_cell_))};
  }
  /// Calls f(j) for every binned point j in the (2R+1)x(2R+1) cells around (x, y) (which may lie outside
  /// the grid); R = 1 is the usual 3x3 stencil.
  template <class F>
  void for_each_candidate(real x, real y, long R, F&& f) const {
    if (order_.empty()) return;
    const auto [cx, cy] = cell_of(x, y);
    const long xa = std::max(0L, cx - R), xb = std::min<long>(nx_ - 1, cx + R);
    const long ya = std::max(0L, cy - R), yb = std::min<long>(ny_ - 1, cy + R);
    if (xa > xb || ya > yb) return;
    for (long r = ya; r <= yb; ++r) {
      const std::uint32_t b = start_[static_cast<std::size_t>(r * nx_ + xa)];
      const std::uint32_t e = start_[static_cast<std::size_t>(r * nx_ + xb + 1)];
      for (std::uint32_t k = b; k < e; ++k) f(order_[k]);
    }
  }
  /// The 3x3 stencil.
  template <class F>
  void for_each_candidate(real x, real y, F&& f) const {
    for_each_candidate(x, y, 1, std::forward<F>(f));
  }

 private:
  real x0_ = 0, y0_ = 0, cell_ = 1, inv_cell_ = 1;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> key_, order_, start_;
};

}  // namespace swsph::engine
