// Proves the command buffer's numbered creations (open-boundary inflow over MPI): a spawn with a given id issues
// that id (the ids skipped stay unused), a reservation raises the next id without creating anything, both in
// push order with plain spawns, an id the store has issued already is refused, and every column of a template
// is copied.
#include <doctest/doctest.h>

#include <stdexcept>

#include "components/particle.hpp"
#include "engine/world.hpp"

using namespace swsph;

namespace {
engine::particle_store& make_fluid(engine::world& w, std::size_t n) {
  auto& f = w.add_set("fluid");
  f.add<components::position_x>();
  f.append(n);
  auto x = f.get<components::position_x>();
  for (std::size_t i = 0; i < n; ++i) x[i] = static_cast<real>(i) + real(0.5);
  return f;
}
}  // namespace

TEST_CASE("spawn_with_id issues the given id, reserve_ids raises the next one, in push order") {
  engine::world w;
  auto& f = make_fluid(w, 4);  // ids 0..3, next 4
  auto& cmd = w.commands();
  const engine::particle_id_t two = 2;
  auto set_x = [](real v) {
    return [v](engine::particle_store& s, std::size_t r) { s.get<components::position_x>()[r] = v; };
  };
  cmd.spawn_with_id("fluid", set_x(10), nullptr, 7);  // ids 4..6 skipped
  cmd.spawn("fluid", set_x(11));                       // the next after 7: 8
  cmd.spawn_with_id("fluid", {}, &two, 9);             // a copy of id 2
  cmd.reserve_ids("fluid", 12);                        // nothing created; next id 12
  cmd.destroy("fluid", 1);
  const auto [created, deleted] = cmd.apply(w);
  CHECK(created == 3);
  CHECK(deleted == 1);
  CHECK(f.size() == 6);
  CHECK(f.next_id() == 12);
  auto x = f.get<components::position_x>();
  CHECK(x[f.index_of(7)] == real(10));
  CHECK(x[f.index_of(8)] == real(11));
  CHECK(x[f.index_of(9)] == x[f.index_of(2)]);
  for (engine::particle_id_t skipped : {1, 4, 5, 6, 10, 11}) CHECK_FALSE(f.contains(skipped));
  cmd.spawn("fluid", {});
  cmd.apply(w);
  CHECK(f.contains(12));
}

TEST_CASE("spawn_with_id refuses an id the store has issued already") {
  engine::world w;
  make_fluid(w, 4);
  w.commands().spawn_with_id("fluid", {}, nullptr, 3);
  CHECK_THROWS_AS(w.commands().apply(w), std::logic_error);
}
