// Proves that the counting sort yields a stable permutation with contiguous, correct cell ranges, that the
// cell count stays bounded, that a non-finite position is reported with the particle index, and that a grid
// on arrays borrowed from the work-array pool bins alike and gives them back.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "engine/cell_grid.hpp"
#include "test_support.hpp"

using namespace swsph;

TEST_CASE("cell order is a stable permutation grouped by cell") {
  for (auto b : test::all_backends()) {
    auto par = engine::make_parallel(b, test::test_threads());
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(-3, 5);
    std::vector<real> x(5000), y(5000);
    for (std::size_t i = 0; i < x.size(); ++i) {
      x[i] = static_cast<real>(u(rng));
      y[i] = static_cast<real>(u(rng) * 0.3);
    }
    engine::cell_grid g;
    g.build(x, y, real(0.25), *par);
    CHECK(g.cell_size() >= real(0.25));
    auto order = g.order();
    auto start = g.cell_start();
    std::vector<int> seen(x.size(), 0);
    for (auto o : order) ++seen[o];
    for (auto s : seen) CHECK(s == 1);
    const std::size_t cells = static_cast<std::size_t>(g.nx()) * static_cast<std::size_t>(g.ny());
    REQUIRE(start.size() == cells + 1);
    CHECK(start[cells] == x.size());
    for (std::size_t c = 0; c < cells; ++c)
      for (auto k = start[c]; k < start[c + 1]; ++k) {
        const auto i = order[k];
        CHECK(g.keys()[i] == c);
        const auto cx = static_cast<int>((x[i] - g.x0()) / g.cell_size());
        CHECK(std::min(cx, g.nx() - 1) == static_cast<int>(c % static_cast<std::size_t>(g.nx())));
        if (k > start[c]) CHECK(order[k - 1] < i);  // stable
      }
  }
}

TEST_CASE("cell count is capped near the particle count") {
  auto par = engine::make_parallel(engine::backend_kind::serial, 1);
  std::vector<real> x{0, 1e6}, y{0, 1e6};
  engine::cell_grid g;
  g.build(x, y, real(1e-3), *par);
  CHECK(static_cast<double>(g.nx()) * g.ny() <= 16.0);
  std::vector<real> none;
  g.build(none, none, real(1), *par);
  CHECK(g.order().empty());
  int visits = 0;
  g.for_each_candidate(0, 0, [&](std::uint32_t) { ++visits; });
  CHECK(visits == 0);
}

TEST_CASE("a NaN position is reported with its index") {
  auto par = engine::make_parallel(engine::backend_kind::serial, 1);
  std::vector<real> x{0, 1, std::nan(""), 3}, y{0, 0, 0, 0};
  engine::cell_grid g;
  CHECK_THROWS_WITH(g.build(x, y, real(1), *par, "set 'fluid'"), doctest::Contains("particle 2"));
}

TEST_CASE("a grid built on arrays borrowed from the pool bins alike and gives them back") {
  for (auto b : test::all_backends()) {
    CAPTURE(engine::backend_name(b));
    auto par = engine::make_parallel(b, test::test_threads());
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> u(0, 2);
    std::vector<real> x(3000), y(3000);
    for (std::size_t i = 0; i < x.size(); ++i) {
      x[i] = static_cast<real>(u(rng));
      y[i] = static_cast<real>(u(rng));
    }
    engine::cell_grid own;
    own.build(x, y, real(0.1), *par);
    engine::scratch pool;
    for (int pass = 0; pass < 2; ++pass) {  // the second pass reuses what the first left in the slots
      engine::cell_grid g;
      g.borrow(pool);
      g.build(x, y, real(0.1), *par);
      CHECK(std::equal(g.order().begin(), g.order().end(), own.order().begin(), own.order().end()));
      CHECK(std::equal(g.cell_start().begin(), g.cell_start().end(), own.cell_start().begin(),
                       own.cell_start().end()));
      CHECK(std::equal(g.keys().begin(), g.keys().end(), own.keys().begin(), own.keys().end()));
      g.give_back(pool);
      CHECK(g.order().empty());
      CHECK(g.keys().empty());
      CHECK(pool.bytes() >= (2 * x.size() + own.cell_start().size()) * sizeof(std::uint32_t));
    }
  }
}
