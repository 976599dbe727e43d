// Run under mpirun (2 and 4 ranks): proves the MPI communicator's collectives and reductions (the same bits on
// every rank), the decompositions (Zoltan's Hilbert curve and the engine's bisection: balanced parts, point and
// box assignment consistent with the partition, independent of the order the points are given in; bisection's
// cuts between a lattice's columns and rows, whichever rank holds which point) and a migration of particle rows
// to their owners that keeps every particle exactly once; owners, halo destinations and crossing reaches by
// lattice cells (engine/partition_cells.hpp) as each point's own queries; the load_balance system evening out a
// set its cuts left uneven; a halo kept between steps holding every row a halo chosen afresh holds, with its
// owners' values, through moves, reorderings and migrations.
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <random>
#include <sstream>

#include "components/particle.hpp"
#include "engine/comm.hpp"
#include "engine/decomposition.hpp"
#include "engine/halo_exchange.hpp"
#include "engine/load_balance.hpp"
#include "engine/particle_store.hpp"
#include "engine/pipeline.hpp"
#include "engine/row_exchange.hpp"
#include "engine/scheduler.hpp"
#include "engine/step_context.hpp"
#include "engine/world.hpp"

using namespace swsph;
using namespace swsph::engine;

namespace {
communicator* g_comm = nullptr;

std::uint64_t bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

/// Points of this rank: ids r, r + N, r + 2N, ... with coordinates drawn from the id (so the global point set
/// does not depend on the rank count's interleaving).
struct points {
  std::vector<double> x, y, w;
  std::vector<std::uint64_t> id;
};
points my_points(std::size_t total, int dim) {
  points p;
  for (std::uint64_t i = static_cast<std::uint64_t>(g_comm->rank()); i < total; i += static_cast<std::uint64_t>(g_comm->size())) {
    std::mt19937_64 rng(i * 7919 + 13);
    std::uniform_real_distribution<double> u(0, 1);
    p.x.push_back(100 * u(rng));
    p.y.push_back(dim == 2 ? 40 * u(rng) : 0.0);
    p.w.push_back(1);
    p.id.push_back(i);
  }
  return p;
}
/// The world's distributed run over `c`, with a Hilbert decomposition not yet partitioned.
distributed_run& hilbert_run(world& w, communicator& c) {
  auto& run = w.emplace<distributed_run>(std::string(distributed_resource));
  run.comm = &c;
  run.parts = make_decomposition(c, 2, decomposition_method::hilbert);
  return run;
}
/// This rank's 2-D points of a set of `total` (my_points) as rows of `s` with their ids, positions scaled by `scale`.
points fill_positions(particle_store& s, std::size_t total, double scale) {
  s.add<components::position_x>();
  s.add<components::position_y>();
  auto p = my_points(total, 2);
  for (std::size_t i = 0; i < p.id.size(); ++i) {
    s.reserve_ids_below(p.id[i]);
    const auto row = s.append(1);
    s.get<components::position_x>()[row] = static_cast<real>(scale * p.x[i]);
    s.get<components::position_y>()[row] = static_cast<real>(scale * p.y[i]);
  }
  return p;
}
}  // namespace

TEST_CASE("collectives gather in rank order and reduce to the same bits on every rank") {
  auto& c = *g_comm;
  REQUIRE(c.size() >= 2);
  const auto all = c.all_gather(static_cast<double>(c.rank()) + 0.5);
  for (int r = 0; r < c.size(); ++r) CHECK(all[static_cast<std::size_t>(r)] == r + 0.5);
  const double s = c.sum(0.1 * (c.rank() + 1));
  double expect = 0;
  for (int r = 0; r < c.size(); ++r) expect += 0.1 * (r + 1);
  CHECK(bits(s) == bits(expect));
  const auto everywhere = c.all_gather(bits(s));
  CHECK(std::all_of(everywhere.begin(), everywhere.end(), [&](std::uint64_t b) { return b == everywhere[0]; }));
  CHECK(c.min(static_cast<double>(c.rank())) == 0);
  CHECK(c.max(static_cast<double>(c.rank())) == c.size() - 1);
  CHECK(c.exclusive_prefix(std::uint64_t{2}) == 2u * static_cast<std::uint64_t>(c.rank()));
  CHECK(c.any(c.rank() == 1));
  CHECK_FALSE(c.any(false));
  std::vector<std::string> send(static_cast<std::size_t>(c.size()));
  for (int r = 0; r < c.size(); ++r) send[static_cast<std::size_t>(r)] = std::to_string(c.rank()) + ">" + std::to_string(r);
  const auto got = c.exchange(send);
  for (int r = 0; r < c.size(); ++r) CHECK(got[static_cast<std::size_t>(r)] == std::to_string(r) + ">" + std::to_string(c.rank()));
  const auto bytes = c.all_gather_bytes(std::string(static_cast<std::size_t>(c.rank()) * 3, 'a'));
  for (int r = 0; r < c.size(); ++r) CHECK(bytes[static_cast<std::size_t>(r)].size() == static_cast<std::size_t>(r) * 3);
}

