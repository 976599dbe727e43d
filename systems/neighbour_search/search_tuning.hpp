#pragma once
/// \file search_tuning.hpp
/// The neighbour search's tuning constants, shared by the list build (neighbour_search.cpp) and the big
/// targets' pass (big_target_pairs.cpp). The block sizes and run counts only cut the work; min_reach and
/// cell_margin size the cells and stencils, and so the order of each list's entries.
#include <cstddef>

#include "engine/real.hpp"

namespace swsph::systems::search_tuning {

/// Sources per parallel block; each block keeps its own buffer between calls (no allocation once warm).
inline constexpr std::size_t search_block = 512;
/// Every source searches at least this many cells each way: cells of 1/2 of the typical support make the
/// 5x5 stencil hug the support circle (about 40 % of the candidates are pairs, against 9 % for the 3x3
/// stencil of cells twice the typical support it replaced) and give row runs of about one vector.
inline constexpr long min_reach = 2;
/// Targets whose support is within this factor of the typical one are found from the sources' stencils;
/// larger ones ("big" targets) also from their own side (neighbour_builder::find_big_pairs).
inline constexpr real cell_margin = real(1.25);
/// Each block's region in the list has 1/region_margin (plus 64 entries) more room than its previous count;
/// what does not fit goes to the block's spill buffer, closed up in place afterwards.
inline constexpr std::size_t region_margin = 16;
/// Big targets per parallel block of the pass that finds their pairs.
inline constexpr std::size_t big_block = 16;
/// Runs of blocks per thread in the list fill (see share_out in build).
inline constexpr std::size_t fill_runs_per_thread = 8;
/// Lists of at least this many entries are closed up by all threads (below: the main thread alone).
inline constexpr std::size_t parallel_close_up_from = 16384;

}  // namespace swsph::systems::search_tuning
