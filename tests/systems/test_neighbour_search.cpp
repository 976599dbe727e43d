// Proves that the cell-linked neighbour search returns exactly the brute-force pair sets, for every
// criterion (symmetric max-h, source h, target h), on random 1-D and 2-D clouds with widely varying h,
// empty cells, particles on cell boundaries, one particle and zero particles, under every backend; and that
// the system writes the lists it declares, around the depth predictor's h when asked; and that a builder
// reused as the lists grow and shrink writes the same lists, in the same order, as a fresh one; and that a
// build taking its grid and coordinate copies from the work-array pool (engine/scratch.hpp) writes the same
// lists and leaves those arrays in the pool, not in the builder; and that the big targets' vector walk within
// one set lists the same pairs, in the same order, as the scalar walk; and that against a static target
// grid far coarser than the supports (walls) the lists stay exact and in index order.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "components/neighbours.hpp"
#include "components/particle.hpp"
#include "engine/scheduler.hpp"
#include "components/shallow_water.hpp"
#include "systems/depth_newton/depth_predictor.hpp"
#include "systems/neighbour_search/append_hits.hpp"
#include "systems/neighbour_search/neighbour_search.hpp"
#include "test_support.hpp"

using namespace swsph;
using systems::search_criterion;

namespace {
struct cloud {
  std::vector<real> x, y, h;
  systems::point_cloud view() const { return {x, y, h}; }
};

cloud random_cloud(std::size_t n, int dim, double hmin, double hmax, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  cloud c;
  for (std::size_t i = 0; i < n; ++i) {
    // Clustered: two blobs with a gap, so many cells are empty.
    const double side = u(rng) < 0.5 ? 0.0 : 3.0;
    c.x.push_back(static_cast<real>(side + u(rng)));
    c.y.push_back(dim == 2 ? static_cast<real>(u(rng)) : real(0));
    c.h.push_back(static_cast<real>(hmin * std::pow(hmax / hmin, u(rng))));  // log-uniform
  }
  return c;
}

cloud lattice_on_boundaries(int m, real spacing, real h) {
  // With all h equal, cells have side 2h = spacing: points sit exactly on cell boundaries.
  cloud c;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) {
      c.x.push_back(spacing * static_cast<real>(i));
      c.y.push_back(spacing * static_cast<real>(j));
      c.h.push_back(h);
    }
  return c;
}

using pair_set = std::set<std::pair<std::uint32_t, std::uint32_t>>;

pair_set brute(const cloud& s, const cloud& t, search_criterion c, real k, bool same) {
  pair_set out;
  for (std::uint32_t i = 0; i < s.x.size(); ++i)
    for (std::uint32_t j = 0; j < t.x.size(); ++j) {
      if (same && i == j) continue;
      const real dx = s.x[i] - t.x[j], dy = s.y[i] - t.y[j];
      const real r2 = dx * dx + dy * dy;
      const real h = c == search_criterion::symmetric ? std::max(s.h[i], t.h[j])
                     : c == search_criterion::source_h ? s.h[i]
                                                        : t.h[j];
      if (r2 < k * k * h * h) out.emplace(i, j);
    }
  return out;
}

pair_set listed(const engine::neighbour_list& nl) {
  pair_set out;
  for (std::uint32_t i = 0; i < nl.sources(); ++i)
    for (auto j : nl.of(i)) CHECK(out.emplace(i, j).second);  // no duplicates
  return out;
}

