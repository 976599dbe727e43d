// The shares by cost of engine/parallel.hpp: cost_runs (and balanced_runs) cut a running cost into runs of about
// equal cost, and for_each_run_by_cost / parallel_for_by_cost visit every item exactly once, in whole runs,
// under every backend at the thread count ctest sets (1 and 2).
#include <doctest/doctest.h>

#include <cstdint>
#include <numeric>
#include <vector>

#include "engine/parallel.hpp"
#include "test_support.hpp"

using namespace swsph;

namespace {

/// A CSR-like running cost with a dense tail (as the rows split off at the end of a store): items of cost 2
/// and, from `dense_from` on, of cost 40.
std::vector<std::uint32_t> skewed_prefix(std::size_t n, std::size_t dense_from) {
  std::vector<std::uint32_t> prefix(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + (i < dense_from ? 2 : 40);
  return prefix;
}

}  // namespace

TEST_CASE("cost_runs cuts a running cost into consecutive runs of about equal cost") {
  const std::size_t n = 10000, runs = 16;
  const auto prefix = skewed_prefix(n, 8000);
  const std::uint64_t per_item = 8;
  std::vector<std::size_t> first;
  engine::cost_runs(n, prefix, per_item, runs, first);
  REQUIRE(first.size() == runs + 1);
  CHECK(first.front() == 0);
  CHECK(first.back() == n);
  auto cost = [&](std::size_t a, std::size_t b) { return std::uint64_t(prefix[b] - prefix[a]) + per_item * (b - a); };
  const std::uint64_t total = cost(0, n), item_max = 40 + per_item;
  for (std::size_t r = 0; r < runs; ++r) {
    CHECK(first[r] <= first[r + 1]);
    // Each run holds its share of the cost to within one item (the cut is the first item past the share).
    CHECK(cost(first[r], first[r + 1]) <= total / runs + item_max);
    CHECK(cost(first[r], first[r + 1]) + item_max >= total / runs);
  }
  // By count the first half of the items would hold a small part of the cost; here the dense tail gets more runs.
  CHECK(first[runs / 2] > n / 2);

  SUBCASE("balanced_runs, given the costs item by item, cuts the same where the shares are whole") {
    std::vector<std::size_t> by_item;
    engine::balanced_runs(n, runs, [&](std::size_t k) { return static_cast<double>(prefix[k + 1] - prefix[k] + per_item); },
                          by_item);
    CHECK(total % runs == 0);
    CHECK(by_item == first);
  }
  SUBCASE("a prefix that starts above zero (the owned rows of a longer list) cuts the same") {
    auto shifted = prefix;
    for (auto& p : shifted) p += 1000;
    std::vector<std::size_t> again;
    engine::cost_runs(n, shifted, per_item, runs, again);
    CHECK(again == first);
  }
  SUBCASE("items of no cost: runs by count") {
    const std::vector<std::uint32_t> flat(n + 1, 7);
    std::vector<std::size_t> by_count;
    engine::cost_runs(n, flat, 1, 4, by_count);
    CHECK(by_count == std::vector<std::size_t>{0, 2500, 5000, 7500, 10000});
  }
}

TEST_CASE("parallel_for_by_cost and for_each_run_by_cost visit every item once under every backend") {
  const int threads = test::test_threads();
  for (const auto kind : test::all_backends()) {
    CAPTURE(engine::backend_name(kind));
    auto par = engine::make_parallel(kind, threads);
    for (const std::size_t n : {std::size_t(0), std::size_t(1), std::size_t(100), std::size_t(256), std::size_t(5000)}) {
      CAPTURE(n);
      const auto prefix = skewed_prefix(n, n / 2);
      std::vector<int> seen(n, 0);
      engine::parallel_for_by_cost(*par, n, prefix, 8, [&](std::size_t i) { ++seen[i]; });
      CHECK(std::count(seen.begin(), seen.end(), 1) == static_cast<long>(n));

      // Whole runs: run r is [first[r], first[r + 1]) of cost_runs, or the one run [0, n) on one thread or
      // for a loop below two grains.
      std::vector<std::size_t> begin_of(engine::cost_runs_per_thread * static_cast<std::size_t>(threads) + 1, n + 1);
      std::vector<std::size_t> end_of(begin_of.size(), n + 1);
      const std::size_t runs = engine::for_each_run_by_cost(*par, n, prefix, 8, [&](std::size_t r, std::size_t b, std::size_t e) {
        begin_of[r] = b;
        end_of[r] = e;
      });
      if (n == 0) {
        CHECK(runs == 0);
        continue;
      }
      if (threads == 1 || n < 2 * engine::particle_grain) {
        CHECK(runs == 1);
        CHECK(begin_of[0] == 0);
        CHECK(end_of[0] == n);
        continue;
      }
      std::vector<std::size_t> first;
      engine::cost_runs(n, prefix, 8, runs, first);
      for (std::size_t r = 0; r < runs; ++r)
        if (first[r] < first[r + 1]) {
          CHECK(begin_of[r] == first[r]);
          CHECK(end_of[r] == first[r + 1]);
        }
    }
  }
}