TEST_CASE("the decomposition balances the weight and assigns points and boxes as it partitioned") {
  auto& c = *g_comm;
  for (int dim : {1, 2})
    for (auto method : {decomposition_method::hilbert, decomposition_method::bisection}) {
      CAPTURE(dim);
      CAPTURE(decomposition_method_name(method));
      auto d = make_decomposition(c, dim, method);
      auto p = my_points(4000, dim);
      const auto owner = d->partition(p.x, p.y, p.w, p.id);
      REQUIRE(owner.size() == p.id.size());
      std::vector<double> mine(static_cast<std::size_t>(c.size()), 0.0);
      for (std::size_t i = 0; i < owner.size(); ++i) {
        REQUIRE(owner[i] >= 0);
        REQUIRE(owner[i] < c.size());
        mine[static_cast<std::size_t>(owner[i])] += 1;
        CHECK(d->owner_of(p.x[i], p.y[i]) == owner[i]);
        const auto meet = d->ranks_meeting(p.x[i] - 1, p.y[i] - 1, p.x[i] + 1, p.y[i] + 1);
        CHECK(std::binary_search(meet.begin(), meet.end(), owner[i]));
      }
      for (int r = 0; r < c.size(); ++r) {
        const double owned = c.sum(mine[static_cast<std::size_t>(r)]);
        CHECK(owned == doctest::Approx(4000.0 / c.size()).epsilon(0.05));
      }
      // The same points handed over in another order: the same owners.
      std::vector<std::size_t> perm(p.id.size());
      for (std::size_t i = 0; i < perm.size(); ++i) perm[i] = perm.size() - 1 - i;
      points q;
      for (auto i : perm) {
        q.x.push_back(p.x[i]);
        q.y.push_back(p.y[i]);
        q.w.push_back(p.w[i]);
        q.id.push_back(p.id[i]);
      }
      auto d2 = make_decomposition(c, dim, method);
      const auto owner2 = d2->partition(q.x, q.y, q.w, q.id);
      for (std::size_t k = 0; k < perm.size(); ++k) CHECK(owner2[k] == owner[perm[k]]);
    }
}

