// Proves the work-array pool (engine/scratch.hpp): a slot keeps the capacity its last user left (a later
// taker of the slot reuses the memory, nothing is allocated anew), a taken slot is empty until given back,
// a scope's scratch_vector gives its vector back at the end of the scope (also by an exception), a second
// taker of a taken slot gets a vector of its own, and bytes() counts what the slots hold; assign_keeping_room
// keeps a per-step copy's storage while a set grows by a few rows a step.
#include <doctest/doctest.h>

#include <cstdint>
#include <span>
#include <stdexcept>
#include <vector>

#include "engine/scratch.hpp"

using namespace swsph;

TEST_CASE("a slot keeps its capacity for the next taker") {
  engine::scratch pool;
  CHECK(pool.bytes() == 0);
  auto a = pool.take<real>(0);
  CHECK(a.empty());
  a.resize(1000);
  const real* storage = a.data();
  pool.give<real>(0, std::move(a));
  CHECK(pool.bytes() == 1000 * sizeof(real));
  auto b = pool.take<real>(0);
  CHECK(b.data() == storage);  // the same memory
  CHECK(b.capacity() >= 1000);
  CHECK(pool.bytes() == 0);  // taken: counted with its taker
  CHECK(pool.take<real>(0).empty());  // a second taker gets a vector of its own
  pool.give<real>(0, std::move(b));
  // Types have their own slots.
  auto k = pool.take<std::uint32_t>(0);
  CHECK(k.empty());
  k.resize(10);
  pool.give<std::uint32_t>(0, std::move(k));
  CHECK(pool.bytes() == 1000 * sizeof(real) + 10 * sizeof(std::uint32_t));
}

TEST_CASE("scratch_vector gives its vector back at the end of its scope") {
  engine::scratch pool;
  const real* storage = nullptr;
  {
    engine::scratch_vector<real> w(&pool, 2);
    w.v.assign(500, real(1));
    storage = w.v.data();
    CHECK(pool.bytes() == 0);
  }
  CHECK(pool.bytes() == 500 * sizeof(real));
  try {
    engine::scratch_vector<real> w(&pool, 2);
    CHECK(w.v.data() == storage);
    w.v.resize(800);
    throw std::runtime_error("a system failing mid-run");
  } catch (const std::runtime_error&) {
  }
  CHECK(pool.bytes() >= 800 * sizeof(real));  // given back during the unwinding
  // Without a pool the vector is the scope's own.
  {
    engine::scratch_vector<real> own(nullptr, 0);
    own.v.resize(3);
    CHECK(own.v.size() == 3);
  }
  CHECK(pool.take<real>(0).empty());
}

TEST_CASE("assign_keeping_room copies the values, keeps the storage where they fit and grows it by 1/8 more") {
  std::vector<real> v;
  std::vector<real> values(800);
  for (std::size_t k = 0; k < values.size(); ++k) values[k] = real(0.5) * static_cast<real>(k);
  engine::assign_keeping_room(v, values);
  CHECK(v == values);
  CHECK(v.capacity() >= 900);  // 800 + 800/8
  const real* storage = v.data();
  // A set grown by a few rows a step (splitting) fits in the room left: the same storage, no fresh pages.
  for (std::size_t n = 801; n <= 900; n += 7) {
    values.resize(n, real(-1));
    engine::assign_keeping_room(v, std::span<const real>(values));
    CHECK(v.data() == storage);
    CHECK(v == values);
  }
  // Fewer values: the storage stays (a set that lost rows).
  values.resize(10);
  engine::assign_keeping_room(v, values);
  CHECK(v.data() == storage);
  CHECK(v == values);
  // n copies of a value (a cell grid's starts as its bounding box grows): the same rule.
  std::vector<std::uint32_t> starts;
  engine::assign_keeping_room(starts, 1000, std::uint32_t(0));
  CHECK(starts.size() == 1000);
  CHECK(starts.capacity() >= 1125);
  const std::uint32_t* cells = starts.data();
  engine::assign_keeping_room(starts, 1100, std::uint32_t(7));
  CHECK(starts.data() == cells);
  CHECK(starts == std::vector<std::uint32_t>(1100, 7));
  // Into doubles from a span of reals (the halo build's coordinates are doubles, the columns real).
  std::vector<double> d;
  engine::assign_keeping_room(d, std::span<const real>(values));
  REQUIRE(d.size() == values.size());
  for (std::size_t k = 0; k < d.size(); ++k) CHECK(d[k] == static_cast<double>(values[k]));
}