void check_all(const cloud& s, const cloud& t, bool same) {
  for (auto b : test::all_backends()) {
    auto par = engine::make_parallel(b, test::test_threads());
    engine::scratch pool;  // shared by the criteria in turn, as the step's systems share it
    for (auto c : {search_criterion::symmetric, search_criterion::source_h, search_criterion::target_h}) {
      CAPTURE(engine::backend_name(b));
      CAPTURE(static_cast<int>(c));
      systems::neighbour_builder nb;
      engine::neighbour_list nl;
      nb.build(*par, s.view(), t.view(), c, real(2), same, nl);
      REQUIRE(nl.sources() == s.x.size());
      CHECK(listed(nl) == brute(s, t, c, real(2), same));
      // With the work-array pool: the same list, entry by entry, and the grid and copies are not held by
      // the builder between builds but left in the pool's slots.
      systems::neighbour_builder pooled;
      engine::neighbour_list pl;
      pooled.build(*par, s.view(), t.view(), c, real(2), same, pl, "targets", 1, 1, nullptr, &pool);
      CHECK(pl.offset == nl.offset);
      CHECK(pl.index == nl.index);
      const std::size_t copies = 2 * t.x.size() * sizeof(real) + 2 * t.x.size() * sizeof(std::uint32_t);
      CHECK(pooled.held_bytes() + copies <= nb.held_bytes());
      CHECK(pool.bytes() >= copies);
    }
  }
}
}  // namespace

TEST_CASE("2-D random cloud with very different h matches brute force") {
  const auto c = random_cloud(1500, 2, 0.002, 0.2, 3);
  check_all(c, c, true);
}

TEST_CASE("1-D random cloud matches brute force") {
  const auto c = random_cloud(1200, 1, 0.001, 0.05, 5);
  check_all(c, c, true);
}

TEST_CASE("particles exactly on cell boundaries") {
  const auto c = lattice_on_boundaries(30, real(0.5), real(0.25));
  check_all(c, c, true);
}

TEST_CASE("cross-set search (fluid to bed-like targets)") {
  const auto s = random_cloud(700, 2, 0.01, 0.05, 8);
  const auto t = random_cloud(900, 2, 0.03, 0.3, 9);
  check_all(s, t, false);
}

TEST_CASE("one particle, zero particles, coincident particles") {
  cloud one;
  one.x = {1};
  one.y = {2};
  one.h = {0.1f};
  check_all(one, one, true);
  cloud none;
  check_all(none, none, true);
  check_all(none, one, false);
  check_all(one, none, false);
  cloud twin;
  twin.x = {1, 1, 1};
  twin.y = {2, 2, 2.5};
  twin.h = {0.1f, 0.1f, 0.1f};
  check_all(twin, twin, true);  // coincident distinct particles are neighbours
}

TEST_CASE("a static target grid far coarser than the supports (walls) gives exact lists, in index order") {
  // Targets: a tank's walls, 1 200 points along a 26 x 12 perimeter and an inner wall, so the cached grid's
  // cells are capped near 2 400 and come out far wider than the sources' supports; sources: a cloud over and
  // beyond the tank (some outside the targets' box), some exactly one support from a wall point. Each source
  // reads only the cells its disk reaches and skips cells without a target (neighbour_builder::build): the
  // lists must still be the brute-force ones, with and without a skin, over rebuilds that reuse the grid.
  cloud walls;
  auto segment = [&](real x0, real y0, real x1, real y1, int m) {
    for (int k = 0; k < m; ++k) {
      const real t = static_cast<real>(k) / static_cast<real>(m);
      walls.x.push_back(x0 + t * (x1 - x0));
      walls.y.push_back(y0 + t * (y1 - y0));
      walls.h.push_back(real(0.05));
    }
  };
  segment(0, 0, 26, 0, 300);
  segment(26, 0, 26, 12, 150);
  segment(26, 12, 0, 12, 300);
  segment(0, 12, 0, 0, 150);
  segment(8, 0, 8, 12, 300);
  cloud src = random_cloud(4000, 2, 0.02, 0.6, 21);
  for (std::size_t i = 0; i < src.x.size(); ++i) {
    src.x[i] = src.x[i] * real(7) - real(1.5);  // over [-1.5, 26.5] x [-1.5, 13.5]
    src.y[i] = src.y[i] * real(15) - real(1.5);
  }
  for (std::size_t k = 0; k < walls.x.size(); k += 97) {  // one support (2 h) from a wall point, either side
    for (const real f : {real(1) - real(1e-7), real(1), real(1) + real(1e-7)}) {
      src.x.push_back(walls.x[k] + 2 * real(0.1) * f);
      src.y.push_back(walls.y[k]);
      src.h.push_back(real(0.1));
    }
  }
  for (auto b : test::all_backends()) {
    CAPTURE(engine::backend_name(b));
    auto par = engine::make_parallel(b, test::test_threads());
    for (auto c : {search_criterion::source_h, search_criterion::target_h}) {
      CAPTURE(static_cast<int>(c));
      systems::neighbour_builder nb;
      engine::neighbour_list nl;
      const std::uint64_t epoch = 1;
      auto moved = src;
      for (int round = 0; round < 3; ++round) {
        const real skin = round == 1 ? real(1.05) : real(1);
        nb.build(*par, moved.view(), walls.view(), c, real(2), false, nl, "walls", skin, 1, &epoch);
        auto scaled = moved;
        for (auto& hh : scaled.h) hh *= skin;
        CHECK(listed(nl) == brute(scaled, walls, c, real(2), false));
        for (std::uint32_t i = 0; i < nl.sources(); ++i) {
          const auto row = nl.of(i);
          CHECK(std::is_sorted(row.begin(), row.end()));
        }
        for (std::size_t i = 0; i < moved.x.size(); ++i) moved.x[i] += real(0.03);
      }
    }
  }
}

