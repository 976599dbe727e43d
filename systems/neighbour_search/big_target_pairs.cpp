/// \file big_target_pairs.cpp
/// The pairs of big targets that the sources' own stencils miss (neighbour_builder::find_big_pairs; scheme.md
/// §7): each big target walks its own support, then the pairs are sorted by source.

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "engine/scratch.hpp"
#include "engine/simd.hpp"
#include "systems/neighbour_search/neighbour_search.hpp"
#include "systems/neighbour_search/search_tuning.hpp"

namespace swsph::systems {

using namespace search_tuning;

void neighbour_builder::find_big_pairs(engine::parallel& par, const point_cloud& src, const point_cloud& tgt,
                                       search_criterion crit, real support, bool same_set, real skin_src,
                                       real skin_tgt, const std::string& what) {
  const std::size_t n = src.x.size();
  const real c = grid_.cell_size();
  const auto nx = static_cast<std::uint32_t>(grid_.nx());
  const auto keys = grid_.keys();
  const bool uses_src_h = crit != search_criterion::target_h;
  const real s2 = support * support;
  // The sources binned: within one set the target grid itself, else a grid of the sources.
  if (!same_set) src_grid_.build(src.x, src.y, c, par, "sources searching " + what);
  const engine::cell_grid& sg = same_set ? grid_ : src_grid_;
  const real sc = sg.cell_size();
  const std::size_t nb = big_.size();
  const std::size_t nblk = (nb + big_block - 1) / big_block;
  if (big_hits_.size() < nblk) big_hits_.resize(nblk);
  // Within one set under the symmetric criterion (the fluid-fluid lists), the walk reads the grid-ordered
  // copies gx_, gy_, gh_ (gh_ = the sources' scaled h there) a vector at a time: a candidate goes on to the
  // exact test below only when it is near (r² within 64 ulps of the criterion's bound, a superset that no
  // rounding or contraction of r² can shrink) and outside its own stencil (cells and reach computed by the
  // same operations as the exact test: floor((x − x0)/c), max(2, ceil(κ h_i / c))). Same pairs as the
  // scalar walk, which now only the sources that miss j reach (on DBDB the candidates near j are nearly all
  // inside their own stencils).
  const bool vector_walk = same_set && crit == search_criterion::symmetric && skin_src == skin_tgt &&
                           src.x.data() == tgt.x.data() && src.y.data() == tgt.y.data() &&
                           src.h.data() == tgt.h.data() && gh_.size() >= keys.size();
  const auto gorder = grid_.order();
  const auto gstart = grid_.cell_start();
  // Each big target j walks the sources within κ·h_j of it (its own stencil) and keeps those whose own
  // stencil misses j but that pass the criterion: the pairs the sources' stencils cannot see.
  // Blocks shared out in runs of about equal walk (a big target's stencil has (2 R_j + 1)^2 cells, and R_j
  // varies several-fold), so that OpenMP's static share is balanced too.
  engine::balanced_runs(nblk, fill_runs_per_thread * static_cast<std::size_t>(par.threads()), [&](std::size_t b) {
    double cells = 0;
    for (std::size_t k = b * big_block; k < std::min(nb, (b + 1) * big_block); ++k) {
      const double r = std::ceil(static_cast<double>(support * skin_tgt * tgt.h[big_[k]] / sc));
      cells += (2 * r + 1) * (2 * r + 1);
    }
    return cells;
  }, big_run_);
  par.for_range(big_run_.size() - 1, 1, [&](std::size_t r0, std::size_t r1) {
    for (std::size_t b = big_run_[r0]; b < big_run_[r1]; ++b) {
      auto& hits = big_hits_[b];
      hits.clear();
      const std::size_t last = std::min(nb, (b + 1) * big_block);
      for (std::size_t k = b * big_block; k < last; ++k) {
        const std::uint32_t j = big_[k];
        const real hj = skin_tgt * tgt.h[j];
        const long jx = static_cast<long>(keys[j] % nx), jy = static_cast<long>(keys[j] / nx);
        const long Rj = static_cast<long>(std::ceil(support * hj / sc));
        auto test = [&](std::uint32_t i) {
          if (i >= n || (same_set && i == j)) return;  // the sources may be a prefix of the targets
          const real xi = src.x[i], yi = src.y[i];
          const real hi = uses_src_h ? skin_src * src.h[i] : real(0);
          const long R = uses_src_h ? std::max(min_reach, static_cast<long>(std::ceil(support * hi / c))) : min_reach;
          const auto [cx, cy] = grid_.cell_of(xi, yi);
          if (std::abs(jx - cx) <= R && std::abs(jy - cy) <= R) return;  // i's own stencil tests j
          const real dx = xi - tgt.x[j], dy = yi - tgt.y[j];
          const real r2 = dx * dx + dy * dy;
          const real h = crit == search_criterion::symmetric ? std::max(hi, hj) : hj;
          if (r2 < s2 * h * h) hits.push_back({i, big_rank_[k]});
        };
        if (!vector_walk) {
          sg.for_each_candidate(tgt.x[j], tgt.y[j], Rj, test);
          continue;
        }
        using engine::vreal;
        const auto [gcx, gcy] = grid_.cell_of(tgt.x[j], tgt.y[j]);
        const long xa = std::max(0L, gcx - Rj), xb = std::min<long>(nx - 1, gcx + Rj);
        const long ya = std::max(0L, gcy - Rj), yb = std::min<long>(grid_.ny() - 1, gcy + Rj);
        const vreal vxj = tgt.x[j], vyj = tgt.y[j], vhj = hj, vjx = static_cast<real>(jx), vjy = static_cast<real>(jy);
        const vreal vx0 = grid_.x0(), vy0 = grid_.y0(), vinv = real(1) / c, vc = c, vmin = static_cast<real>(min_reach);
        const real bound = s2 * (1 + 64 * std::numeric_limits<real>::epsilon());
        for (long row = ya; xa <= xb && row <= yb; ++row) {
          const std::uint32_t kb = gstart[static_cast<std::size_t>(row * nx + xa)];
          const std::uint32_t ke = gstart[static_cast<std::size_t>(row * nx + xb + 1)];
          for (std::uint32_t q = kb; q < ke; q += static_cast<std::uint32_t>(engine::lanes)) {
            vreal gx, gy, gh;
            gx.copy_from(gx_.data() + q, engine::stdx::element_aligned);
            gy.copy_from(gy_.data() + q, engine::stdx::element_aligned);
            gh.copy_from(gh_.data() + q, engine::stdx::element_aligned);
            const vreal dx = gx - vxj, dy = gy - vyj;
            const vreal r2 = dx * dx + dy * dy, hm = engine::vmax(gh, vhj);
            const vreal R = engine::vmax(vmin, engine::stdx::ceil(support * gh / vc));
            const vreal cx = engine::stdx::floor((gx - vx0) * vinv), cy = engine::stdx::floor((gy - vy0) * vinv);
            const auto seen = engine::stdx::abs(vjx - cx) <= R && engine::stdx::abs(vjy - cy) <= R;
            std::uint32_t bits = engine::lane_bits(r2 < bound * hm * hm && !seen);
            if (ke - q < engine::lanes) bits &= (std::uint32_t(1) << (ke - q)) - 1;
            for (; bits; bits &= bits - 1) test(gorder[q + static_cast<std::uint32_t>(std::countr_zero(bits))]);
          }
        }
      }
    }
  });
  // Counting sort by source (blocks in order, offsets used as cursors and shifted back), then each source's
  // extras in the coarse grid's order: the order the earlier scan of the coarse grid from each source gave.
  engine::assign_keeping_room(extra_offset_, n + 1, std::uint32_t(0));  // (every step, as the set grows)
  for (std::size_t b = 0; b < nblk; ++b)
    for (const auto& [i, r] : big_hits_[b]) ++extra_offset_[i + 1];
  for (std::size_t i = 0; i < n; ++i) extra_offset_[i + 1] += extra_offset_[i];
  extra_.resize(extra_offset_[n]);
  for (std::size_t b = 0; b < nblk; ++b)
    for (const auto& [i, r] : big_hits_[b]) extra_[extra_offset_[i]++] = r;
  for (std::size_t i = n; i > 0; --i) extra_offset_[i] = extra_offset_[i - 1];
  extra_offset_[0] = 0;
  const auto bo = big_grid_.order();
  par.for_range(n, 4096, [&](std::size_t a, std::size_t e) {
    for (std::size_t i = a; i < e; ++i) {
      auto* first = extra_.data() + extra_offset_[i];
      auto* end = extra_.data() + extra_offset_[i + 1];
      std::sort(first, end);
      for (auto* p = first; p != end; ++p) *p = big_[bo[*p]];
    }
  });
}

}  // namespace swsph::systems
