// Proves the work-array pool (engine/scratch.hpp): a slot keeps the capacity its last user left (a later
// taker of the slot reuses the memory, nothing is allocated anew), a taken slot is empty until given back,
// a scope's scratch_vector gives its vector back at the end of the scope (also by an exception), a second
// taker of a taken slot gets a vector of its own, and bytes() counts what the slots hold.
#include <doctest/doctest.h>

#include <cstdint>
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