TEST_CASE("the system writes every declared list") {
  using namespace components;
  for (auto b : test::all_backends()) {
    engine::world w;
    auto fill = [](engine::particle_store& st, const cloud& c) {
      st.add<position_x>();
      st.add<position_y>();
      st.add<smoothing_length>();
      st.append(c.x.size());
      std::copy(c.x.begin(), c.x.end(), st.get<position_x>().begin());
      std::copy(c.y.begin(), c.y.end(), st.get<position_y>().begin());
      std::copy(c.h.begin(), c.h.end(), st.get<smoothing_length>().begin());
    };
    const auto f = random_cloud(800, 2, 0.01, 0.04, 11);
    const auto v = random_cloud(300, 2, 0.01, 0.01, 12);
    const auto bd = random_cloud(500, 2, 0.02, 0.02, 13);
    fill(w.add_set("fluid"), f);
    fill(w.add_set("virtual"), v);
    fill(w.add_set("bed"), bd);
    engine::pipeline p;
    p.emplace<systems::neighbour_search>("fluid", systems::neighbour_search::standard_targets(true, false, true),
                                         real(2));
    p.build();
    for (auto& n : p.nodes()) n.sys->attach(w);
    auto s = engine::make_scheduler(b, test::test_threads());
    s->prepare(p);
    // Several steps with the fluid moving and growing h: the cached grids of the static sets (virtual, bed)
    // must still give exact lists.
    auto moved = f;
    for (int step = 0; step < 3; ++step) {
      s->run_step(w);
      CHECK(listed(w.get<engine::neighbour_list>(neighbours::fluid_fluid)) ==
            brute(moved, moved, search_criterion::symmetric, 2, true));
      CHECK(listed(w.get<engine::neighbour_list>(neighbours::fluid_virtual)) ==
            brute(moved, v, search_criterion::source_h, 2, false));
      CHECK(listed(w.get<engine::neighbour_list>(neighbours::fluid_bed)) ==
            brute(moved, bd, search_criterion::target_h, 2, false));
      auto& st = w.set("fluid");
      for (std::size_t i = 0; i < moved.x.size(); ++i) {
        moved.x[i] += real(0.01) * static_cast<real>(step + 1);
        moved.h[i] *= real(1.3);
      }
      std::copy(moved.x.begin(), moved.x.end(), st.get<position_x>().begin());
      std::copy(moved.h.begin(), moved.h.end(), st.get<smoothing_length>().begin());
    }
  }
}