TEST_CASE("bisection cuts a lattice between its columns and rows, whichever rank holds which point") {
  // A lattice of 41 x 21 points at spacing 0.01 (coordinates off by a few ulps along each column and row, as
  // after a set-up's arithmetic), whose weighted median lies on a column (and, for 4 ranks, on a row): no point
  // may lie within a quarter of the spacing of a cut, so a point moved by less than that keeps its owner.
  auto& c = *g_comm;
  const double dx = 0.01;
  const int nx = 41, ny = 21;
  std::map<std::uint64_t, int> first;  // the owners by id of the first layout
  for (int layout : {0, 1}) {  // which rank holds a point: by id modulo the ranks, or in blocks of ids
    CAPTURE(layout);
    points p;
    const auto n = static_cast<std::uint64_t>(nx * ny);
    for (std::uint64_t k = 0; k < n; ++k) {
      const auto ranks = static_cast<std::uint64_t>(c.size());
      const auto holder = layout == 0 ? k % ranks : k * ranks / n;
      if (holder != static_cast<std::uint64_t>(c.rank())) continue;
      const int i = static_cast<int>(k) % nx, j = static_cast<int>(k) / nx;
      p.x.push_back(i * dx * (1 + 1e-15 * ((j * 7) % 5 - 2)));
      p.y.push_back(j * dx * (1 + 1e-15 * ((i * 3) % 5 - 2)));
      p.w.push_back(1);
      p.id.push_back(k);
    }
    auto d = make_decomposition(c, 2, decomposition_method::bisection);
    const auto owner = d->partition(p.x, p.y, p.w, p.id);
    std::vector<double> mine(static_cast<std::size_t>(c.size()), 0.0);
    for (std::size_t i = 0; i < owner.size(); ++i) {
      mine[static_cast<std::size_t>(owner[i])] += 1;
      for (const double ox : {-0.25 * dx, 0.25 * dx})
        CHECK(d->owner_of(p.x[i] + ox, p.y[i]) == owner[i]);
      for (const double oy : {-0.25 * dx, 0.25 * dx})
        CHECK(d->owner_of(p.x[i], p.y[i] + oy) == owner[i]);
    }
    // Balanced to a column or row: no part more than 10 % above the mean.
    double top = 0, total = 0;
    for (int r = 0; r < c.size(); ++r) {
      const double l = c.sum(mine[static_cast<std::size_t>(r)]);
      total += l;
      top = std::max(top, l);
    }
    CHECK(total == static_cast<double>(n));
    CHECK(top / (total / c.size()) - 1 < 0.1);
    // Every layout of the same points gives the same owners (gathered by id on every rank).
    std::map<std::uint64_t, int> by_id;
    for (std::size_t i = 0; i < owner.size(); ++i) by_id[p.id[i]] = owner[i];
    std::string text;
    for (const auto& [id, o] : by_id) text += std::to_string(id) + ':' + std::to_string(o) + ' ';
    const auto all = c.all_gather_bytes(text);
    std::map<std::uint64_t, int> now;
    for (const auto& t : all) {
      std::istringstream in(t);
      std::string item;
      while (in >> item) now[std::stoull(item.substr(0, item.find(':')))] = std::stoi(item.substr(item.find(':') + 1));
    }
    CHECK(now.size() == n);
    if (layout == 0) first = now;
    else CHECK(now == first);
  }
}

TEST_CASE("a weighted partition moves the cut: heavy points get a rank of their own") {
  auto& c = *g_comm;
  auto d = make_decomposition(c, 2, decomposition_method::bisection);
  auto p = my_points(2000, 2);
  for (std::size_t i = 0; i < p.x.size(); ++i) p.w[i] = p.x[i] < 10 ? 50.0 : 1.0;  // the strip x < 10 is heavy
  const auto owner = d->partition(p.x, p.y, p.w, p.id);
  std::vector<double> load(static_cast<std::size_t>(c.size()), 0.0);
  for (std::size_t i = 0; i < owner.size(); ++i) load[static_cast<std::size_t>(owner[i])] += p.w[i];
  double total = 0, top = 0;
  for (int r = 0; r < c.size(); ++r) {
    const double l = c.sum(load[static_cast<std::size_t>(r)]);
    total += l;
    top = std::max(top, l);
  }
  CHECK(top / (total / c.size()) - 1 < 0.1);
}

