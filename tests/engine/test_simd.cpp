// Proves the SIMD helpers of engine/simd.hpp: select/vmax/vmin mean the same lane by lane as their scalar
// overloads, a lane block pads a short tail of a CSR list with the source row, and gather reads the rows.
#include <doctest/doctest.h>

#include <cstdint>
#include <vector>

#include "engine/simd.hpp"

using namespace swsph;
using engine::vreal;

TEST_CASE("select, vmax and vmin agree lane by lane with the scalar overloads") {
  // Exact equality: the same comparison per lane.
  const vreal a([](auto l) { return real(0.5) * static_cast<real>(l) - 1; });
  const vreal b([](auto l) { return real(3) - static_cast<real>(l); });
  const auto m = a < b;
  const vreal s = engine::select(m, a, b), hi = engine::vmax(a, b), lo = engine::vmin(a, b);
  for (std::size_t l = 0; l < engine::lanes; ++l) {
    CHECK(real(s[l]) == engine::select(a[l] < b[l], real(a[l]), real(b[l])));
    CHECK(real(hi[l]) == engine::vmax(real(a[l]), real(b[l])));
    CHECK(real(lo[l]) == engine::vmin(real(a[l]), real(b[l])));
  }
}

TEST_CASE("a lane block holds the list's entries and pads the tail with the source row; gather reads them") {
  const std::uint32_t n = static_cast<std::uint32_t>(engine::lanes) + 3;
  std::vector<std::uint32_t> index(n);
  std::vector<real> column(2 * n);
  for (std::uint32_t k = 0; k < n; ++k) index[k] = 2 * k + 1;
  for (std::uint32_t k = 0; k < 2 * n; ++k) column[k] = real(10) * static_cast<real>(k);
  const std::uint32_t self = 0;
  const auto full = engine::block_at(index.data(), 0, n, self);
  CHECK(full.used == engine::lanes);
  const auto tail = engine::block_at(index.data(), static_cast<std::uint32_t>(engine::lanes), n, self);
  CHECK(tail.used == 3);
  const vreal g = engine::gather(column, tail);
  for (std::uint32_t l = 0; l < engine::lanes; ++l) {
    const std::uint32_t row = l < 3 ? index[engine::lanes + l] : self;
    CHECK(tail.row[l] == row);
    CHECK(real(g[l]) == column[row]);
  }
}

TEST_CASE("load_rows reads a block of rows and zero-pads a partial one; store_rows writes only its rows") {
  const std::size_t n = engine::lanes + 3;
  std::vector<real> column(n);
  for (std::size_t k = 0; k < n; ++k) column[k] = real(1) + static_cast<real>(k);
  const vreal full = engine::load_rows(column.data(), 0, engine::lanes);
  const vreal part = engine::load_rows(column.data(), engine::lanes, 3);
  for (std::size_t l = 0; l < engine::lanes; ++l) {
    CHECK(real(full[l]) == column[l]);
    CHECK(real(part[l]) == (l < 3 ? column[engine::lanes + l] : real(0)));
  }
  std::vector<real> out(n + 1, real(-7));  // one row beyond the partial block must stay untouched
  engine::store_rows(full * 2, out.data(), 0, engine::lanes);
  engine::store_rows(part * 2, out.data(), engine::lanes, 3);
  for (std::size_t k = 0; k < n; ++k) CHECK(out[k] == 2 * column[k]);
  CHECK(out[n] == real(-7));
}
