#pragma once
/// \file scratch.hpp
/// Work arrays shared by the systems of a step (the world resource `engine/scratch`). A system that needs
/// per-particle arrays only while it runs (the neighbour search's coordinate copies and cell grid, cell_sort's
/// grid, internal_forces' per-particle factors, depth_newton's growth bounds) takes vectors from numbered
/// slots at the start of its run and gives them back at its end. The step then holds one set of such arrays,
/// each slot as large as its largest user needs, instead of one set per system (at 1e6 particles 70 MB held
/// at once before, 33 MB with the pool), and a slot keeps its capacity from step to step, so once warm
/// nothing is allocated or faulted in (freeing the arrays after each use instead would make every step fault
/// in tens of MB afresh).
/// Slots by convention: reals 0-2 (the search's x, y, h copies; internal_forces' wave speed, pressure
/// factor and volume m/ρ in 0-2, its A − D in 3-4 with the surface-gradient pressure; gradients' volume in 2;
/// depth_newton's bound in 0; cell_sort's column buffer in 0), std::uint32_t 0-2 (a cell grid's
/// keys, order and cell starts, cell_grid::borrow) and 3 (the search's extra-pair offsets).
/// A system that takes from the pool declares write_resource(scratch_resource), so that under the
/// task-graph scheduler no two users run at once. Contents are not kept: a taken vector holds whatever its
/// last user left in it (its size included), and a taker sets every element it reads.

#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "engine/real.hpp"

namespace swsph::engine {

/// Name of the world resource.
inline constexpr const char* scratch_resource = "engine/scratch";

/// The pool of work vectors (element types real and std::uint32_t).
class scratch {
 public:
  /// The vector in `slot` (empty if the slot is new or already taken); the slot is left empty.
  template <class T>
  std::vector<T> take(std::size_t slot) {
    auto& s = slots<T>();
    if (slot >= s.size()) s.resize(slot + 1);
    return std::move(s[slot]);
  }
  /// Puts `v` into `slot` for the next taker (a vector already there is freed).
  template <class T>
  void give(std::size_t slot, std::vector<T>&& v) {
    auto& s = slots<T>();
    if (slot >= s.size()) s.resize(slot + 1);
    s[slot] = std::move(v);
  }
  /// Bytes held by the vectors in the slots (their capacity; a taken vector counts with its taker).
  std::size_t bytes() const {
    std::size_t b = 0;
    for (const auto& v : reals_) b += v.capacity() * sizeof(real);
    for (const auto& v : u32_) b += v.capacity() * sizeof(std::uint32_t);
    return b;
  }

 private:
  template <class T>
  std::vector<std::vector<T>>& slots() {
    static_assert(std::is_same_v<T, real> || std::is_same_v<T, std::uint32_t>, "scratch holds real and uint32");
    if constexpr (std::is_same_v<T, real>)
      return reals_;
    else
      return u32_;
  }
  std::vector<std::vector<real>> reals_;
  std::vector<std::vector<std::uint32_t>> u32_;
};

/// A vector taken from a pool slot for a scope and given back at its end (no pool: a vector of its own).
template <class T>
class scratch_vector {
 public:
  scratch_vector(scratch* pool, std::size_t slot) : pool_(pool), slot_(slot) {
    if (pool_) v = pool_->take<T>(slot_);
  }
  ~scratch_vector() {
    if (pool_) pool_->give<T>(slot_, std::move(v));
  }
  scratch_vector(const scratch_vector&) = delete;
  scratch_vector& operator=(const scratch_vector&) = delete;
  /// The vector (resize it as needed: its capacity comes from the slot).
  std::vector<T> v;

 private:
  scratch* pool_;
  std::size_t slot_;
};

/// Where v cannot hold n elements, its storage is freed first and allocated anew with room for n + n/8 (left
/// untouched, so not resident until written). Its values are dropped, so this is for a caller that then writes
/// every element (the two below, a neighbour list's fill).
template <class T, class A>
void reserve_with_room(std::vector<T, A>& v, std::size_t n) {
  if (v.capacity() >= n) return;
  std::vector<T, A>().swap(v);
  v.reserve(n + n / 8);
}
/// v = values (a sized range), keeping v's storage where they fit and growing it by 1/8 more than needed
/// where not. For per-step copies of a set that grows a few rows a step (splitting): `assign` reallocates to
/// the exact size, so each step's copy went to fresh, unfaulted pages (measured: cell_sort's displacement
/// baseline, two copies of the coordinates, took 0.67 instead of 0.42 ms a step on DBDB at 0.005 m until
/// glibc's allocator happened to hold freed pages of that size).
template <class T, class Range>
void assign_keeping_room(std::vector<T>& v, const Range& values) {
  reserve_with_room(v, values.size());
  v.assign(values.begin(), values.end());
}
/// v = n copies of value, with the same rule (a per-step array of one entry a row or a cell, as a set or its
/// bounding box grows).
template <class T>
void assign_keeping_room(std::vector<T>& v, std::size_t n, const T& value) {
  reserve_with_room(v, n);
  v.assign(n, value);
}

}  // namespace swsph::engine