TEST_CASE("rows migrate to their owners: every particle exactly once, every column intact") {
  auto& c = *g_comm;
  particle_store s("fluid");
  s.add<components::position_x>();
  s.add<components::position_y>();
  s.add_column<float>("plugin_concentration");
  auto p = my_points(3000, 2);
  // Ids as the points': reserve below this rank's first id, then append one by one.
  for (std::size_t i = 0; i < p.id.size(); ++i) {
    s.reserve_ids_below(p.id[i]);
    const auto row = s.append(1);
    REQUIRE(s.ids()[row] == p.id[i]);
    s.get<components::position_x>()[row] = static_cast<real>(p.x[i]);
    s.get<components::position_y>()[row] = static_cast<real>(p.y[i]);
    s.column_data<float>("plugin_concentration")[row] = static_cast<float>(p.id[i]) * 0.5f;
  }
  auto d = make_decomposition(c, 2, decomposition_method::hilbert);
  const auto owner = d->partition(p.x, p.y, p.w, p.id);
  std::vector<std::vector<std::uint32_t>> rows(static_cast<std::size_t>(c.size()));
  std::vector<std::uint8_t> keep(s.size(), 1);
  for (std::size_t i = 0; i < s.size(); ++i)
    if (owner[i] != c.rank()) {
      rows[static_cast<std::size_t>(owner[i])].push_back(static_cast<std::uint32_t>(i));
      keep[i] = 0;
    }
  std::vector<std::string> send(static_cast<std::size_t>(c.size()));
  for (int r = 0; r < c.size(); ++r)
    if (r != c.rank()) send[static_cast<std::size_t>(r)] = s.pack_rows(rows[static_cast<std::size_t>(r)]);
  const auto got = c.exchange(send);
  s.erase(keep);
  for (int r = 0; r < c.size(); ++r)
    if (r != c.rank()) s.unpack_rows(got[static_cast<std::size_t>(r)]);
  auto id = s.ids();
  auto x = s.get<components::position_x>();
  auto y = s.get<components::position_y>();
  auto conc = s.column_data<float>("plugin_concentration");
  for (std::size_t i = 0; i < s.size(); ++i) {
    CHECK(d->owner_of(x[i], y[i]) == c.rank());
    CHECK(conc[i] == static_cast<float>(id[i]) * 0.5f);
  }
  CHECK(c.sum(static_cast<std::uint64_t>(s.size())) == 3000u);
  std::uint64_t id_sum = 0;
  for (auto i : id) id_sum += i;
  CHECK(c.sum(id_sum) == 3000u * 2999u / 2);
}

