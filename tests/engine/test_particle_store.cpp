// Proves that append, clone-row, erase and reorder keep every column (typed and a runtime plug-in column)
// consistent with the stable particle ids and their reverse map, and that a reorder through a work buffer in
// parallel gives the same columns as the in-place one under every backend.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstring>
#include <numeric>
#include <random>
#include <type_traits>

#include "components/particle.hpp"
#include "engine/particle_store.hpp"
#include "test_support.hpp"

using namespace swsph;
using engine::particle_store;

namespace {
// Fill columns with functions of the id so consistency can be checked after any structural change.
void fill(particle_store& s) {
  auto id = s.ids();
  auto x = s.get<components::position_x>();
  auto c = s.column_data<float>("plugin_concentration");
  for (std::size_t i = 0; i < s.size(); ++i) {
    x[i] = static_cast<real>(id[i]) * 2 + 1;
    c[i] = static_cast<float>(id[i]) * 0.5f;
  }
}
void check_consistent(const particle_store& s) {
  auto id = s.ids();
  auto x = s.get<components::position_x>();
  auto c = const_cast<particle_store&>(s).column_data<float>("plugin_concentration");
  REQUIRE(x.size() == s.size());
  REQUIRE(c.size() == s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    CHECK(x[i] == static_cast<real>(id[i]) * 2 + 1);
    CHECK(c[i] == static_cast<float>(id[i]) * 0.5f);
    CHECK(s.index_of(id[i]) == i);
  }
}
}  // namespace

TEST_CASE("append gives fresh ids, columns added later are sized") {
  particle_store s("fluid");
  s.add<components::position_x>();
  CHECK(s.append(5) == 0);
  CHECK(s.append(3) == 5);
  CHECK(s.size() == 8);
  s.add_column<float>("plugin_concentration");  // a plug-in column registered after particles exist
  CHECK(s.column_data<float>("plugin_concentration").size() == 8);
  for (std::size_t i = 0; i < 8; ++i) CHECK(s.ids()[i] == i);
  fill(s);
  check_consistent(s);
}

TEST_CASE("reorder applies one permutation to every column") {
  particle_store s("fluid");
  s.add<components::position_x>();
  s.add_column<float>("plugin_concentration");
  s.append(200);
  fill(s);
  std::vector<std::uint32_t> perm(200);
  std::iota(perm.begin(), perm.end(), 0u);
  std::mt19937 rng(7);
  std::shuffle(perm.begin(), perm.end(), rng);
  const auto e0 = s.epoch();
  s.reorder(perm);
  CHECK(s.epoch() > e0);
  for (std::size_t k = 0; k < 200; ++k) CHECK(s.ids()[k] == perm[k]);
  check_consistent(s);
  std::vector<std::uint32_t> bad(200, 0);
  CHECK_THROWS_AS(s.reorder(bad), engine::lookup_error);
  CHECK_THROWS_AS(s.reorder(std::vector<std::uint32_t>(3, 0)), engine::lookup_error);
}

TEST_CASE("reorder through a work buffer, in parallel, gives what the in-place reorder gives") {
  // Columns of 4-, 8- and 32-byte elements (the last larger than a real: permuted in place), under every
  // backend, with a buffer that starts empty and one longer than the store, serial and in parallel chunks.
  struct quad {
    double a, b, c, d;
  };
  for (auto bk : test::all_backends()) {
    CAPTURE(engine::backend_name(bk));
    auto par = engine::make_parallel(bk, test::test_threads());
    // 10007 rows run on the calling thread, 40009 with the columns shared out between the threads (from
    // 16384 rows on more than one thread), 140001 in parallel chunks of each column (from 2 × 65536 rows).
    for (auto [rows, have] : {std::pair<std::size_t, std::size_t>{10007, 0}, {10007, 20000}, {40009, 0},
                              {40009, 50000}, {140001, 0}}) {
      CAPTURE(rows);
      particle_store a("fluid"), b("fluid");
      for (auto* s : {&a, &b}) {
        s->add<components::position_x>();
        s->add_column<float>("plugin_concentration");
        s->add_column<quad>("plugin_matrix");
        s->append(rows);
        fill(*s);
        auto m = s->column_data<quad>("plugin_matrix");
        for (std::size_t i = 0; i < s->size(); ++i) m[i] = quad{double(i), -double(i), 0.5 * double(i), 1.0};
      }
      std::vector<std::uint32_t> perm(rows);
      std::iota(perm.begin(), perm.end(), 0u);
      std::mt19937 rng(11);
      std::shuffle(perm.begin(), perm.end(), rng);
      std::vector<real> buffer(have);
      a.reorder(perm);
      b.reorder(perm, buffer, *par);
      auto same = [](auto u, auto w) {
        return u.size() == w.size() && std::memcmp(u.data(), w.data(), u.size_bytes()) == 0;
      };
      CHECK(same(b.get<components::position_x>(), a.get<components::position_x>()));
      CHECK(same(b.column_data<float>("plugin_concentration"), a.column_data<float>("plugin_concentration")));
      CHECK(same(b.column_data<quad>("plugin_matrix"), a.column_data<quad>("plugin_matrix")));
      CHECK(std::equal(a.ids().begin(), a.ids().end(), b.ids().begin(), b.ids().end()));
      check_consistent(b);
      std::vector<std::uint32_t> bad(rows, 0);
      CHECK_THROWS_AS(b.reorder(bad, buffer, *par), engine::lookup_error);
    }
  }
}

