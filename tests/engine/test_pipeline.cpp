// Proves that pipeline edges are derived exactly from declared reads/writes, that barriers order structural
// systems, that cycles, duplicates and undeclared accesses are clear errors, and that the DOT dump labels
// each edge with its cause.
#include <doctest/doctest.h>

#include <set>
#include <tuple>

#include "components/particle.hpp"
#include "engine/scheduler.hpp"
#include "engine/step_context.hpp"

using namespace swsph;
using engine::phase;

namespace {
// A toy system: declares what it is told, does nothing (or touches an undeclared column).
struct toy final : engine::system {
  std::string n;
  engine::phase ph;
  std::vector<std::string> reads, writes, structural;
  bool misbehave = false;
  toy(std::string name, engine::phase p, std::vector<std::string> r, std::vector<std::string> w,
      std::vector<std::string> s = {})
      : n(std::move(name)), ph(p), reads(std::move(r)), writes(std::move(w)), structural(std::move(s)) {}
  std::string name() const override { return n; }
  engine::phase phase() const override { return ph; }
  void declare(engine::access& a) const override {
    for (auto& k : reads) a.read_resource(k);
    for (auto& k : writes) a.write_resource(k);
    for (auto& k : structural) a.structural(k);
  }
  void run(engine::step_context& ctx) override {
    if (misbehave) (void)ctx.write<components::position_x>("fluid");
  }
};

using edge_set = std::set<std::tuple<std::string, std::string, std::string>>;
edge_set edges_of(const engine::pipeline& p) {
  edge_set out;
  for (const auto& e : p.edges())
    for (const auto& r : e.reasons) out.emplace(p.nodes()[e.from].sys->name(), p.nodes()[e.to].sys->name(), r);
  return out;
}
}  // namespace

TEST_CASE("edges follow writer/reader rules exactly") {
  engine::pipeline p;
  // Added out of phase order on purpose: the pipeline orders by phase.
  p.emplace<toy>("d", phase::gradients, std::vector<std::string>{}, std::vector<std::string>{"x"});
  p.emplace<toy>("a", phase::prepare, std::vector<std::string>{}, std::vector<std::string>{"x"});
  p.emplace<toy>("b", phase::depth, std::vector<std::string>{"x"}, std::vector<std::string>{"y"});
  p.emplace<toy>("c", phase::depth, std::vector<std::string>{"x"}, std::vector<std::string>{});
  p.emplace<toy>("e", phase::output, std::vector<std::string>{"y"}, std::vector<std::string>{});
  p.emplace<toy>("f", phase::output, std::vector<std::string>{"z"}, std::vector<std::string>{});
  p.build();
  const edge_set expect{{"a", "b", "x"}, {"a", "c", "x"}, {"a", "d", "x"}, {"b", "d", "x"},
                        {"c", "d", "x"}, {"b", "e", "y"}};
  CHECK(edges_of(p) == expect);
  // f touches nothing shared: no edges, free to run anywhere.
  CHECK(p.predecessors()[p.index_of("f")].empty());
  std::vector<std::string> order;
  for (auto k : p.order()) order.push_back(p.nodes()[k].sys->name());
  CHECK(order == std::vector<std::string>{"a", "b", "c", "d", "e", "f"});
  const auto dot = p.dump_dot();
  CHECK(dot.find("label=\"x\"") != std::string::npos);
  CHECK(dot.find("label=\"y\"") != std::string::npos);
  CHECK(p.describe().find("d [gradients, other] after a, b, c") != std::string::npos);
}

TEST_CASE("structural systems are barriers") {
  engine::pipeline p;
  p.emplace<toy>("before1", phase::prepare, std::vector<std::string>{}, std::vector<std::string>{"x"});
  p.emplace<toy>("before2", phase::prepare, std::vector<std::string>{}, std::vector<std::string>{"q"});
  p.emplace<toy>("sort", phase::sort, std::vector<std::string>{}, std::vector<std::string>{},
                 std::vector<std::string>{"fluid"});
  p.emplace<toy>("split", phase::topology, std::vector<std::string>{}, std::vector<std::string>{},
                 std::vector<std::string>{"fluid"});
  p.emplace<toy>("after1", phase::neighbours, std::vector<std::string>{"x"}, std::vector<std::string>{});
  p.emplace<toy>("after2", phase::output, std::vector<std::string>{"x"}, std::vector<std::string>{});
  p.build();
  // Order: before1, before2 | split | sort | after1, after2 — consecutive barriers chain, resource edges
  // do not cross a barrier (they are implied by it).
  const edge_set expect{{"before1", "split", "barrier:fluid"}, {"before2", "split", "barrier:fluid"},
                        {"split", "sort", "barrier:fluid"},    {"sort", "after1", "barrier:fluid"},
                        {"sort", "after2", "barrier:fluid"}};
  CHECK(edges_of(p) == expect);
}

TEST_CASE("cycles, duplicates and unknown names are clear errors") {
  engine::pipeline p;
  p.emplace<toy>("a", phase::prepare, std::vector<std::string>{}, std::vector<std::string>{"x"});
  p.emplace<toy>("b", phase::depth, std::vector<std::string>{"x"}, std::vector<std::string>{});
  CHECK_THROWS_AS(p.emplace<toy>("a", phase::output, std::vector<std::string>{}, std::vector<std::string>{}),
                  engine::pipeline_error);
  p.after("a", "b");  // contradicts b reading what a writes
  try {
    p.build();
    FAIL("expected a cycle error");
  } catch (const engine::pipeline_error& e) {
    const std::string m = e.what();
    CHECK(m.find("cycle") != std::string::npos);
    CHECK(m.find("a") != std::string::npos);
    CHECK(m.find("b") != std::string::npos);
  }
  engine::pipeline q;
  q.emplace<toy>("a", phase::prepare, std::vector<std::string>{}, std::vector<std::string>{});
  q.after("a", "ghost");
  CHECK_THROWS_WITH_AS(q.build(), doctest::Contains("ghost"), engine::pipeline_error);
}

TEST_CASE("an undeclared access is reported with system and key") {
  for (auto b : {engine::backend_kind::serial, engine::backend_kind::openmp, engine::backend_kind::tbb}) {
    engine::world w;
    w.add_set("fluid").add<components::position_x>();
    engine::pipeline p;
    auto& t = p.emplace<toy>("rogue", phase::fluxes, std::vector<std::string>{}, std::vector<std::string>{});
    t.misbehave = true;
    auto s = engine::make_scheduler(b, 2);
    s->prepare(p);
    CHECK_THROWS_WITH_AS(s->run_step(w), doctest::Contains("system 'rogue' wrote 'fluid/position_x'"),
                         engine::access_error);
  }
}

TEST_CASE("removing a system rebuilds the edges without it") {
  engine::pipeline p;
  p.emplace<toy>("a", phase::prepare, std::vector<std::string>{}, std::vector<std::string>{"x"});
  p.emplace<toy>("b", phase::fluxes, std::vector<std::string>{"x"}, std::vector<std::string>{"x"});
  p.emplace<toy>("c", phase::output, std::vector<std::string>{"x"}, std::vector<std::string>{});
  p.remove("b");
  p.build();
  CHECK(edges_of(p) == edge_set{{"a", "c", "x"}});
  CHECK_THROWS_AS(p.remove("b"), engine::pipeline_error);
}