TEST_CASE("owners, halo destinations and crossing reaches by lattice cells: each point's own answers, cached or not") {
  auto& c = *g_comm;
  for (auto method : {decomposition_method::hilbert, decomposition_method::bisection}) {
    CAPTURE(decomposition_method_name(method));
    auto d = make_decomposition(c, 2, method);
    auto p = my_points(3000, 2);
    const auto part = d->partition(p.x, p.y, p.w, p.id);
    // This rank's points after a migration, and points beyond every part (the owner of any point is asked).
    std::vector<double> x, y, reach;
    for (std::size_t i = 0; i < part.size(); ++i) {
      x.push_back(p.x[i] + (i % 7 == 0 ? 150.0 : 0.0));
      y.push_back(p.y[i]);
      std::mt19937_64 rng(p.id[i] * 31 + 7);
      reach.push_back(std::uniform_real_distribution<double>(0.2, 6.0)(rng));
    }
    for (const double radius : {2.5, 0.5}) {  // (0.5: blocks of cells far from every cut)
      CAPTURE(radius);
      std::vector<int> each(x.size());
      for (std::size_t i = 0; i < x.size(); ++i) each[i] = d->owner_of(x[i], y[i]);
      // Each point's own box query, for the points that stay (a leaving point's new owner sends its copies).
      std::vector<std::vector<std::uint32_t>> expect(static_cast<std::size_t>(c.size()));
      for (std::size_t i = 0; i < x.size(); ++i)
        if (each[i] == c.rank())
          for (int r : d->ranks_meeting(x[i] - radius, y[i] - radius, x[i] + radius, y[i] + radius))
            if (r != c.rank()) expect[static_cast<std::size_t>(r)].push_back(static_cast<std::uint32_t>(i));
      double widest = 0;
      for (std::size_t i = 0; i < x.size(); ++i) {
        const double r = reach[i];
        const auto meet = d->ranks_meeting(x[i] - r, y[i] - r, x[i] + r, y[i] + r);
        if (std::any_of(meet.begin(), meet.end(), [&](int k) { return k != c.rank(); })) widest = std::max(widest, r);
      }
      CHECK(widest > 0);
      // The points this rank owns alone, as after a migration, and their halo rows among them.
      std::vector<double> ox, oy;
      std::vector<std::uint32_t> at_owned(x.size());
      for (std::size_t i = 0; i < x.size(); ++i)
        if (each[i] == c.rank()) {
          at_owned[i] = static_cast<std::uint32_t>(ox.size());
          ox.push_back(x[i]);
          oy.push_back(y[i]);
        }
      auto expect_owned = expect;
      for (auto& rows : expect_owned)
        for (auto& i : rows) i = at_owned[i];
      REQUIRE(ox.size() < x.size());
      partition_cells cache, reach_cache, owned_cache;
      for (int pass = 0; pass < 3; ++pass) {  // without the cache, then filling it, then from it
        CAPTURE(pass);
        std::vector<int> owner;
        std::vector<std::vector<std::uint32_t>> rows_to;
        owners_and_halo(*d, c.rank(), c.size(), x, y, radius, owner, &rows_to, pass ? &cache : nullptr);
        CHECK(owner == each);
        CHECK(rows_to == expect);
        CHECK(crossing_reach(*d, c.rank(), c.size(), x, y, reach, pass ? &reach_cache : nullptr) == widest);
        halo_of_owned(*d, c.rank(), c.size(), ox, oy, radius, rows_to, pass ? &owned_cache : nullptr);
        CHECK(rows_to == expect_owned);
      }
      CHECK(!cache.cells.empty());
      // The flat window settled the points away from the cuts by one look-up (cells whose neighbourhood meets
      // this rank's part only) and left the cut cells to their own answers.
      CHECK(cache.flat.nx > 0);
      CHECK(std::any_of(cache.flat.near.begin(), cache.flat.near.end(), [&](auto r) { return r == c.rank(); }));
      CHECK(std::any_of(cache.flat.in.begin(), cache.flat.in.end(), [](auto r) { return r == -1; }));
      {
        // Points that moved out of the window grow it, keeping what it knew; the owners are still the points'.
        const auto cells_before = cache.flat.nx * cache.flat.ny;
        std::vector<double> mx(x);
        for (auto& v : mx) v += 40.0;
        std::vector<int> owner, moved(x.size());
        for (std::size_t i = 0; i < x.size(); ++i) moved[i] = d->owner_of(mx[i], y[i]);
        owners_and_halo(*d, c.rank(), c.size(), mx, y, radius, owner, nullptr, &cache);
        CHECK(owner == moved);
        CHECK(cache.flat.nx * cache.flat.ny > cells_before);
      }
      // Cells answered by their block (one part only) where the small radius leaves blocks far from the cuts,
      // and blocks meeting several parts (the cut).
      if (radius < 1)
        CHECK(std::any_of(cache.blocks.begin(), cache.blocks.end(), [](const auto& b) { return b.second >= 0; }));
      CHECK(std::any_of(cache.blocks.begin(), cache.blocks.end(), [](const auto& b) { return b.second < 0; }));
      // The cells near the cut answered per sub-cell, some of them for the owners (the cut cells), some for the
      // halo; the owners and halo above are those of the points' own queries all the same.
      CHECK(std::any_of(cache.cells.begin(), cache.cells.end(), [](const auto& kc) {
        return std::any_of(kc.second.subs.begin(), kc.second.subs.end(), [](const auto& u) { return u.has_in; });
      }));
      CHECK(std::any_of(cache.cells.begin(), cache.cells.end(), [](const auto& kc) {
        return std::any_of(kc.second.subs.begin(), kc.second.subs.end(),
                           [](const auto& u) { return u.has_halo && u.inner == u.outer && u.outer.size() > 1; });
      }));
      CHECK(cache.side == lattice_side(radius));
      CHECK(cache.side >= radius);
      CHECK(cache.side < 1.2 * radius);
      // A new partition forgets the cells.
      d->partition(p.x, p.y, p.w, p.id);
      std::vector<int> owner;
      owners_and_halo(*d, c.rank(), c.size(), x, y, radius, owner, nullptr, &cache);
      CHECK(cache.partitions == d->partitions());
      CHECK(owner == each);
    }
  }
}

