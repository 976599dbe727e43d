#pragma once
/// \file neighbour_list_insert.hpp
/// Adding a few pairs to a built CSR list in place (depth_newton grows the lists of the few particles whose
/// h outgrew them, instead of searching again). Each source's added targets follow its existing entries, in
/// target order; one backward pass moves the entries right (a memmove per gap between sources with
/// additions), so the cost is one pass over the entries after the first such source. With a parallel
/// backend, that pass is shared out between the threads in contiguous ranges of the entries.

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <span>
#include <utility>
#include <vector>

#include "engine/neighbour_list.hpp"
#include "engine/parallel.hpp"

namespace swsph::engine {

/// Entries to move from which add_pairs shares the move out between the threads (below: one thread).
inline constexpr std::size_t parallel_add_from = std::size_t(1) << 16;

/// Adds the directed pairs (source, target) of `adds` to `nl` (sorted and made unique here; pairs already in
/// the list must not be passed). Deterministic: the result depends on the set of pairs only, whatever `par`
/// (none: on the calling thread).
inline void add_pairs(neighbour_list& nl, std::vector<std::pair<std::uint32_t, std::uint32_t>>& adds,
                      parallel* par = nullptr) {
  std::sort(adds.begin(), adds.end());
  adds.erase(std::unique(adds.begin(), adds.end()), adds.end());
  if (adds.empty()) return;
  const std::size_t old_size = nl.index.size();
  nl.index.resize(old_size + adds.size());
  std::uint32_t* index = nl.index.data();
  // The sources with additions as groups: group k's additions adds[first[k]] .. adds[first[k+1]-1] go at the
  // end of its segment, seg[k] = offset[source + 1]; the entries from seg[k] up to seg[k+1] move right by
  // first[k+1] (the additions at group k and below).
  std::vector<std::size_t> seg, first;
  for (std::size_t a = 0; a < adds.size(); ++a)
    if (a == 0 || adds[a].first != adds[a - 1].first) {
      seg.push_back(nl.offset[adds[a].first + 1]);
      first.push_back(a);
    }
  first.push_back(adds.size());
  const std::size_t groups = seg.size();
  // Moves the entries [lo, hi) right by `by`: those from hz on in place, those below hz from `aside` (which
  // holds the entries from position `aside_at` on), the upper ones first.
  auto move_range = [&](std::size_t lo, std::size_t hi, std::size_t by, std::size_t hz, const std::uint32_t* aside,
                        std::size_t aside_at) {
    const std::size_t split = std::clamp(hz, lo, hi);
    if (hi > split) std::memmove(index + split + by, index + split, (hi - split) * sizeof(std::uint32_t));
    if (split > lo) std::memcpy(index + lo + by, aside + (lo - aside_at), (split - lo) * sizeof(std::uint32_t));
  };
  auto put_group = [&](std::size_t k) {
    for (std::size_t a = first[k]; a < first[k + 1]; ++a) index[seg[k] + a] = adds[a].second;
  };
  // The entries from position q on that move, cut into `parts` ranges [q_p, q_p+1); range p moves its entries
  // and places the groups whose segment ends in it (the last range also those at the list's end). Range p's
  // destination reaches into range p+1's first (additions below q_p+1) entries: those are copied aside
  // before any range moves, and range p+1 reads them from there.
  const std::size_t q = seg[0], moved = old_size - q;
  const std::size_t parts = par && par->threads() > 1 && moved >= parallel_add_from
                                ? static_cast<std::size_t>(par->threads()) : 1;
  std::vector<std::size_t> cut(parts + 1), group_at(parts + 1), aside_at(parts + 1, 0);
  for (std::size_t p = 0; p <= parts; ++p) {
    cut[p] = p == parts ? old_size + 1 : q + moved * p / parts;  // (old_size + 1: the list's end is in the last)
    group_at[p] = static_cast<std::size_t>(std::lower_bound(seg.begin(), seg.end(), cut[p]) - seg.begin());
  }
  std::vector<std::uint32_t> aside;
  bool fits = true;
  for (std::size_t p = 1; p < parts; ++p) {
    const std::size_t by = first[group_at[p]];  // the additions in the groups below range p
    aside_at[p] = aside.size();
    fits = fits && cut[p] + by <= cut[p + 1] && cut[p] + by <= old_size;
    if (fits) aside.insert(aside.end(), index + cut[p], index + cut[p] + by);
  }
  auto move_part = [&](std::size_t p, std::size_t hz, const std::uint32_t* from) {
    std::size_t hi = std::min(cut[p + 1], old_size);
    for (std::size_t k = group_at[p + 1]; k-- > group_at[p];) {
      move_range(seg[k], hi, first[k + 1], hz, from, cut[p]);
      put_group(k);
      hi = seg[k];
    }
    move_range(cut[p], hi, first[group_at[p]], hz, from, cut[p]);
  };
  if (parts == 1 || !fits) {
    for (std::size_t k = groups; k-- > 0;) {
      move_range(seg[k], k + 1 < groups ? seg[k + 1] : old_size, first[k + 1], 0, nullptr, 0);
      put_group(k);
    }
  } else {
    par->for_range(parts, 1, [&](std::size_t p0, std::size_t p1) {
      for (std::size_t p = p0; p < p1; ++p)
        move_part(p, p == 0 ? cut[0] : cut[p] + first[group_at[p]], aside.data() + aside_at[p]);
    });
  }
  // New offsets: each source's start moves by the additions at sources before it.
  std::size_t added = 0, k = 0;
  for (std::size_t i = 0; i + 1 < nl.offset.size(); ++i) {
    while (k < adds.size() && adds[k].first == i) ++k, ++added;
    nl.offset[i + 1] += static_cast<std::uint32_t>(added);
  }
}

/// Sorts the entries of every source in `sources` by `key` of their targets (the stable ids: the canonical
/// order of neighbour_search, kept after add_pairs appended to those sources).
template <class Key>
inline void sort_by_key(neighbour_list& nl, std::span<const std::uint32_t> sources, std::span<const Key> key) {
  for (auto i : sources)
    std::sort(nl.index.begin() + nl.offset[i], nl.index.begin() + nl.offset[i + 1],
              [key](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
}

/// Whether j is in i's list.
inline bool listed(const neighbour_list& nl, std::size_t i, std::uint32_t j) {
  const auto row = nl.of(i);
  return std::find(row.begin(), row.end(), j) != row.end();
}

}  // namespace swsph::engine
