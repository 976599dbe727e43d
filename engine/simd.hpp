#pragma once
/// \file simd.hpp
/// SIMD through a library: the C++ Parallelism TS 2 (`<experimental/simd>`, shipped with libstdc++), no
/// intrinsics. `vreal` is the widest vector of `real` the build targets (8 doubles with AVX-512, 4 with AVX2;
/// the build uses -march=native unless SWSPH_NATIVE is off). The helpers below have a scalar and a vector
/// overload with the same meaning, so an evaluator written once as a template serves both: `select(m, a, b)`
/// (a where m holds, else b; no branch), `vmax`/`vmin`, and `sqrt`/`abs`/`exp` found by ADL (std:: for real,
/// the TS's for vreal). A scalar evaluation through these templates performs the same operations, in the
/// same order, as the plain scalar code, so its results are bit-identical to it.
///
/// Neighbour passes gather each particle's neighbours into lane-width blocks (`gather`), with the padding
/// lanes pointing at the particle itself (a self pair, r = 0, which every pass masks out), compute with
/// masks instead of branches and fold each particle's vector sums with `reduce`: the result depends on the
/// list order and the lane count only, never on the backend or the thread count.

#include <experimental/simd>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

#include "engine/parallel.hpp"
#include "engine/real.hpp"

/// Forces inlining of the small SIMD helpers and evaluators: GCC otherwise keeps some of them out of line and
/// passes every vector through memory (measured: a third of the pair loop's time in calls).
#define SWSPH_SIMD_INLINE [[gnu::always_inline]] inline
/// Put after a pair loop's lambda parameters: everything it calls is inlined into it. GCC keeps the lane
/// generator of `gather` out of line in a loop with many gathers (measured: 6 % of the DBDB step in calls
/// from internal_forces, each passing the vector through memory).
/// Not under AddressSanitizer (scripts/sanitize.sh): there flattening the pair loops, with everything their
/// kernels, evaluators and gathers call, made internal_forces.cpp alone take over 40 CPU-minutes to compile
/// (ASan's and UBSan's instrumentation of one huge function per instantiation), most of CI's time.
#if defined(__SANITIZE_ADDRESS__)
#define SWSPH_SIMD_FLATTEN
#else
#define SWSPH_SIMD_FLATTEN __attribute__((flatten))
#endif

namespace swsph::engine {

namespace stdx = std::experimental;

/// The native vector of `real`.
using vreal = stdx::native_simd<real>;
/// Its mask.
using vmask = vreal::mask_type;
/// Lanes per vector.
inline constexpr std::size_t lanes = vreal::size();

/// a where m, else b (scalar).
SWSPH_SIMD_INLINE constexpr real select(bool m, real a, real b) { return m ? a : b; }
/// a where m, else b (lane by lane).
SWSPH_SIMD_INLINE vreal select(const vmask& m, const vreal& a, vreal b) {
  stdx::where(m, b) = a;
  return b;
}
/// std::max(a, b) (scalar).
SWSPH_SIMD_INLINE constexpr real vmax(real a, real b) { return std::max(a, b); }
/// Lane-wise maximum.
SWSPH_SIMD_INLINE vreal vmax(const vreal& a, const vreal& b) { return stdx::max(a, b); }
/// std::min(a, b) (scalar).
SWSPH_SIMD_INLINE constexpr real vmin(real a, real b) { return std::min(a, b); }
/// Lane-wise minimum.
SWSPH_SIMD_INLINE vreal vmin(const vreal& a, const vreal& b) { return stdx::min(a, b); }

/// The mask as bits (lane l in bit l), for loops over the set lanes only. libstdc++'s bitset conversion (an
/// extension the TS's authors propose for the standard); a mask register move with AVX-512.
SWSPH_SIMD_INLINE std::uint32_t lane_bits(const vmask& m) {
  static_assert(lanes <= 32);
  return static_cast<std::uint32_t>(m.__to_bitset().to_ulong());
}

/// The row indices of one lane-width block of a CSR list: entries k .. k + lanes of `index` up to `end`; the
/// lanes past `end` repeat `self` (the source particle, masked out by the caller through r = 0).
struct lane_block {
  std::uint32_t row[lanes];  ///< target rows, one per lane
  std::uint32_t used;        ///< lanes holding real entries
};

/// Fills a block from index[k .. min(k + lanes, end)).
SWSPH_SIMD_INLINE lane_block block_at(const std::uint32_t* index, std::uint32_t k, std::uint32_t end, std::uint32_t self) {
  lane_block b;
  b.used = std::min<std::uint32_t>(static_cast<std::uint32_t>(lanes), end - k);
  for (std::uint32_t l = 0; l < lanes; ++l) b.row[l] = l < b.used ? index[k + l] : self;
  return b;
}

/// Rows i0 .. i0 + count of a column (count ≤ lanes) as a vector, the lanes past count 0: a streaming pass
/// over every row takes lane-width blocks with these two (the last block partly filled).
SWSPH_SIMD_INLINE vreal load_rows(const real* column, std::size_t i0, std::size_t count) {
  if (count == lanes) return vreal(column + i0, stdx::element_aligned);
  real buf[lanes] = {};
  std::copy_n(column + i0, count, buf);
  return vreal(buf, stdx::element_aligned);
}
/// Stores lanes 0 .. count of v into rows i0 .. i0 + count of a column.
SWSPH_SIMD_INLINE void store_rows(const vreal& v, real* column, std::size_t i0, std::size_t count) {
  if (count == lanes) {
    v.copy_to(column + i0, stdx::element_aligned);
    return;
  }
  real buf[lanes];
  v.copy_to(buf, stdx::element_aligned);
  std::copy_n(buf, count, column + i0);
}

/// Calls f(i0, count) for the lane-width blocks of rows [i0, i0 + count) that cover [0, n) (count = lanes but in
/// the last block), in parallel: a pass over every row a vector at a time, with load_rows and store_rows.
template <class F>
void parallel_for_row_blocks(parallel& p, std::size_t n, F&& f) {
  parallel_for(p, (n + lanes - 1) / lanes, [&](std::size_t b) {
    const std::size_t i0 = b * lanes;
    f(i0, std::min(lanes, n - i0));
  });
}

/// column[row[l]] in lane l.
SWSPH_SIMD_INLINE vreal gather(std::span<const real> column, const lane_block& b) {
  return vreal([&](auto l) { return column[b.row[l]]; });
}

}  // namespace swsph::engine