TEST_CASE("with predict_dim the lists follow the depth predictor's h, kept in search_smoothing_length") {
  // Expanding (D < 0, h grows; some far enough for the exponential branch) and compressing particles: the
  // stored h is exactly the predictor's and the lists are the brute-force ones for skin x that h.
  using namespace components;
  const real skin = real(1.1), dt = real(0.01);
  for (auto b : test::all_backends()) {
    CAPTURE(engine::backend_name(b));
    engine::world w;
    auto& st = w.add_set("fluid");
    st.add<position_x>();
    st.add<position_y>();
    st.add<smoothing_length>();
    st.add<search_smoothing_length>();
    st.add<continuity_rate>();
    const auto f = random_cloud(900, 2, 0.01, 0.04, 31);
    st.append(f.x.size());
    std::copy(f.x.begin(), f.x.end(), st.get<position_x>().begin());
    std::copy(f.y.begin(), f.y.end(), st.get<position_y>().begin());
    std::copy(f.h.begin(), f.h.end(), st.get<smoothing_length>().begin());
    auto D = st.get<continuity_rate>();
    for (std::size_t i = 0; i < D.size(); ++i) D[i] = static_cast<real>((static_cast<double>(i % 13) - 8.0) * 20.0);
    w.clock().dt = dt;
    engine::pipeline p;
    p.emplace<systems::neighbour_search>("fluid", systems::neighbour_search::standard_targets(false, false, false),
                                         real(2), skin, 2);
    p.build();
    for (auto& n : p.nodes()) n.sys->attach(w);
    auto s = engine::make_scheduler(b, test::test_threads());
    s->prepare(p);
    s->run_step(w);
    cloud expect = f;
    const auto hs = st.get<search_smoothing_length>();
    bool grew = false, shrank = false;
    for (std::size_t i = 0; i < f.x.size(); ++i) {
      const real want = systems::predicted_smoothing_length(f.h[i], dt, D[i], real(0.5));
      CHECK(hs[i] == want);
      grew = grew || want > real(1.5) * f.h[i];
      shrank = shrank || want < f.h[i];
      expect.h[i] = skin * hs[i];
    }
    CHECK(grew);
    CHECK(shrank);
    CHECK(listed(w.get<engine::neighbour_list>(neighbours::fluid_fluid)) ==
          brute(expect, expect, search_criterion::symmetric, 2, true));
  }
}

TEST_CASE("a few particles with a huge h among many small ones (wet/dry front)") {
  // Cells follow the typical h; the few large ones go through the wide-stencil and big-target paths.
  auto c = random_cloud(2000, 2, 0.01, 0.012, 21);
  for (std::size_t k = 0; k < 2000; k += 400) c.h[k] = real(0.3);
  check_all(c, c, true);
  auto one_d = random_cloud(1500, 1, 0.002, 0.003, 22);
  one_d.h[7] = real(0.2);
  check_all(one_d, one_d, true);
  // Big targets in another set: they walk a grid of the sources, some of which lie outside the targets' box.
  auto targets = random_cloud(800, 2, 0.01, 0.012, 23);
  for (std::size_t k = 0; k < 800; k += 100) targets.h[k] = real(0.25);
  for (auto& x : targets.x) x = static_cast<real>(x * 0.8 + 0.1);
  check_all(c, targets, false);
}

TEST_CASE("big targets within one set: the vector walk lists what the scalar walk lists, prefix sources too") {
  // Within one set (the same arrays for sources and targets) the big targets' walk tests candidates a vector
  // at a time; handed copies of the arrays the builder takes the scalar walk. Both must give the same lists,
  // entry by entry, with a skin, and with the sources a prefix of the targets (the halo rows of a rank),
  // and the pairs of brute force over the skinned h.
  auto c = random_cloud(3000, 2, 0.004, 0.006, 31);
  for (std::size_t k = 0; k < c.h.size(); k += 37) c.h[k] = static_cast<real>(c.h[k] * (2 + k % 5));
  const cloud copy = c;
  const real skin = real(1.1);
  cloud skinned = c;
  for (auto& h : skinned.h) h *= skin;
  for (auto b : test::all_backends()) {
    CAPTURE(engine::backend_name(b));
    auto par = engine::make_parallel(b, test::test_threads());
    for (std::size_t owned : {c.x.size(), std::size_t(2100)}) {
      CAPTURE(owned);
      const systems::point_cloud all = c.view();
      const systems::point_cloud src{all.x.first(owned), all.y.first(owned), all.h.first(owned)};
      const systems::point_cloud src_copy{std::span<const real>(copy.x).first(owned),
                                          std::span<const real>(copy.y).first(owned),
                                          std::span<const real>(copy.h).first(owned)};
      systems::neighbour_builder vec, sca;
      engine::neighbour_list nv, ns;
      vec.build(*par, src, all, search_criterion::symmetric, real(2), true, nv, "targets", skin, skin);
      sca.build(*par, src_copy, c.view(), search_criterion::symmetric, real(2), true, ns, "targets", skin, skin);
      CHECK(nv.offset == ns.offset);
      CHECK(nv.index == ns.index);
      pair_set want;
      for (const auto& p : brute(skinned, skinned, search_criterion::symmetric, real(2), true))
        if (p.first < owned) want.insert(p);
      CHECK(listed(nv) == want);
    }
  }
}

