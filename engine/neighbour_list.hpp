#pragma once
/// \file neighbour_list.hpp
/// Compact (CSR) neighbour lists: offset[i] .. offset[i+1] indexes the neighbours of source particle i in
/// `index` (rows of the target set). Built once per step, read by every neighbour pass (gather form, no
/// atomics). No limit on neighbours per particle.

#include <cstdint>
#include <span>
#include <vector>

namespace swsph::engine {

/// CSR neighbour list from a source set to a target set.
struct neighbour_list {
  std::vector<std::uint32_t> offset;  ///< size = sources + 1
  std::vector<std::uint32_t> index;   ///< target rows

  /// Source particles covered.
  std::size_t sources() const { return offset.empty() ? 0 : offset.size() - 1; }
  /// Directed pairs.
  std::size_t pairs() const { return index.size(); }
  /// Neighbours of source i.
  std::span<const std::uint32_t> of(std::size_t i) const {
    return {index.data() + offset[i], index.data() + offset[i + 1]};
  }
};

/// The generic neighbour loop: f(j) for every neighbour j of i.
template <class F>
inline void for_each_neighbour(const neighbour_list& nl, std::size_t i, F&& f) {
  for (std::uint32_t k = nl.offset[i]; k < nl.offset[i + 1]; ++k) f(nl.index[k]);
}

}  // namespace swsph::engine
