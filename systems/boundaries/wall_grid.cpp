/// \file wall_grid.cpp
/// Binning of wall segments and the exact segment-segment test.

#include "systems/boundaries/wall_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace swsph::systems {

namespace {
double cross(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }
}  // namespace

std::optional<double> segment_hit(const wall_line& w, double px, double py, double qx, double qy) {
  if (w.x0 == w.x1 && w.y0 == w.y1) {  // 1-D wall point
    if ((px - w.x0) * (qx - w.x0) > 0) return std::nullopt;
    return qx != px ? std::clamp((w.x0 - px) / (qx - px), 0.0, 1.0) : 0.0;
  }
  const double rx = qx - px, ry = qy - py, sx = w.x1 - w.x0, sy = w.y1 - w.y0;
  // Orientations of p, q against the wall and of the wall's ends against p → q.
  const double d1 = cross(sx, sy, px - w.x0, py - w.y0), d2 = cross(sx, sy, qx - w.x0, qy - w.y0);
  const double d3 = cross(rx, ry, w.x0 - px, w.y0 - py), d4 = cross(rx, ry, w.x1 - px, w.y1 - py);
  const bool sides_pq = (d1 >= 0 && d2 <= 0) || (d1 <= 0 && d2 >= 0);
  const bool sides_w = (d3 >= 0 && d4 <= 0) || (d3 <= 0 && d4 >= 0);
  if (!sides_pq || !sides_w) return std::nullopt;
  const double den = cross(rx, ry, sx, sy);
  if (den != 0) return std::clamp(cross(w.x0 - px, w.y0 - py, sx, sy) / den, 0.0, 1.0);
  // Collinear: the first point of p → q on the wall.
  const double rr = rx * rx + ry * ry;
  if (rr == 0) return 0.0;
  const double t0 = ((w.x0 - px) * rx + (w.y0 - py) * ry) / rr, t1 = ((w.x1 - px) * rx + (w.y1 - py) * ry) / rr;
  const double lo = std::min(t0, t1), hi = std::max(t0, t1);
  if (hi < 0 || lo > 1) return std::nullopt;
  return std::max(0.0, lo);
}

wall_grid::wall_grid(std::vector<wall_line> walls) : walls_(std::move(walls)) {
  points_ = std::all_of(walls_.begin(), walls_.end(), [](const wall_line& w) { return w.x0 == w.x1 && w.y0 == w.y1; });
  if (points_ || walls_.empty()) return;
  double xmin = std::numeric_limits<double>::max(), ymin = xmin, xmax = -xmin, ymax = -xmin, dv = xmin;
  for (const auto& w : walls_) {
    xmin = std::min({xmin, w.x0, w.x1});
    xmax = std::max({xmax, w.x0, w.x1});
    ymin = std::min({ymin, w.y0, w.y1});
    ymax = std::max({ymax, w.y0, w.y1});
    if (w.spacing > 0) dv = std::min(dv, w.spacing);
  }
  const double extent = std::max(xmax - xmin, ymax - ymin);
  cell_ = dv < std::numeric_limits<double>::max() ? 2 * dv : extent / 256;
  constexpr double max_cells = 1 << 22;
  if (!(cell_ > 0)) cell_ = 1;
  while (((xmax - xmin) / cell_ + 3) * ((ymax - ymin) / cell_ + 3) > max_cells) cell_ *= 2;
  inv_cell_ = 1 / cell_;
  x0_ = xmin - cell_;
  y0_ = ymin - cell_;
  nx_ = static_cast<std::int64_t>(std::floor((xmax - x0_) / cell_)) + 2;
  ny_ = static_cast<std::int64_t>(std::floor((ymax - y0_) / cell_)) + 2;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;  // (cell, segment)
  std::vector<std::uint32_t> cells;
  for (std::uint32_t k = 0; k < walls_.size(); ++k) {
    const auto& w = walls_[k];
    const double len = std::hypot(w.x1 - w.x0, w.y1 - w.y0);
    const auto samples = static_cast<std::int64_t>(std::ceil(len / (0.5 * cell_))) + 1;
    cells.clear();
    for (std::int64_t s = 0; s <= samples; ++s) {
      const double f = static_cast<double>(s) / static_cast<double>(samples);
      const auto cx = static_cast<std::int64_t>(std::floor((w.x0 + f * (w.x1 - w.x0) - x0_) / cell_));
      const auto cy = static_cast<std::int64_t>(std::floor((w.y0 + f * (w.y1 - w.y0) - y0_) / cell_));
      for (std::int64_t jy = std::max<std::int64_t>(0, cy - 1); jy <= std::min(ny_ - 1, cy + 1); ++jy)
        for (std::int64_t jx = std::max<std::int64_t>(0, cx - 1); jx <= std::min(nx_ - 1, cx + 1); ++jx)
          cells.push_back(static_cast<std::uint32_t>(jy * nx_ + jx));
    }
    std::sort(cells.begin(), cells.end());
    cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
    for (auto c : cells) pairs.emplace_back(c, k);
  }
  std::sort(pairs.begin(), pairs.end());
  offset_.assign(static_cast<std::size_t>(nx_ * ny_) + 1, 0);
  for (const auto& pr : pairs) ++offset_[pr.first + 1];
  for (std::size_t c = 0; c + 1 < offset_.size(); ++c) offset_[c + 1] += offset_[c];
  index_.resize(pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) index_[k] = pairs[k].second;
}

