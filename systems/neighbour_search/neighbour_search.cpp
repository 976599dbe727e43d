/// \file neighbour_search.cpp
/// Cell-linked neighbour search with variable h (seed Algorithm 3; scheme.md §7).

#include "systems/neighbour_search/neighbour_search.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>
#include <stdexcept>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "components/neighbours.hpp"
#include "components/particle.hpp"
#include "components/shallow_water.hpp"
#include "engine/simd.hpp"
#include "engine/step_context.hpp"
#include "systems/depth_newton/depth_predictor.hpp"
#include "systems/neighbour_search/append_hits.hpp"
#include "systems/neighbour_search/search_tuning.hpp"

namespace swsph::systems {

using namespace search_tuning;

namespace {
/// Asks the kernel to back the 2 MiB-aligned inside of a freshly reserved list with huge pages (Linux,
/// transparent huge pages in `madvise` mode, as on this machine). A list that outgrows its capacity is
/// allocated anew (see lay_out below), and on DBDB at 0.005 m the growing front makes that happen every
/// ~12 steps: faulting in its 7-8 MB a 4 KiB page at a time cost 10-17 ms in that step's search (a third
/// to a half of a step; measured with `swsph run --trace`), a few 2 MiB faults a fraction of it. Only a
/// hint: contents, sizes and results are unchanged, and pages beyond what the list touches stay unbacked
/// (at most one partly used huge page per list).
void advise_huge_pages(const void* p, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t huge = std::uintptr_t(2) << 20;
  const auto a = (reinterpret_cast<std::uintptr_t>(p) + huge - 1) & ~(huge - 1);
  const auto e = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(huge - 1);
  if (e > a) (void)madvise(reinterpret_cast<void*>(a), e - a, MADV_HUGEPAGE);
#else
  (void)p, (void)bytes;
#endif
}

real max_of(engine::parallel& par, std::span<const real> v) {
  return engine::parallel_reduce(
      par, v.size(), real(0), [&](std::size_t i) { return v[i]; }, [](real a, real b) { return std::max(a, b); });
}
}  // namespace

/// The median of an evenly strided sample of fewer than 8192 values (deterministic; sizes cells only, so the
/// sample needs no more precision, and the scratch stays small).
real median_of(std::span<const real> v, std::vector<real>& scratch) {
  if (v.empty()) return 0;
  const std::size_t stride = std::max<std::size_t>(1, v.size() / 4096);
  scratch.clear();
  for (std::size_t i = 0; i < v.size(); i += stride) scratch.push_back(v[i]);
  auto mid = scratch.begin() + static_cast<std::ptrdiff_t>(scratch.size() / 2);
  std::nth_element(scratch.begin(), mid, scratch.end());
  return *mid;
}

h_summary summarise_h(engine::parallel& par, std::span<const real> h, std::vector<real>& scratch) {
  return {max_of(par, h), median_of(h, scratch)};
}

void neighbour_builder::build(engine::parallel& par, const point_cloud& src, const point_cloud& tgt,
                              search_criterion crit, real support, bool same_set, engine::neighbour_list& out,
                              const std::string& what, real skin_src, real skin_tgt,
                              const std::uint64_t* static_target_epoch, engine::scratch* pool,
                              const h_summary* src_h) {
  const std::size_t n = src.x.size();
  // A moving target's grid and copies are rebuilt every time: with a pool they are taken from its slots and
  // given back when this build ends (also by an exception), so no build holds them between calls.
  struct lease {
    neighbour_builder& b;
    engine::scratch* pool;
    lease(neighbour_builder& nb, engine::scratch* p) : b(nb), pool(p) {
      if (!pool) return;
      b.grid_.borrow(*pool);
      b.gx_ = pool->take<real>(0);
      b.gy_ = pool->take<real>(1);
      b.gh_ = pool->take<real>(2);
      b.extra_offset_ = pool->take<std::uint32_t>(3);
    }
    ~lease() {
      if (!pool) return;
      b.grid_.give_back(*pool);
      pool->give<real>(0, std::move(b.gx_));
      pool->give<real>(1, std::move(b.gy_));
      pool->give<real>(2, std::move(b.gh_));
      pool->give<std::uint32_t>(3, std::move(b.extra_offset_));
      b.gx_.clear();
      b.gy_.clear();
      b.gh_.clear();
      b.extra_offset_.clear();
    }
    lease(const lease&) = delete;
    lease& operator=(const lease&) = delete;
  };
  const lease pooled(*this, static_target_epoch ? nullptr : pool);
  const bool uses_src_h = crit != search_criterion::target_h;
  const bool uses_tgt_h = crit != search_criterion::source_h;
  const h_summary src_sum = uses_src_h ? (src_h ? *src_h : summarise_h(par, src.h, scratch_)) : h_summary{};
  const bool tgt_is_src = tgt.h.data() == src.h.data() && tgt.h.size() == src.h.size();
  const real hs_max = uses_src_h ? skin_src * src_sum.max : real(0);
  const real ht_max = uses_tgt_h ? skin_tgt * (uses_src_h && tgt_is_src ? src_sum.max : max_of(par, tgt.h)) : real(0);
  // Cells sized from the typical h (the median, with a margin), not the largest: a few particles with a
  // large h (a wet/dry front) would otherwise make every cell, and every stencil, huge. Every source searches
  // at least min_reach cells each way, particles with a larger support a wider stencil; targets with a
  // support beyond min_reach cells ("big" targets) are found from a second, coarse grid, so the symmetric
  // criterion stays exact.
  const real typical = uses_src_h ? skin_src * src_sum.median : skin_tgt * median_of(tgt.h, scratch_);
  const real h_all = std::max(hs_max, ht_max);
  const real h_cell = typical > 0 ? std::min(h_all, cell_margin * typical) : h_all;
  const real cell = support * h_cell > 0 ? support * h_cell / static_cast<real>(min_reach) : real(1);
  // Any cell size gives exact lists (stencils and the big-target test follow the actual cell), so a cached
  // grid of a static set is kept while its cell is within a factor 2 of the ideal one.
  const bool reuse = static_target_epoch && cached_ && *static_target_epoch == cached_epoch_ &&
                     cached_cell_ >= real(0.5) * cell && cached_cell_ <= 2 * cell && grid_.keys().size() == tgt.x.size();
  if (!reuse) {
    grid_.build(tgt.x, tgt.y, cell, par, what);
    cached_ = static_target_epoch != nullptr;
    cached_epoch_ = static_target_epoch ? *static_target_epoch : 0;
    cached_cell_ = cell;
    // A cached grid's summed cell counts (occupied_), so that a source whose cells hold no target skips them.
    occupied_.clear();
    if (cached_) {
      const auto gs = grid_.cell_start();
      const auto w = static_cast<std::size_t>(grid_.nx()) + 1, rows = static_cast<std::size_t>(grid_.ny()) + 1;
      occupied_.assign(w * rows, 0);
      for (std::size_t cy = 1; cy < rows; ++cy)
        for (std::size_t cx = 1; cx < w; ++cx) {
          const std::size_t cell_id = (cy - 1) * (w - 1) + (cx - 1);
          occupied_[cy * w + cx] = (gs[cell_id + 1] - gs[cell_id]) + occupied_[(cy - 1) * w + cx] +
                                   occupied_[cy * w + cx - 1] - occupied_[(cy - 1) * w + cx - 1];
        }
    }
  }
  const real c = grid_.cell_size();

  if (!reuse) {
    big_.clear();
    const real reach = static_cast<real>(min_reach) * c;
    if (uses_tgt_h && support * ht_max > reach)
      for (std::uint32_t j = 0; j < tgt.x.size(); ++j)
        if (support * skin_tgt * tgt.h[j] > reach) big_.push_back(j);
    big_x_.resize(big_.size());
    big_y_.resize(big_.size());
    for (std::size_t k = 0; k < big_.size(); ++k) {
      big_x_[k] = tgt.x[big_[k]];
      big_y_[k] = tgt.y[big_[k]];
    }
    if (!big_.empty()) {
      big_grid_.build(big_x_, big_y_, support * ht_max, par, what);
      // rank of each big target in the coarse grid's order: the order the extra pairs are listed in
      const auto bo = big_grid_.order();
      big_rank_.resize(big_.size());
      for (std::uint32_t r = 0; r < bo.size(); ++r) big_rank_[bo[r]] = r;
    }
    // Target coordinates (and scaled h) in cell order, padded by one vector of far points, so a row of
    // cells is one contiguous run the candidate test reads a vector at a time.
    const auto order = grid_.order();
    const std::size_t nt = order.size(), pad = engine::lanes;
    gx_.resize(nt + pad);
    gy_.resize(nt + pad);
    gh_.resize(uses_tgt_h ? nt + pad : 0);
    par.for_range(nt, 4096, [&](std::size_t a, std::size_t e) {
      for (std::size_t k = a; k < e; ++k) {
        gx_[k] = tgt.x[order[k]];
        gy_[k] = tgt.y[order[k]];
        if (uses_tgt_h) gh_[k] = skin_tgt * tgt.h[order[k]];
      }
    });
    const real far = std::numeric_limits<real>::infinity();
    std::fill(gx_.begin() + static_cast<std::ptrdiff_t>(nt), gx_.end(), far);
    std::fill(gy_.begin() + static_cast<std::ptrdiff_t>(nt), gy_.end(), far);
    if (uses_tgt_h) std::fill(gh_.begin() + static_cast<std::ptrdiff_t>(nt), gh_.end(), real(0));
  }

  if (!big_.empty()) find_big_pairs(par, src, tgt, crit, support, same_set, skin_src, skin_tgt, what);

  const std::size_t nblocks = (n + search_block - 1) / search_block;
  if (blocks_.size() < nblocks) blocks_.resize(nblocks);
  if (block_used_.size() < nblocks) block_used_.resize(nblocks, 0);
  if (spill_.size() < nblocks) spill_.resize(nblocks);
  if (!tgt.key.empty() && keyed_.size() < nblocks) keyed_.resize(nblocks);
  // Each block writes straight into out.index, in a region sized from its previous count with a margin
  // (what does not fit goes to a spill buffer); the regions are closed up in place afterwards, so the list
  // exists once (a copy per block, as before, doubled the resident memory of the lists).
  // The first build (no previous counts) counts first, so it never needs the spill either.
  region_.resize(nblocks + 1);
  bool counted = false;
  auto lay_out = [&] {
    region_[0] = 0;
    for (std::size_t b = 0; b < nblocks; ++b) {
      const std::size_t prev = block_used_[b];
      region_[b + 1] = region_[b] + prev + prev / region_margin + 64;
    }
    // The list keeps its size (and capacity) from the last build, and its growth is not zero-filled
    // (neighbour_list.hpp): every entry is written below before it is read. A list that must grow is freed
    // first and allocated anew with 1/8 of headroom (untouched, so not resident until used): its entries are
    // about to be overwritten, and growing it in place would copy them and double its capacity (at 1e6
    // particles a transient of both buffers, 100 B per particle of peak resident memory).
    const std::size_t need = region_[nblocks];
    if (out.index.capacity() < need) {
      engine::reserve_with_room(out.index, need);
      advise_huge_pages(out.index.data(), out.index.capacity() * sizeof(std::uint32_t));
    }
    if (out.index.size() < need) out.index.resize(need);
  };
  if (!fresh_counts_) {
    counted = true;
    std::fill(region_.begin(), region_.end(), 0);  // capacity 0: every block counts only
  } else {
    lay_out();
  }
  const auto order = grid_.order();
  const std::size_t nt = order.size();
  const auto start = grid_.cell_start();
  const long ny = grid_.ny();
  out.offset.resize(n + 1);
  out.offset[0] = 0;
  const real s2 = support * support;
  const long nx = grid_.nx();
  using engine::vreal;
  // The blocks are handed out in runs of about equal entries in the previous build (a block's cost follows
  // its entries, which vary several-fold across a front), so that OpenMP's static share of runs is as
  // balanced as TBB's dynamic chunks; without previous counts, one block a run. Each block is filled alike
  // whichever thread takes it: the same list.
  auto share_out = [&](bool by_counts) {
    if (by_counts)
      engine::balanced_runs(nblocks, fill_runs_per_thread * static_cast<std::size_t>(par.threads()),
                    [&](std::size_t b) { return static_cast<double>(block_used_[b] + 1); }, fill_run_);
    else
      engine::balanced_runs(nblocks, nblocks, [](std::size_t) { return 1.0; }, fill_run_);
  };
  // Against a cached (static) grid under the source's h, each source reads the cells its own disk reaches:
  // those lists are put in index order, so which cells are read does not change them.
  const bool tight = !occupied_.empty() && crit == search_criterion::source_h;
  auto fill = [&](bool counting) {
  par.for_range(fill_run_.size() - 1, 1, [&](std::size_t r0, std::size_t r1) {
    for (std::size_t b = fill_run_[r0]; b < fill_run_[r1]; ++b) {
      auto& buf = blocks_[b];  // one source's hits, where they do not go to the region directly
      auto& spill = spill_[b];
      const std::size_t cap = region_[b + 1] - region_[b];
      std::size_t used = 0;  // the block's entries so far (region, then spill)
      const std::size_t last = std::min(n, (b + 1) * search_block);
      for (std::size_t i = b * search_block; i < last; ++i) {
        const real xi = src.x[i], yi = src.y[i];
        const real hi = uses_src_h ? skin_src * src.h[i] : real(0);
        std::uint32_t count = 0;
        // The stencil's rows of cells, a vector of candidates at a time: the hits are appended without a
        // branch (each candidate is written, the count advances by its hit), in the grid's order.
        long xa, xb, ya, yb;
        if (tight) {
          // The cells the source's disk reaches (a cached grid's cells may be far coarser than the support),
          // with a margin for the rounding of the coordinates and of r².
          const real reach = support * hi * (1 + real(1e-6)) +
                             8 * std::numeric_limits<real>::epsilon() * (std::abs(xi) + std::abs(yi) + support * hi);
          const auto [ax, ay] = grid_.cell_of(xi - reach, yi - reach);
          const auto [bx, by] = grid_.cell_of(xi + reach, yi + reach);
          xa = std::max(0L, ax), xb = std::min<long>(nx - 1, bx);
          ya = std::max(0L, ay), yb = std::min<long>(ny - 1, by);
        } else {
          const long R = uses_src_h ? std::max(min_reach, static_cast<long>(std::ceil(support * hi / c))) : min_reach;
          const auto [cx, cy] = grid_.cell_of(xi, yi);
          xa = std::max(0L, cx - R), xb = std::min<long>(nx - 1, cx + R);
          ya = std::max(0L, cy - R), yb = std::min<long>(ny - 1, cy + R);
        }
        // Cells without a target (a cached grid: most fluid sources against the walls) are skipped whole:
        // the targets in [xa, xb] × [ya, yb] from the summed counts.
        const bool none_near = !occupied_.empty() && xa <= xb && ya <= yb && [&] {
          const auto w = static_cast<std::size_t>(nx) + 1;
          const auto y0 = static_cast<std::size_t>(ya) * w, y1 = static_cast<std::size_t>(yb + 1) * w;
          const auto x0 = static_cast<std::size_t>(xa), x1 = static_cast<std::size_t>(xb + 1);
          return occupied_[y1 + x1] - occupied_[y0 + x1] - occupied_[y1 + x0] + occupied_[y0 + x0] == 0;
        }();
        const vreal vxi = xi, vyi = yi, vhi = hi;
        // The hits go straight to the block's region while they fit there (its room left), else to buf, from
        // where they are copied to the region or the spill below.
        const std::size_t room = counting || !spill.empty() ? 0 : cap - used;
        std::uint32_t* dst = room ? out.index.data() + region_[b] + used : buf.data();
        bool direct = room != 0;
        // Room for `need` entries in dst (the hits so far move to buf when the region has not that room).
        auto make_room = [&](std::size_t need) {
          if (direct && need <= room) return;
          if (buf.size() < need) buf.resize(std::max<std::size_t>(2 * buf.size(), need + 256));
          if (direct) std::copy(dst, dst + count, buf.data());
          direct = false;
          dst = buf.data();
        };
        for (long row = ya; !none_near && !order.empty() && xa <= xb && row <= yb; ++row) {
          const std::uint32_t kb = start[static_cast<std::size_t>(row * nx + xa)];
          const std::uint32_t ke = start[static_cast<std::size_t>(row * nx + xb + 1)];
          // (room for a whole vector of 8 beyond the hits: append_hits8 writes 8 entries)
          make_room(count + (ke - kb) + 8);
          for (std::uint32_t k = kb; k < ke; k += static_cast<std::uint32_t>(engine::lanes)) {
            vreal gx, gy;
            gx.copy_from(gx_.data() + k, engine::stdx::element_aligned);
            gy.copy_from(gy_.data() + k, engine::stdx::element_aligned);
            const vreal dx = vxi - gx, dy = vyi - gy;
            const vreal r2 = dx * dx + dy * dy;
            vreal h = vhi;
            if (crit != search_criterion::source_h) {
              vreal gh;
              gh.copy_from(gh_.data() + k, engine::stdx::element_aligned);
              h = crit == search_criterion::symmetric ? engine::vmax(vhi, gh) : gh;
            }
            // Lanes past the row's end (the next cells' points) are cleared from the hit bits.
            std::uint32_t bits = engine::lane_bits(r2 < s2 * h * h);
            if (ke - k < engine::lanes) bits &= (std::uint32_t(1) << (ke - k)) - 1;
            // The source itself has r² = 0 exactly, so only a vector with a zero r² (the source's own, or a
            // coincident particle: one vector per source) needs the test against i on every hit.
            if constexpr (engine::lanes == 8) {
              if (k + 8 <= nt) {  // (the rows of 8 candidates are read whole: not past the order's end)
                if (same_set && engine::stdx::any_of(r2 == 0))
                  for (std::uint32_t z = bits & engine::lane_bits(r2 == 0); z; z &= z - 1) {
                    const auto l = static_cast<std::uint32_t>(std::countr_zero(z));
                    if (order[k + l] == i) bits &= ~(std::uint32_t(1) << l);
                  }
                count = append_hits8(order.data() + k, bits, dst, count);
                continue;
              }
            }
            if (same_set && engine::stdx::any_of(r2 == 0)) {
              for (; bits; bits &= bits - 1) {
                const std::uint32_t j = order[k + static_cast<std::uint32_t>(std::countr_zero(bits))];
                dst[count] = j;
                count += !(j == i);
              }
            } else {
              for (; bits; bits &= bits - 1) dst[count++] = order[k + static_cast<std::uint32_t>(std::countr_zero(bits))];
            }
          }
        }
        if (!big_.empty()) {
          // Big targets outside the stencil just searched, found from their side before (extra pairs).
          const std::uint32_t eb = extra_offset_[i], ee = extra_offset_[i + 1];
          make_room(count + (ee - eb));
          for (std::uint32_t e = eb; e < ee; ++e) dst[count++] = extra_[e];
        }
        // Lists against a static set are put in index order: their candidate order depends on the cached
        // grid (history), and a restarted run must sum in the same order as an uninterrupted one.
        if (counting) {
          used += count;
          continue;
        }
        if (!tgt.key.empty()) {
          // Sorted as (key, row) packed in one word (ids and rows stay below 2^32): no indirection while sorting.
          auto& packed = keyed_[b];
          packed.resize(count);
          for (std::uint32_t k = 0; k < count; ++k) packed[k] = (tgt.key[dst[k]] << 32) | dst[k];
          for (std::uint32_t k = 1; k < count; ++k) {  // insertion sort: the hits come in runs of rising ids
            const std::uint64_t v = packed[k];
            std::uint32_t m = k;
            for (; m > 0 && packed[m - 1] > v; --m) packed[m] = packed[m - 1];
            packed[m] = v;
          }
          for (std::uint32_t k = 0; k < count; ++k) dst[k] = static_cast<std::uint32_t>(packed[k]);
        } else if (static_target_epoch)
          std::sort(dst, dst + count);
        if (!direct) {  // (hits written to the region are in place)
          if (spill.empty() && used + count <= cap)
            std::copy(buf.begin(), buf.begin() + count, out.index.begin() + static_cast<std::ptrdiff_t>(region_[b] + used));
          else
            spill.insert(spill.end(), buf.begin(), buf.begin() + count);
        }
        used += count;
        out.offset[i + 1] = count;
      }
      block_used_[b] = used;
    }
  });
  };
  share_out(!counted);
  if (counted) {
    fill(true);
    lay_out();
    share_out(true);
  }
  fill(false);
  fresh_counts_ = true;
  // Block b's entries (its region's, then its spill's) go to final_[b]; its sources' offsets are the running
  // sum of their counts from there (integers: the same list whatever the split between threads).
  final_.resize(nblocks + 1);
  final_[0] = 0;
  for (std::size_t b = 0; b < nblocks; ++b) final_[b + 1] = final_[b] + block_used_[b];
  const std::size_t total = final_[nblocks];
  auto offsets_of = [&](std::size_t b) {
    const std::size_t last = std::min(n, (b + 1) * search_block);
    auto running = static_cast<std::uint32_t>(final_[b]);
    for (std::size_t i = b * search_block; i < last; ++i) out.offset[i + 1] = running += out.offset[i + 1];
  };
  // Copies block b's entries to dst + final_[b]: the region's part (those at `saved_from` and beyond were
  // copied to saved before any block moved, see below), then the spill.
  auto place = [&](std::size_t b, std::uint32_t* dst, std::size_t saved_from, const std::uint32_t* saved) {
    auto& spill = spill_[b];
    const std::size_t in_region = block_used_[b] - spill.size();
    const std::size_t src = region_[b], direct = std::min(in_region, saved_from > src ? saved_from - src : 0);
    std::uint32_t* at = dst + final_[b];
    if (at != out.index.data() + src && direct)
      std::memmove(at, out.index.data() + src, direct * sizeof(std::uint32_t));
    if (direct < in_region)
      std::copy(saved + (src + direct - saved_from), saved + (src + in_region - saved_from), at + direct);
    std::copy(spill.begin(), spill.end(), at + in_region);
    spill.clear();
  };
  constexpr std::size_t none = std::numeric_limits<std::size_t>::max();
  if (total > out.index.size()) {
    // A list longer than its vector (more growth than all the margins together) is assembled in a new, exact
    // vector: no block's entries overlap another's destination, so the blocks are copied in parallel.
    decltype(out.index) grown;
    grown.reserve(total + total / 8);
    advise_huge_pages(grown.data(), grown.capacity() * sizeof(std::uint32_t));
    grown.resize(total);
    par.for_range(nblocks, 1, [&](std::size_t b0, std::size_t b1) {
      for (std::size_t b = b0; b < b1; ++b) {
        place(b, grown.data(), none, nullptr);
        offsets_of(b);
      }
    });
    out.index.swap(grown);
    return;
  }
  // Close up the regions in place. When every block moves left (no block's entries start after its region:
  // the margins covered the growth, the usual case), the blocks are shared out in `parts` runs of about equal
  // entries, each run placed from its first block up as on one thread. A run's destination reaches below its
  // own regions into the previous run's only over [final_ of its first block, region_ of it): those entries
  // are copied aside first (`hazard_`, a few per cent of the list), and read from there, so no run writes
  // what another has still to read. Otherwise (some block moves right) the main thread places the blocks:
  // those that move right from the last one down, then those that move left from the first up, so no
  // destination overlaps a source still to be read.
  bool left = true;
  for (std::size_t b = 0; b < nblocks && left; ++b) left = final_[b] <= region_[b];
  const std::size_t parts = std::min<std::size_t>(static_cast<std::size_t>(par.threads()), nblocks);
  if (left && parts > 1 && total >= parallel_close_up_from) {
    engine::balanced_runs(nblocks, parts, [&](std::size_t b) { return static_cast<double>(block_used_[b]); },
                          run_start_);
    // Each run's aside copy: [final_, region_) of its first block.
    hazard_.clear();
    hazard_at_.assign(parts + 1, 0);
    for (std::size_t p = 1; p < parts; ++p) {
      hazard_at_[p] = hazard_.size();
      const std::size_t b = run_start_[p];
      if (b < nblocks)
        hazard_.insert(hazard_.end(), out.index.begin() + static_cast<std::ptrdiff_t>(final_[b]),
                       out.index.begin() + static_cast<std::ptrdiff_t>(region_[b]));
    }
    par.for_range(parts, 1, [&](std::size_t p0, std::size_t p1) {
      for (std::size_t p = p0; p < p1; ++p) {
        // The next run's aside copy holds the entries at [final_ of its first block, region_ of it).
        const bool last_run = p + 1 == parts || run_start_[p + 1] >= nblocks;
        const std::size_t saved_from = last_run ? none : final_[run_start_[p + 1]];
        const std::uint32_t* saved = last_run ? nullptr : hazard_.data() + hazard_at_[p + 1];
        for (std::size_t b = run_start_[p]; b < run_start_[p + 1]; ++b) {
          place(b, out.index.data(), saved_from, saved);
          offsets_of(b);
        }
      }
    });
  } else {
    for (std::size_t b = nblocks; b-- > 0;)
      if (final_[b] > region_[b]) place(b, out.index.data(), none, nullptr);
    for (std::size_t b = 0; b < nblocks; ++b)
      if (final_[b] <= region_[b]) place(b, out.index.data(), none, nullptr);
    for (std::size_t b = 0; b < nblocks; ++b) offsets_of(b);
  }
  out.index.resize(total);
}

std::size_t neighbour_builder::held_bytes() const {
  auto cap = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  auto grid = [&](const engine::cell_grid& g) {
    return (g.keys().size() + g.order().size() + g.cell_start().size()) * sizeof(std::uint32_t);
  };
  std::size_t b = grid(grid_) + grid(big_grid_) + grid(src_grid_) + cap(big_) + cap(big_rank_) + cap(extra_offset_) +
                  cap(extra_) + cap(big_x_) + cap(big_y_) + cap(scratch_) + cap(gx_) + cap(gy_) + cap(gh_) +
                  cap(block_used_) + cap(region_) + cap(final_) + cap(run_start_) + cap(hazard_at_) +
                  cap(hazard_) + cap(fill_run_) + cap(big_run_) + cap(occupied_);
  for (const auto& v : big_hits_) b += cap(v);
  for (const auto& v : blocks_) b += cap(v);
  for (const auto& v : spill_) b += cap(v);
  for (const auto& v : keyed_) b += cap(v);
  return b;
}

neighbour_search::neighbour_search(std::string source, std::vector<search_target> targets, real support, real skin,
                                   int predict_dim, bool canonical)
    : source_(std::move(source)),
      targets_(std::move(targets)),
      support_(support),
      skin_(skin),
      predict_dim_(predict_dim),
      canonical_(canonical),
      builders_(targets_.size()) {
  if (predict_dim_ > 0 && skin_ == 1)
    throw std::invalid_argument("neighbour_search: the predicted h is kept in search_smoothing_length, which needs a skin");
}

std::vector<search_target> neighbour_search::standard_targets(bool with_virtual, bool with_open_boundary,
                                                              bool with_bed) {
  namespace s = components::sets;
  namespace nb = components::neighbours;
  std::vector<search_target> t{{std::string(s::fluid), std::string(nb::fluid_fluid), search_criterion::symmetric}};
  if (with_virtual)
    t.push_back({std::string(s::virtual_boundary), std::string(nb::fluid_virtual), search_criterion::source_h});
  if (with_open_boundary)
    t.push_back({std::string(s::open_boundary), std::string(nb::fluid_open_boundary), search_criterion::source_h,
                 true});
  if (with_bed) t.push_back({std::string(s::bed), std::string(nb::fluid_bed), search_criterion::target_h});
  return t;
}

void neighbour_search::declare(engine::access& a) const {
  using namespace components;
  a.read<position_x>(source_).read<position_y>(source_).read<smoothing_length>(source_);
  for (const auto& t : targets_) {
    a.read<position_x>(t.set).read<position_y>(t.set);
    if (t.criterion != search_criterion::source_h) a.read<smoothing_length>(t.set);
    if (canonical_ && (t.set == source_ || t.moving)) a.read<engine::particle_id>(t.set);
    a.write_resource(t.resource);
  }
  if (skin_ != 1) a.write<search_smoothing_length>(source_);
  if (predict_dim_ > 0) a.read<continuity_rate>(source_);
  a.write_resource(engine::scratch_resource);
}

void neighbour_search::attach(engine::world& w) {
  for (const auto& t : targets_)
    if (!w.has(t.resource)) w.emplace<engine::neighbour_list>(t.resource);
  if (!w.has(engine::scratch_resource)) w.emplace<engine::scratch>(engine::scratch_resource);
}

void neighbour_search::run(engine::step_context& ctx) {
  using namespace components;
  point_cloud src{ctx.read<position_x>(source_), ctx.read<position_y>(source_), ctx.read<smoothing_length>(source_)};
  if (predict_dim_ > 0) {
    // The h the depth Newton starts from (its predictor), kept as the lists' h.
    auto hs = ctx.write<search_smoothing_length>(source_);
    const auto D = ctx.read<continuity_rate>(source_);
    const real dt = static_cast<real>(ctx.clock().dt), inv_dm = real(1) / static_cast<real>(predict_dim_);
    const auto h = src.h;
    engine::parallel_for(ctx.par(), h.size(),
                         [&](std::size_t i) { hs[i] = predicted_smoothing_length(h[i], dt, D[i], inv_dm); });
    src.h = std::span<const real>(hs.data(), hs.size());
  }
  // Lists for the owned rows, against every row: in a distributed run the halo rows after them are
  // neighbours only (their owners list them); on one rank every row is owned.
  const point_cloud all = src;
  const std::size_t owned = ctx.owned(source_);
  src = {all.x.first(owned), all.y.first(owned), all.h.first(owned)};
  std::size_t pairs = 0;
  auto& pool = ctx.write_resource<engine::scratch>(engine::scratch_resource);
  const h_summary src_h = summarise_h(ctx.par(), src.h, sample_);  // one summary for every target's build
  for (std::size_t k = 0; k < targets_.size(); ++k) {
    const auto& t = targets_[k];
    point_cloud tgt{ctx.read<position_x>(t.set), ctx.read<position_y>(t.set), {}};
    if (t.criterion != search_criterion::source_h) tgt.h = ctx.read<smoothing_length>(t.set);
    auto& list = ctx.write_resource<engine::neighbour_list>(t.resource);
    const bool same = t.set == source_;
    if (same) tgt = all;  // the source's own h (the predicted one, with predict_dim)
    // Canonical order: the fluid's and a moving set's (the buffer's) lists by id; a moving set is replicated
    // over MPI, but the grid's order of its candidates follows the cells, sized by this rank's largest h.
    if (canonical_ && (same || t.moving)) tgt.key = ctx.read<engine::particle_id>(t.set);
    const real skin_t = same ? skin_ : real(1);
    // Static sets (walls, bed) keep their grid between steps, cached by structural epoch.
    const std::uint64_t epoch = ctx.epoch(t.set);
    builders_[k].build(ctx.par(), src, tgt, t.criterion, support_, same, list, "set '" + t.set + "'", skin_, skin_t,
                       same || t.moving ? nullptr : &epoch, &pool, &src_h);
    pairs += list.pairs();
  }
  if (skin_ != 1 && predict_dim_ == 0) {
    auto hs = ctx.write<search_smoothing_length>(source_);
    std::copy(all.h.begin(), all.h.end(), hs.begin());
  }
  ctx.report("neighbour_pairs", static_cast<double>(pairs));
}

}  // namespace swsph::systems