TEST_CASE("load_balance repartitions a set its cuts left uneven: even parts, every particle once at its owner") {
  auto& c = *g_comm;
  world w;
  auto& s = w.add_set("fluid");
  // The water gathered into the lower left corner (a fifth of each side) of the plane the cuts were made for.
  auto p = fill_positions(s, 3000, 0.2);
  auto& run = hilbert_run(w, c);
  run.parts->partition(p.x, p.y, p.w, p.id);  // cuts over the whole plane
  {
    std::vector<int> owner(s.size());
    auto x = s.get<components::position_x>(), y = s.get<components::position_y>();
    for (std::size_t i = 0; i < s.size(); ++i) owner[i] = run.parts->owner_of(x[i], y[i]);
    migrate_rows(c, s, owner);
  }
  const double uneven = load_imbalance(c, static_cast<double>(s.size()));
  REQUIRE(uneven > 0.5);
  rebalance_policy policy;
  policy.every = 1;
  policy.threshold = 0.1;
  pipeline pl;
  pl.emplace<load_balance>("fluid", std::string(components::position_x::label),
                           std::string(components::position_y::label), policy, balance_weight::particles, "");
  pl.build();
  auto sched = make_scheduler(backend_kind::serial, 1);
  sched->prepare(pl);
  sched->run_step(w);
  const auto& log = run.balance;
  REQUIRE(log.records.size() == 1);
  CHECK(log.checks == 1);
  CHECK(log.records[0].before == uneven);
  CHECK(log.records[0].after < 0.03);
  CHECK(log.records[0].rows > 0);
  CHECK(load_imbalance(c, static_cast<double>(s.size())) == log.records[0].after);
  auto x = s.get<components::position_x>(), y = s.get<components::position_y>();
  for (std::size_t i = 0; i < s.size(); ++i) CHECK(run.parts->owner_of(x[i], y[i]) == c.rank());
  CHECK(c.sum(static_cast<std::uint64_t>(s.size())) == 3000u);
  std::uint64_t id_sum = 0;
  for (auto i : s.ids()) id_sum += i;
  CHECK(c.sum(id_sum) == 3000u * 2999u / 2);
  // Balanced now: the next check measures and leaves the cuts alone.
  const auto partitions = run.parts->partitions();
  sched->run_step(w);
  CHECK(log.checks == 2);
  CHECK(log.records.size() == 1);
  CHECK(run.parts->partitions() == partitions);
}

