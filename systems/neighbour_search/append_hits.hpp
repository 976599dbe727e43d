#pragma once
/// \file append_hits.hpp
/// Appending a candidate vector's hits to a neighbour list without a branch per hit (neighbour_search's list
/// fill): the 8 candidates' rows as one vector (GCC's vector extensions: a compiler feature, no intrinsics),
/// permuted so that the hit lanes come first, in lane order (`pack_order`: entry m holds the lanes of mask
/// m's set bits, lowest first), stored whole at the list's end, and the count advanced by the hits: the same
/// entries in the same order as appending them one by one. It replaces a loop over the set bits, whose trip
/// count (0-8) changes from vector to vector (DBDB 0.005 m: the list fill −29 % of its CPU time in the first
/// 110 steps, −50 % over the whole run; README "Performance").

#include <bit>
#include <cstdint>
#include <cstring>

namespace swsph::systems {

/// 8 row indices as one vector.
using rows8 = std::uint32_t __attribute__((vector_size(32)));
/// The same at the alignment of a row index, for the store at the list's end. A typed store: through memcpy
/// (a character-typed access to the compiler) each store could have changed any object, so the fill loop
/// loaded its loop-invariant pointers and captures again after every candidate vector.
using rows8_unaligned = std::uint32_t __attribute__((vector_size(32), aligned(4)));

/// For every 8-bit mask m, the lanes of its set bits, lowest first (the other entries 0).
struct pack_order_table {
  alignas(32) std::uint32_t lane[256][8];
  constexpr pack_order_table() : lane{} {
    for (unsigned m = 0; m < 256; ++m) {
      unsigned p = 0;
      for (unsigned l = 0; l < 8; ++l)
        if ((m >> l) & 1u) lane[m][p++] = l;
    }
  }
};
inline constexpr pack_order_table pack_order{};

/// Appends rows[l] for every lane l whose bit is set in `bits` (< 256) to out[count ..], in lane order, and
/// returns the new count. Reads rows[0 .. 8) and writes out[count .. count + 8) whole: both need that room.
inline std::uint32_t append_hits8(const std::uint32_t* rows, std::uint32_t bits, std::uint32_t* out,
                                  std::uint32_t count) {
  rows8 r, perm;
  std::memcpy(&r, rows, sizeof r);
  std::memcpy(&perm, pack_order.lane[bits], sizeof perm);
  const rows8 packed = __builtin_shuffle(r, perm);
  *reinterpret_cast<rows8_unaligned*>(out + count) = packed;
  return count + static_cast<std::uint32_t>(std::popcount(bits));
}

}  // namespace swsph::systems
