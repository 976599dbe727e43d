#pragma once
/// \file neighbour_search.hpp
/// System `neighbour_search` — the seed's Algorithm 3 (cell-linked search) over cell-sorted data, with
/// variable smoothing length.
///
/// Reads:  <source>/position_x, position_y, smoothing_length; for each target its position_x, position_y
///         (and smoothing_length where the criterion uses the target's h).
/// Writes: one CSR neighbour list resource per target (components/neighbours.hpp); the work-array pool
///         engine/scratch (the grids and coordinate copies of moving targets live there between steps).
/// Phase:  neighbours.   Timing group: R(t).
/// With a skin factor s the lists use s·h in place of h, h optionally the depth predictor's (see the
/// constructor; then it also reads <source>/continuity_rate and the clock's Δt).
/// Criteria (kernel support convention: support radius = κ·h, κ the kernel's support factor, 2 for the cubic
/// B-spline as in scheme.md §6.1/§7):
///   symmetric  r_ij < κ·max(h_i, h_j)  (fluid-fluid: both gather and scatter halves of a pair are seen);
///   source_h   r_ij < κ·h_i            (fluid-virtual, fluid-open boundary);
///   target_h   r_ij < κ·h_j            (fluid-bed: the bed particle's own h, scheme.md §8).
/// Cells are half the typical interaction radius (κ·1.25·median h / 2, at most κ·max h / 2) and every source
/// searches at least the 5x5 stencil; a particle with a larger support searches a correspondingly wider
/// stencil, and a target with a larger support walks its own support to add itself to the lists of the
/// sources whose stencils miss it (a scatter, so that cost follows its pairs; a scan of every large target
/// near each source cost 58 % of the search on DBDB, whose front has h up to 4 h0; within one set that walk
/// tests its candidates a vector at a time, so only the sources that miss the target reach the exact scalar
/// test), so every criterion is exact however much h varies. Candidates are tested a vector at a time (engine/simd.hpp) from coordinates
/// kept in the grid's order. Self pairs are excluded,
/// coincident distinct particles are kept. Lists are built in parallel per fixed block of sources
/// and are identical (including order) under every backend and thread count.
/// Canonical order (`canonical`, the case's numerics.canonical_order, always on over several MPI ranks):
/// each list against the fluid set or a moving set (the open-boundary buffer, replicated over MPI: its
/// candidates' grid order follows cells sized by the sources' largest h, which differs between ranks) is sorted
/// by the neighbours' stable ids (lists against a static set, walls and bed, replicated and sorted alike
/// everywhere, are in row order anyway), so every pair pass sums a
/// particle's neighbours in an order that does not depend on the store's order (which the cell sort,
/// structural changes and, over MPI, the ranks' shares change): the same bits for any store order. Off, the
/// fluid lists keep the grid's order (round-off then follows the store's order).

#include <string>
#include <vector>

#include "engine/cell_grid.hpp"
#include "engine/neighbour_list.hpp"
#include "engine/particle_store.hpp"
#include "engine/scratch.hpp"
#include "engine/system.hpp"

namespace swsph::systems {

/// Which smoothing length decides a pair.
enum class search_criterion { symmetric, source_h, target_h };

/// Positions (and h) of a point set, as spans.
struct point_cloud {
  std::span<const real> x;  ///< x coordinates
  std::span<const real> y;  ///< y coordinates
  std::span<const real> h;  ///< smoothing lengths (may be empty if the criterion does not use them)
  /// Global keys (the stable ids) of a target set whose lists must be in key order; empty = none.
  std::span<const engine::particle_id_t> key = {};
};

/// The largest and the median h of a source set (the median of an evenly strided sample: median_of), as a
/// build computes them; a caller building several lists from one source set computes them once.
struct h_summary {
  real max = 0, median = 0;
};
/// The summary of `h` (engine::parallel_reduce for the largest; deterministic).
h_summary summarise_h(engine::parallel& par, std::span<const real> h, std::vector<real>& scratch);

/// The reusable search kernel (also used directly by tests and the search benchmark).
class neighbour_builder {
 public:
  /// Builds `out` for sources `src` against targets `tgt`. `same_set` excludes i == j. `src_h`, when given, is
  /// summarise_h of src.h (the same lists as without).
  /// `skin_src` / `skin_tgt` scale the source / target h in the criterion (lists that stay valid while h
  /// grows by that factor; 1 = exact). With `static_target_epoch` (a target set that does not move, e.g. bed
  /// or walls) the target grid is rebuilt only when that epoch or the cell size changes. With `pool`, a build
  /// without a cached grid takes its per-target arrays (the grid and the coordinate copies, 34 B per target
  /// point) from the pool's slots and gives them back at its end (engine/scratch.hpp), so they are not held
  /// between builds; without, they stay in the builder.
  void build(engine::parallel& par, const point_cloud& src, const point_cloud& tgt, search_criterion crit,
             real support, bool same_set, engine::neighbour_list& out, const std::string& what = "targets",
             real skin_src = 1, real skin_tgt = 1, const std::uint64_t* static_target_epoch = nullptr,
             engine::scratch* pool = nullptr, const h_summary* src_h = nullptr);
  /// Bytes the builder holds between builds (its grids, copies and per-block buffers).
  std::size_t held_bytes() const;