TEST_CASE("a kept halo holds every row a halo chosen afresh would, with the owners' values, over moves, sorts and migrations") {
  auto& c = *g_comm;
  world w;
  auto& s = w.add_set("fluid");
  auto p = fill_positions(s, 3000, 1.0);
  auto& run = hilbert_run(w, c);
  migrate_rows(c, s, run.parts->partition(p.x, p.y, p.w, p.id));
  // Each particle's reach from its id and a factor the steps below change (a wider one forces a new choice):
  // one in 50 reaches twice as far and stays put, so that the rows that move (and must still be sent when the
  // wide reach crosses) have a reach well inside the kept radius.
  double grow = 1;
  const auto reach_of = [&grow](std::uint64_t id) { return grow * (id % 50 == 0 ? 1.2 : 0.6); };
  pipeline pl;
  pl.emplace<halo_migrate>("fluid", std::string(components::position_x::label), std::string(components::position_y::label));
  auto& build = pl.emplace<halo_build>(
      "fluid", std::string(components::position_x::label), std::string(components::position_y::label),
      std::vector<std::string>{std::string(particle_id::label)}, [&](step_context& ctx, std::vector<double>& out) {
        const auto ids = ctx.read<particle_id>("fluid");
        for (std::size_t i = 0; i < out.size(); ++i) out[i] = reach_of(ids[i]);
      });
  build.keep_with(0.25);
  pl.build();
  auto sched = make_scheduler(backend_kind::serial, 1);
  sched->prepare(pl);
  std::uint64_t reordered_kept = 0;
  for (int step = 0; step < 24; ++step) {
    CAPTURE(step);
    if (step == 12) grow = 1.3;
    const auto kept_before = run.halo_kept_steps;
    sched->run_step(w);
    const bool kept = run.halo_kept_steps > kept_before;
    // What a fresh choice gives: the crossing reach over every rank's owned rows, and the rows of the other
    // ranks whose box of that half-width meets this rank's part.
    const std::size_t owned = s.owned();
    auto x = s.get<components::position_x>(), y = s.get<components::position_y>();
    auto ids = s.ids();
    for (std::size_t i = 0; i < owned; ++i) REQUIRE(run.parts->owner_of(x[i], y[i]) == c.rank());
    std::vector<double> ox(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(owned)),
        oy(y.begin(), y.begin() + static_cast<std::ptrdiff_t>(owned)), reach(owned);
    for (std::size_t i = 0; i < owned; ++i) reach[i] = reach_of(ids[i]);
    const double R = c.max(crossing_reach(*run.parts, c.rank(), c.size(), ox, oy, reach));
    REQUIRE(R > 0);
    CHECK(run.halo_radius >= R);
    struct row {
      std::uint64_t id;
      double x, y;
    };
    std::string mine(owned * sizeof(row), '\0');
    for (std::size_t i = 0; i < owned; ++i) {
      const row r{ids[i], static_cast<double>(x[i]), static_cast<double>(y[i])};
      std::memcpy(mine.data() + i * sizeof(row), &r, sizeof r);
    }
    std::map<std::uint64_t, std::pair<double, double>> halo;
    for (std::size_t i = owned; i < s.size(); ++i)
      halo[ids[i]] = {static_cast<double>(x[i]), static_cast<double>(y[i])};
    CHECK(halo.size() == s.halo_rows());
    const auto all = c.all_gather_bytes(mine);
    std::size_t needed = 0;
    for (int r = 0; r < c.size(); ++r) {
      if (r == c.rank()) continue;
      const auto& bytes = all[static_cast<std::size_t>(r)];
      for (std::size_t k = 0; k < bytes.size() / sizeof(row); ++k) {
        row e;
        std::memcpy(&e, bytes.data() + k * sizeof(row), sizeof e);
        const auto meet = run.parts->ranks_meeting(e.x - R, e.y - R, e.x + R, e.y + R);
        const auto it = halo.find(e.id);
        if (std::find(meet.begin(), meet.end(), c.rank()) != meet.end()) {
          ++needed;
          CHECK(it != halo.end());
        }
        if (it != halo.end()) {  // (a kept row beyond the fresh halo holds its owner's values too)
          CHECK(bits(it->second.first) == bits(e.x));
          CHECK(bits(it->second.second) == bits(e.y));
        }
      }
    }
    CHECK(needed > 0);
    if (kept && step % 4 == 3) ++reordered_kept;
    // Between steps: the halo dropped, small moves; every fourth step a reordering of the owned rows (a cell
    // sort), every seventh a jump across the plane for a few rows (migration).
    s.drop_halo();
    auto mx = s.get<components::position_x>(), my = s.get<components::position_y>();
    // (Each moving row drifts 0.1 a step in a direction of its own, where that keeps it in this rank's part,
    // so that the displacements since the rows were chosen add up over the steps that keep them.)
    const auto mid = s.ids();
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (mid[i] % 50 == 0) continue;
      const double a = 2.4 * static_cast<double>(mid[i]);
      const double nx = static_cast<double>(mx[i]) + 0.1 * std::cos(a), ny = static_cast<double>(my[i]) + 0.1 * std::sin(a);
      if (run.parts->owner_of(nx, ny) != c.rank()) continue;
      mx[i] = static_cast<real>(nx);
      my[i] = static_cast<real>(ny);
    }
    if (step % 7 == 6)
      for (std::size_t i = 0; i < s.size(); i += 97) mx[i] = static_cast<real>(100.0 - static_cast<double>(mx[i]));
    if (step % 4 == 2) {
      std::vector<std::uint32_t> order(s.size());
      for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::uint32_t>(order.size() - 1 - i);
      s.reorder(order);
    }
  }
  // Both paths taken: kept halos (also right after a reordering) and new choices (after migrations and the
  // wider reach).
  CHECK(run.halo_kept_steps > 0);
  CHECK(run.halo_rebuilds > 2);
  CHECK(c.sum(reordered_kept) > 0);
}

int main(int argc, char** argv) {
  auto comm = make_communicator(argc, argv);
  g_comm = comm.get();
  doctest::Context ctx(argc, argv);
  if (comm->rank() != 0 && !std::getenv("SWSPH_TEST_ALL_RANKS")) ctx.setOption("out", "/dev/null");  // one report; every rank's failures count below
  const int rc = ctx.run();
  const bool failed = comm->any(rc != 0);
  if (ctx.shouldExit()) return rc;
  return failed ? 1 : 0;
}