template <class F>
void wall_grid::for_each_candidate(double px, double py, double qx, double qy, F&& f) const {
  if (points_) {
    for (std::uint32_t k = 0; k < walls_.size(); ++k) f(k);
    return;
  }
  // Samples at most c/2 apart. Called for every particle twice a step (the leap-frog's guard and the
  // crossing check), so the length is a square root, not std::hypot (a library call: 0.9 % of the DBDB
  // step), and the cells come from a product with 1/c: a last-bit difference in either moves a sample or a
  // cell boundary by far less than the c/4 margin of the binning, so the same segments are found.
  const double rx = qx - px, ry = qy - py;
  std::int64_t last = -1;
  auto visit = [&](double sx, double sy) {
    const double cx = std::floor((sx - x0_) * inv_cell_), cy = std::floor((sy - y0_) * inv_cell_);
    if (!(cx >= 0 && cy >= 0 && cx < static_cast<double>(nx_) && cy < static_cast<double>(ny_))) return;
    const std::int64_t c = static_cast<std::int64_t>(cy) * nx_ + static_cast<std::int64_t>(cx);
    if (c == last) return;
    last = c;
    for (std::uint32_t k = offset_[static_cast<std::size_t>(c)]; k < offset_[static_cast<std::size_t>(c) + 1]; ++k)
      f(index_[k]);
  };
  // A move of at most c/2 (nearly every one: a step moves a particle a fraction of h, c is 2Δ) is sampled
  // at its two ends only, as the loop below does with one interval, without its square root, ceil and
  // divisions (the two queries a particle a step were 4-5 % of the DBDB 0.005 m profile). At the c/2
  // boundary the test may round the other way than ceil(len·2/c) ≤ 1: either sampling finds every segment
  // the move can cross.
  const double len2 = rx * rx + ry * ry;
  if (len2 * (4 * inv_cell_ * inv_cell_) <= 1) {
    visit(px, py);
    visit(px + rx, py + ry);
    return;
  }
  const double len = std::sqrt(len2);
  const auto samples = static_cast<std::int64_t>(std::ceil(len * (2 * inv_cell_)));
  for (std::int64_t s = 0; s <= samples; ++s) {
    const double t = static_cast<double>(s) / static_cast<double>(samples);
    visit(px + t * rx, py + t * ry);
  }
}

bool wall_grid::crosses(double px, double py, double qx, double qy) const {
  bool hit = false;
  for_each_candidate(px, py, qx, qy, [&](std::uint32_t k) {
    if (!hit && segment_hit(walls_[k], px, py, qx, qy)) hit = true;
  });
  return hit;
}

bool wall_grid::near(double px, double py, double r) const {
  auto dist = [&](const wall_line& w) {
    const double tx = w.x1 - w.x0, ty = w.y1 - w.y0, len2 = tx * tx + ty * ty;
    const double s = len2 > 0 ? std::clamp(((px - w.x0) * tx + (py - w.y0) * ty) / len2, 0.0, 1.0) : 0.0;
    return std::hypot(px - w.x0 - s * tx, py - w.y0 - s * ty);
  };
  if (points_) return std::any_of(walls_.begin(), walls_.end(), [&](const wall_line& w) { return dist(w) < r; });
  // Every cell that a point within r of (px, py) can lie in.
  const auto lo_x = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::floor((px - r - x0_) / cell_)));
  const auto hi_x = std::min<std::int64_t>(nx_ - 1, static_cast<std::int64_t>(std::floor((px + r - x0_) / cell_)));
  const auto lo_y = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::floor((py - r - y0_) / cell_)));
  const auto hi_y = std::min<std::int64_t>(ny_ - 1, static_cast<std::int64_t>(std::floor((py + r - y0_) / cell_)));
  for (std::int64_t cy = lo_y; cy <= hi_y; ++cy)
    for (std::int64_t cx = lo_x; cx <= hi_x; ++cx) {
      const auto c = static_cast<std::size_t>(cy * nx_ + cx);
      for (std::uint32_t k = offset_[c]; k < offset_[c + 1]; ++k)
        if (dist(walls_[index_[k]]) < r) return true;
    }
  return false;
}

std::optional<wall_hit> wall_grid::first_hit(double px, double py, double qx, double qy) const {
  std::optional<wall_hit> best;
  for_each_candidate(px, py, qx, qy, [&](std::uint32_t k) {
    if (auto t = segment_hit(walls_[k], px, py, qx, qy))
      if (!best || *t < best->t || (*t == best->t && k < best->wall)) best = wall_hit{*t, k};
  });
  return best;
}

}  // namespace swsph::systems
