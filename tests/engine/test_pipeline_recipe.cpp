// Proves that a pipeline recipe keeps its order through edits (add, insert_after, remove, parameter change),
// names the recipe when asked for a missing system, and builds a pipeline whose systems are made by their
// registered factories with the entry's parameters; the recipe order breaks ties inside a phase, so inserting
// a reader after a writer of the same phase gives the writer -> reader edge, and before it the reverse.
#include <doctest/doctest.h>

#include <string>

#include "engine/error.hpp"
#include "engine/pipeline_recipe.hpp"

using namespace swsph;

namespace {
/// Writes or reads resource "x" in phase integrate; its name and the key come from the parameters.
struct toy final : engine::system {
  std::string n;
  bool writes;
  toy(std::string name, bool w) : n(std::move(name)), writes(w) {}
  std::string name() const override { return n; }
  engine::phase phase() const override { return engine::phase::integrate; }
  std::string detail() const override { return writes ? "writes x" : "reads x"; }
  void declare(engine::access& a) const override {
    if (writes)
      a.write_resource("x");
    else
      a.read_resource("x");
  }
  void run(engine::step_context&) override {}
};

engine::system_registry toys() {
  engine::system_registry r;
  for (const char* name : {"writer", "reader", "other"})
    r.add({name, "toy", "test", [name](const engine::parameters& p) {
             return std::make_unique<toy>(p.text("rename", name), p.flag("writes", std::string(name) == "writer"));
           }});
  return r;
}

std::string edge_between(const engine::pipeline& p) {
  REQUIRE(p.edges().size() == 1);
  const auto& e = p.edges().front();
  return p.nodes()[e.from].sys->name() + "->" + p.nodes()[e.to].sys->name();
}
}  // namespace

TEST_CASE("recipe edits keep the order and name what is missing") {
  engine::pipeline_recipe r;
  r.add({"writer", {}});
  r.add({"other", {}});
  r.insert_after("writer", {"reader", {}});
  CHECK(r.names() == std::vector<std::string>{"writer", "reader", "other"});
  CHECK(r.contains("other"));
  r.remove("other");
  CHECK_FALSE(r.contains("other"));
  CHECK(r.names() == std::vector<std::string>{"writer", "reader"});
  r.at("reader").params.set("rename", "renamed");
  CHECK(r.entries()[1].params.text("rename", "") == "renamed");
  try {
    r.remove("stabiliser");
    FAIL("no error");
  } catch (const engine::pipeline_error& e) {
    CHECK(std::string(e.what()) == "pipeline recipe: no system 'stabiliser' (recipe: writer, reader)");
  }
  CHECK_THROWS_AS(r.insert_after("nothing", {"other", {}}), engine::pipeline_error);
}

TEST_CASE("a recipe builds its systems with their parameters; its order breaks ties inside a phase") {
  const auto reg = toys();
  engine::pipeline_recipe after;
  after.add({"writer", {}});
  after.add({"reader", {}});
  const auto p1 = after.build(reg);
  CHECK(p1.built());
  CHECK(edge_between(p1) == "writer->reader");
  engine::pipeline_recipe before;
  before.add({"reader", {}});
  before.add({"writer", {}});
  CHECK(edge_between(before.build(reg)) == "reader->writer");
  // Parameters reach the factory: the "other" entry renamed and made a writer.
  engine::pipeline_recipe r = after;
  engine::parameters p;
  p.set("rename", "second_writer");
  p.set("writes", true);
  r.add({"other", p});
  const auto p3 = r.build(reg);
  REQUIRE(p3.contains("second_writer"));
  CHECK(p3.dump_dot().find("second_writer\\n[integrate]\\nwrites x") != std::string::npos);
  CHECK(p3.describe().find("second_writer (writes x) [integrate, other] after writer, reader") != std::string::npos);
  engine::pipeline_recipe bad;
  bad.add({"unregistered", {}});
  CHECK_THROWS_AS(bad.build(reg), engine::input_error);
}
