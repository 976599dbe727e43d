/// \file cell_grid.cpp
/// Counting sort of points by cell key.

#include "engine/cell_grid.hpp"

#include <algorithm>
#include <limits>

#include "engine/error.hpp"
#include "engine/scratch.hpp"

namespace swsph::engine {

void cell_grid::build(std::span<const real> x, std::span<const real> y, real min_cell, parallel& par,
                      const std::string& what) {
  const std::size_t n = x.size();
  if (!(min_cell > 0) || !std::isfinite(min_cell))
    throw lookup_error("cell grid for " + what + ": cell size must be positive and finite, got " +
                       std::to_string(min_cell));
  struct box {
    real xa, xb, ya, yb;
  };
  const real inf = std::numeric_limits<real>::infinity();
  const box bb = parallel_reduce(
      par, n, box{inf, -inf, inf, -inf}, [&](std::size_t i) { return box{x[i], x[i], y[i], y[i]}; },
      [](box a, box b) {
        // NaN-propagating min/max so a non-finite coordinate is caught below.
        auto mn = [](real u, real v) { return (u < v || std::isnan(u)) ? u : v; };
        auto mx = [](real u, real v) { return (u > v || std::isnan(u)) ? u : v; };
        return box{mn(a.xa, b.xa), mx(a.xb, b.xb), mn(a.ya, b.ya), mx(a.yb, b.yb)};
      });
  if (n && !(std::isfinite(bb.xa) && std::isfinite(bb.xb) && std::isfinite(bb.ya) && std::isfinite(bb.yb))) {
    for (std::size_t i = 0; i < n; ++i)
      if (!std::isfinite(x[i]) || !std::isfinite(y[i]))
        throw lookup_error("cell grid for " + what + ": particle " + std::to_string(i) +
                           " has a non-finite position (" + std::to_string(x[i]) + ", " + std::to_string(y[i]) +
                           ")");
  }
  cell_ = min_cell;
  x0_ = n ? bb.xa : 0;
  y0_ = n ? bb.ya : 0;
  const double span_x = n ? static_cast<double>(bb.xb - bb.xa) : 0.0;
  const double span_y = n ? static_cast<double>(bb.yb - bb.ya) : 0.0;
  auto cells_for = [&](double c) {
    return std::pair<double, double>{std::floor(span_x / c) + 1, std::floor(span_y / c) + 1};
  };
  // Cap the cell count near the particle count: larger cells stay correct (the 3x3 stencil still covers
  // the support), only less tight.
  const double cap = std::max<double>(16.0, 2.0 * static_cast<double>(n));
  for (auto [cx, cy] = cells_for(cell_); cx * cy > cap; std::tie(cx, cy) = cells_for(cell_))
    cell_ = static_cast<real>(cell_ * std::max(1.01, std::sqrt(cx * cy / cap)));
  const auto [cxn, cyn] = cells_for(cell_);
  nx_ = static_cast<int>(cxn);
  ny_ = static_cast<int>(cyn);
  inv_cell_ = real(1) / cell_;

  key_.resize(n);
  parallel_for(par, n, [&](std::size_t i) {
    const long cx = std::clamp<long>(static_cast<long>((x[i] - x0_) * inv_cell_), 0, nx_ - 1);
    const long cy = std::clamp<long>(static_cast<long>((y[i] - y0_) * inv_cell_), 0, ny_ - 1);
    key_[i] = static_cast<std::uint32_t>(cy * nx_ + cx);
  });
  const std::size_t cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  assign_keeping_room(start_, cells + 1, std::uint32_t(0));  // (the cells follow the particles' bounding box)
  for (std::size_t i = 0; i < n; ++i) ++start_[key_[i] + 1];
  for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  order_.resize(n);
  // Stable scatter, using start_ as running cursors, then restore.
  for (std::size_t i = 0; i < n; ++i) order_[start_[key_[i]]++] = static_cast<std::uint32_t>(i);
  for (std::size_t c = cells; c > 0; --c) start_[c] = start_[c - 1];
  start_[0] = 0;
}

}  // namespace swsph::engine
