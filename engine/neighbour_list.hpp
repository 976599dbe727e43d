#pragma once
/// \file neighbour_list.hpp
/// Compact (CSR) neighbour lists: offset[i] .. offset[i+1] indexes the neighbours of source particle i in
/// `index` (rows of the target set). Built once per step, read by every neighbour pass (gather form, no
/// atomics). No limit on neighbours per particle.

#include <cstdint>
#include <memory>
#include <new>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

namespace swsph::engine {

/// std::allocator, except that a value-less construct (what resize does to the new elements) leaves them
/// default-initialised: for integers, unwritten. The neighbour search writes every entry of a list before
/// anything reads it, so its growth is not zero-filled first (a fresh list of 1.5e6 entries was a 6 MB memset
/// on one thread before the fill, whose threads now touch its pages first).
template <class T>
struct default_init_allocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = default_init_allocator<U>;
  };
  default_init_allocator() = default;
  template <class U>
  default_init_allocator(const default_init_allocator<U>&) noexcept {}
  template <class U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... A>
  void construct(U* p, A&&... a) {
    ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
  }
};

/// CSR neighbour list from a source set to a target set.
struct neighbour_list {
  std::vector<std::uint32_t> offset;  ///< size = sources + 1
  std::vector<std::uint32_t, default_init_allocator<std::uint32_t>> index;  ///< target rows (growth not zero-filled)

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