TEST_CASE("one builder reused while the lists grow and shrink gives the lists of a fresh builder") {
  // The builder writes each block into a region sized from its previous count and closes the regions up in
  // place, spills included (by all threads when every block moves left, its lower runs reading what the upper
  // ones overwrite from a copy set aside first); only a list longer than its vector is assembled anew. Every
  // build must equal, entry by entry and in order, what a fresh builder (which counts first) produces, and
  // brute force, under every backend.
  for (auto b : test::all_backends()) {
    CAPTURE(engine::backend_name(b));
    auto par = engine::make_parallel(b, test::test_threads());
    systems::neighbour_builder reused;
    engine::neighbour_list nl;
    // Negative scales grow the first 700 sources' h by |scale| and shrink the others' by 0.9: some blocks
    // outgrow their regions while the whole list still fits, so those are closed up in place with their
    // spills. A build after a larger scale shrinks every block, so every block moves left (at 2 threads and
    // from parallel_close_up_from entries, the parallel close-up with its aside copy).
    for (double scale : {1.0, 1.6, 0.7, 2.5, 1.0, 0.9, 0.8, -1.3, -1.1, 1.0, -1.5, 0.95}) {
      CAPTURE(scale);
      auto c = random_cloud(3000, 2, 0.004, 0.02, 11);
      for (std::size_t i = 0; i < c.h.size(); ++i)
        c.h[i] = static_cast<real>(c.h[i] * (scale > 0 ? scale : i < 700 ? -scale : 0.9));
      reused.build(*par, c.view(), c.view(), search_criterion::symmetric, real(2), true, nl);
      systems::neighbour_builder fresh;
      engine::neighbour_list ref;
      fresh.build(*par, c.view(), c.view(), search_criterion::symmetric, real(2), true, ref);
      CHECK(nl.offset == ref.offset);
      CHECK(nl.index == ref.index);
      CHECK(listed(nl) == brute(c, c, search_criterion::symmetric, real(2), true));
    }
  }
}

TEST_CASE("append_hits8 appends the hit lanes' rows in lane order, for every mask") {
  // The list fill's branch-free append (append_hits.hpp) against appending the set bits one by one: every
  // one of the 256 masks, after lists of every length mod 8, with the count advanced by the hits alone.
  std::mt19937 rng(7);
  for (std::uint32_t m = 0; m < 256; ++m)
    for (std::uint32_t before = 0; before < 9; ++before) {
      CAPTURE(m);
      CAPTURE(before);
      std::uint32_t rows[8];
      for (auto& r : rows) r = static_cast<std::uint32_t>(rng());
      std::vector<std::uint32_t> got(before + 8, 0xdeadbeef), want(before, 0xdeadbeef);
      for (std::uint32_t k = 0; k < before; ++k) got[k] = want[k] = k;
      for (std::uint32_t l = 0; l < 8; ++l)
        if ((m >> l) & 1u) want.push_back(rows[l]);
      const std::uint32_t count = systems::append_hits8(rows, m, got.data(), before);
      REQUIRE(count == want.size());
      CHECK(std::equal(want.begin(), want.end(), got.begin()));
    }
}