 private:
  /// The pairs of big targets that the sources' own stencils miss: each big target walks its own support
  /// (a scatter from the target side, so the cost follows the pairs), then the pairs are sorted by source
  /// into extra_offset_ / extra_.
  void find_big_pairs(engine::parallel& par, const point_cloud& src, const point_cloud& tgt, search_criterion crit,
                      real support, bool same_set, real skin_src, real skin_tgt, const std::string& what);

  engine::cell_grid grid_;
  engine::cell_grid big_grid_;  // the big targets, binned only to order each source's extra pairs
  engine::cell_grid src_grid_;  // the sources (when not the target set), for the big targets' walk
  std::vector<std::uint32_t> big_, big_rank_;  // big target rows; rank of each in big_grid_'s order
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> big_hits_;  // per block: (source, rank)
  std::vector<std::uint32_t> extra_offset_, extra_;  // CSR of the big targets each source's stencil misses
  std::vector<real> big_x_, big_y_, scratch_;
  std::vector<real> gx_, gy_, gh_;  // target x, y and scaled h in the grid's order, padded by one vector
  std::vector<std::vector<std::uint32_t>> blocks_, spill_;  // per block: one source's hits; overflow
  std::vector<std::vector<std::uint64_t>> keyed_;           // per block: one source's (key, row) to sort
  std::vector<std::size_t> block_used_, region_, final_;    // per block: entries; region start; final start
  std::vector<std::size_t> fill_run_, big_run_;  // list fill, big targets' walk: first block of each run
  std::vector<std::size_t> run_start_, hazard_at_;  // parallel close-up: each run's first block, aside copy
  std::vector<std::uint32_t> hazard_;             // entries copied aside before the parallel close-up
  // A cached (static) target grid's summed cell counts: occupied_[y (nx+1) + x] targets in the cells [0, x) ×
  // [0, y), so a source whose stencil holds no target (most fluid against the walls) skips its rows.
  std::vector<std::uint32_t> occupied_;
  bool fresh_counts_ = false;                               // block_used_ holds a previous build's counts
  bool cached_ = false;
  std::uint64_t cached_epoch_ = 0;
  real cached_cell_ = 0;
};

/// One target of the search.
struct search_target {
  std::string set;            ///< target particle set
  std::string resource;       ///< neighbour-list resource written
  search_criterion criterion; ///< pair criterion
  bool moving = false;        ///< the target set moves (open-boundary buffers): no cached target grid
};

/// The neighbour-search system.
class neighbour_search final : public engine::system {
 public:
  /// Searches from `source` to each target, with kernel support factor `support` (κ). With `skin` > 1 the
  /// source set's h (and the target's, for a search within the source set) is scaled by `skin` in every
  /// criterion, and the h used is stored in the source column search_smoothing_length (which must exist),
  /// so later systems can tell whether the lists still cover their current h.
  /// With `predict_dim` > 0 (the dimension d_m) the source's h is first moved by the depth predictor,
  /// h f(1 − Δt D/d_m) (depth_predictor.hpp; the source then needs continuity_rate), and the lists are
  /// built around it: the h the depth Newton starts from, so fewer of its solves outgrow the lists (on DBDB
  /// the spreading front grows h by more than the skin in a step).
  /// With `canonical`, the lists against the source set are in id order (see the file comment).
  neighbour_search(std::string source, std::vector<search_target> targets, real support, real skin = 1,
                   int predict_dim = 0, bool canonical = false);
  /// The standard fluid searches for the sets present: fluid-fluid always, plus virtual, open boundary, bed.
  static std::vector<search_target> standard_targets(bool with_virtual, bool with_open_boundary, bool with_bed);

  std::string name() const override { return "neighbour_search"; }
  engine::phase phase() const override { return engine::phase::neighbours; }
  engine::timing_group group() const override { return engine::timing_group::search; }
  void declare(engine::access& a) const override;
  void attach(engine::world& w) override;
  void run(engine::step_context& ctx) override;

 private:
  std::string source_;
  std::vector<search_target> targets_;
  real support_;
  real skin_;
  int predict_dim_;
  bool canonical_;
  std::vector<neighbour_builder> builders_;
  std::vector<real> sample_;  // summarise_h's strided sample of the source h (fewer than 8192 values)
};

}  // namespace swsph::systems
