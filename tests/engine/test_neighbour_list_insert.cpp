// Proves that add_pairs inserts pairs into a CSR list in place with every source's additions after its own
// entries in target order (duplicates among the additions dropped, sources without additions untouched),
// for additions at the first, last and scattered sources and none at all; and that the move shared out
// between threads (lists beyond parallel_add_from entries) gives the same list under every backend, also
// where the additions crowd one range or reach past a range's own entries.
#include <doctest/doctest.h>

#include <random>

#include "engine/neighbour_list_insert.hpp"
#include "test_support.hpp"

using namespace swsph;

namespace {
engine::neighbour_list random_list(std::size_t n, unsigned seed, std::vector<std::vector<std::uint32_t>>& rows) {
  std::mt19937 rng(seed);
  engine::neighbour_list nl;
  rows.assign(n, {});
  nl.offset.push_back(0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t c = rng() % 7;  // some sources without entries
    for (std::size_t k = 0; k < c; ++k) rows[i].push_back(static_cast<std::uint32_t>(rng() % 1000));
    nl.index.insert(nl.index.end(), rows[i].begin(), rows[i].end());
    nl.offset.push_back(static_cast<std::uint32_t>(nl.index.size()));
  }
  return nl;
}
}  // namespace

TEST_CASE("add_pairs appends each source's new targets after its entries, in target order") {
  for (unsigned seed : {1u, 2u, 3u}) {
    CAPTURE(seed);
    const std::size_t n = 200;
    std::vector<std::vector<std::uint32_t>> rows;
    auto nl = random_list(n, seed, rows);
    std::mt19937 rng(seed + 100);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> adds{{0, 5000}, {199, 5001}, {199, 5000}, {0, 5000}};
    for (int k = 0; k < 40; ++k)
      adds.emplace_back(static_cast<std::uint32_t>(rng() % n), static_cast<std::uint32_t>(2000 + rng() % 50));
    auto expect = rows;
    auto sorted = adds;
    std::sort(sorted.begin(), sorted.end());
    sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
    for (const auto& [s, t] : sorted) expect[s].push_back(t);
    engine::add_pairs(nl, adds);
    REQUIRE(nl.sources() == n);
    std::size_t total = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const auto row = nl.of(i);
      CHECK(std::vector<std::uint32_t>(row.begin(), row.end()) == expect[i]);
      total += expect[i].size();
    }
    CHECK(nl.index.size() == total);
    CHECK(engine::listed(nl, 0, 5000));
    CHECK(!engine::listed(nl, 1, 5000));
  }
  std::vector<std::vector<std::uint32_t>> rows;
  auto nl = random_list(50, 9, rows);
  const auto before = nl.index;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> none;
  engine::add_pairs(nl, none);
  CHECK(nl.index == before);
}

TEST_CASE("add_pairs shared out between threads gives the serial list under every backend") {
  // Long lists (beyond parallel_add_from entries), additions: scattered, at the first and last sources only,
  // crowded in a few sources at one end, and many at one source (more than a range's entries: serial then).
  const std::size_t n = 40000;
  std::vector<std::vector<std::uint32_t>> rows;
  const auto base = random_list(n, 7, rows);
  REQUIRE(base.index.size() >= engine::parallel_add_from);
  using adds_t = std::vector<std::pair<std::uint32_t, std::uint32_t>>;
  std::vector<adds_t> cases;
  std::mt19937 rng(11);
  adds_t scattered;
  for (int k = 0; k < 300; ++k)
    scattered.emplace_back(static_cast<std::uint32_t>(rng() % n), static_cast<std::uint32_t>(3000 + rng() % 500));
  cases.push_back(scattered);
  cases.push_back({{0, 7000}, {0, 7001}, {static_cast<std::uint32_t>(n - 1), 7002}});
  adds_t crowded;
  for (std::uint32_t s = 5; s < 12; ++s)
    for (std::uint32_t t = 0; t < 40; ++t) crowded.emplace_back(s, 8000 + t);
  cases.push_back(crowded);
  adds_t late;
  for (std::uint32_t t = 0; t < 50; ++t) late.emplace_back(static_cast<std::uint32_t>(n - 3), 9000 + t);
  cases.push_back(late);
  adds_t huge;
  for (std::uint32_t t = 0; t < 200000; ++t) huge.emplace_back(1, 10000 + t);
  cases.push_back(huge);
  for (std::size_t c = 0; c < cases.size(); ++c) {
    CAPTURE(c);
    auto serial = base;
    auto adds = cases[c];
    engine::add_pairs(serial, adds);
    for (const auto kind : test::all_backends()) {
      CAPTURE(engine::backend_name(kind));
      auto par = engine::make_parallel(kind, std::max(2, test::test_threads()));
      auto shared = base;
      auto again = cases[c];
      engine::add_pairs(shared, again, par.get());
      CHECK(shared.offset == serial.offset);
      CHECK(std::equal(shared.index.begin(), shared.index.end(), serial.index.begin(), serial.index.end()));
    }
  }
}
