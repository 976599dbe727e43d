// Proves the cell-sort triggers: the first call sorts; a structural change that created at most
// `new_fraction` of the rows does not re-sort (the new rows stay at the end), one that created more does, and
// new_fraction = 0 re-sorts after any change; erasures alone never force a sort; the displacement baseline
// follows the rows after an unsorted change (no stale index); identical under every backend.
#include <doctest/doctest.h>

#include <algorithm>
#include <random>

#include "components/particle.hpp"
#include "engine/pipeline.hpp"
#include "engine/scheduler.hpp"
#include "engine/world.hpp"
#include "systems/cell_sort/cell_sort.hpp"
#include "test_support.hpp"

using namespace swsph;
using namespace swsph::components;

namespace {
void add_particles(engine::particle_store& s, std::size_t n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto first = s.append(n);
  auto x = s.get<position_x>(), y = s.get<position_y>(), h = s.get<smoothing_length>();
  for (std::size_t i = first; i < s.size(); ++i) {
    x[i] = static_cast<real>(u(rng));
    y[i] = static_cast<real>(u(rng));
    h[i] = real(0.02);
  }
}

// Whether the ids in the rows [first, end) are exactly the newest ones (the rows were appended, not sorted in).
bool newest_at_end(const engine::particle_store& s, std::size_t count) {
  auto ids = s.ids();
  const auto next = s.next_id();
  for (std::size_t i = s.size() - count; i < s.size(); ++i)
    if (ids[i] < next - count) return false;
  return true;
}
}  // namespace

TEST_CASE("cell_sort re-sorts after a structural change only past new_fraction") {
  for (auto b : test::all_backends()) {
    CAPTURE(engine::backend_name(b));
    for (double fraction : {0.01, 0.0}) {
      CAPTURE(fraction);
      engine::world w;
      auto& f = w.add_set("fluid");
      f.add<position_x>();
      f.add<position_y>();
      f.add<smoothing_length>();
      std::mt19937 rng(7);
      add_particles(f, 1000, rng);
      engine::pipeline p;
      auto& sort = p.emplace<systems::cell_sort>(std::vector<std::string>{"fluid"}, real(2),
                                                 systems::cell_sort_policy{0, 0.5, fraction});
      p.build();
      for (auto& n : p.nodes()) n.sys->attach(w);
      auto s = engine::make_scheduler(b, test::test_threads());
      s->prepare(p);
      s->run_step(w);
      CHECK(sort.sorts()[0] == 1);
      // Between calls only the displacement baseline (x0, y0) is held, with 1/8 of room to grow into
      // (engine::assign_keeping_room): the sort's grid is freed.
      CHECK(sort.held_bytes() >= 2 * f.size() * sizeof(real));
      CHECK(sort.held_bytes() <= 2 * (f.size() + f.size() / 8) * sizeof(real));
      add_particles(f, 5, rng);  // 0.5 % new rows
      s->run_step(w);
      CHECK(sort.sorts()[0] == (fraction > 0 ? 1u : 2u));
      if (fraction > 0) CHECK(newest_at_end(f, 5));
      std::vector<std::uint8_t> keep(f.size(), 1);
      keep[3] = keep[500] = 0;  // erasures only
      f.erase(keep);
      s->run_step(w);
      CHECK(sort.sorts()[0] == (fraction > 0 ? 1u : 3u));
      add_particles(f, 20, rng);  // 2.5 % new rows since the last sort (with fraction 0.01)
      s->run_step(w);
      CHECK(sort.sorts()[0] == (fraction > 0 ? 2u : 4u));
      CHECK_FALSE(newest_at_end(f, 20));  // sorted in among the others
      // A particle moved by more than half a cell is caught against the baseline of the current rows.
      auto x = f.get<position_x>();
      x[10] += real(0.05);
      s->run_step(w);
      CHECK(sort.sorts()[0] == (fraction > 0 ? 3u : 5u));
    }
  }
}