TEST_CASE("clone_row copies every column under a new id") {
  particle_store s("fluid");
  s.add<components::position_x>();
  s.add_column<float>("plugin_concentration");
  s.append(4);
  fill(s);
  const auto row = s.clone_row(2);
  CHECK(row == 4);
  CHECK(s.ids()[row] == 4);
  CHECK(s.get<components::position_x>()[row] == s.get<components::position_x>()[2]);
  CHECK(s.column_data<float>("plugin_concentration")[row] == s.column_data<float>("plugin_concentration")[2]);
  CHECK(s.index_of(4) == 4);
  CHECK_THROWS_AS(s.clone_row(99), engine::lookup_error);
}

TEST_CASE("erase compacts without swapping and forgets erased ids") {
  particle_store s("fluid");
  s.add<components::position_x>();
  s.add_column<float>("plugin_concentration");
  s.append(10);
  fill(s);
  std::vector<std::uint8_t> keep(10, 1);
  keep[0] = keep[3] = keep[9] = 0;
  s.erase(keep);
  REQUIRE(s.size() == 7);
  const std::vector<engine::particle_id_t> expect{1, 2, 4, 5, 6, 7, 8};
  for (std::size_t i = 0; i < 7; ++i) CHECK(s.ids()[i] == expect[i]);  // order kept
  check_consistent(s);
  CHECK_FALSE(s.contains(3));
  CHECK_THROWS_AS((void)s.index_of(3), engine::lookup_error);
  // New ids never reuse erased ones.
  CHECK(s.ids()[s.append(1)] == 10);
}

TEST_CASE("typed access is checked") {
  particle_store s("bed");
  s.add<components::position_x>();
  // The column is `real`: asking for the other floating type throws (float in a double build, double in a float one).
  using other = std::conditional_t<std::is_same_v<real, double>, float, double>;
  CHECK_THROWS_AS(s.column_data<other>("position_x"), engine::lookup_error);
  CHECK_NOTHROW((void)s.column_data<real>("position_x"));
  CHECK_THROWS_AS(s.column_data<real>("nope"), engine::lookup_error);
  CHECK_THROWS_AS(s.add_column<int>("position_x"), engine::lookup_error);
  CHECK(s.has("particle_id"));
  CHECK(s.column_names().size() == 2);
}

TEST_CASE("merge_rows applies each column's merge rule") {
  engine::particle_store s("fluid");
  s.append(3);
  auto c = s.add_column<real>("concentration", engine::merge_rule::mass_weighted);
  auto n = s.add_column<real>("tracer_count", engine::merge_rule::sum);
  auto k = s.add_column<real>("label");
  c[0] = 1;
  c[2] = 4;
  n[0] = 2;
  n[2] = 5;
  k[0] = 7;
  k[2] = 9;
  s.merge_rows(0, 2, 1.0, 3.0);  // masses 1 and 3
  CHECK(c[0] == doctest::Approx((1 * 1 + 3 * 4) / 4.0));
  CHECK(n[0] == doctest::Approx(7));
  CHECK(k[0] == 7);  // keep: the survivor's value
  CHECK(s.rule_of("concentration") == engine::merge_rule::mass_weighted);
  CHECK(s.rule_of("label") == engine::merge_rule::keep);
  CHECK_THROWS_AS(s.merge_rows(1, 1, 1, 1), engine::lookup_error);
  CHECK_THROWS_AS(s.rule_of("nope"), engine::lookup_error);
}
