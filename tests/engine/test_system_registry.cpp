// Proves that factory parameters are typed (each getter names the key, and the case file and key prefix when
// the parameters carry a source), and that plug-in entries are checked: a plug-in may only list registered
// systems, is found by name (an unknown name lists the available ones), and its check() rejects keys it does
// not declare and values of the wrong kind with messages naming the file and the key.
#include <doctest/doctest.h>

#include <string>

#include "engine/error.hpp"
#include "engine/system_registry.hpp"
#include "test_support.hpp"

using namespace swsph;
using engine::parameter_kind;

namespace {
/// The message of the input_error `f` throws ("" if it throws none).
template <class F>
std::string error_of(F&& f) {
  return test::message_of<engine::input_error>(std::forward<F>(f));
}

struct nothing final : engine::system {
  std::string n;
  explicit nothing(std::string name) : n(std::move(name)) {}
  std::string name() const override { return n; }
  engine::phase phase() const override { return engine::phase::output; }
  void declare(engine::access&) const override {}
  void run(engine::step_context&) override {}
};

engine::system_registry::entry system_named(const std::string& name) {
  return {name, "does nothing", "test", [name](const engine::parameters&) { return std::make_unique<nothing>(name); }};
}
}  // namespace

TEST_CASE("parameters: typed getters, fallbacks and messages naming the key") {
  engine::parameters p;
  p.set("k", 2.5);
  p.set("n", std::int64_t(3));
  p.set("on", true);
  p.set("name", "riemann");  // a literal is a string, not a bool
  p.set("centre", std::vector<double>{1.0, 2.0});
  CHECK(p.number("k", 0) == 2.5);
  CHECK(p.number("n", 0) == 3);  // integers are numbers
  CHECK(p.integer("n", 0) == 3);
  CHECK(p.flag("on", false));
  CHECK(p.flag("n", false));  // non-zero integer flags (the simulation's own parameters)
  CHECK(p.text("name", "") == "riemann");
  CHECK(p.numbers("centre", {}) == std::vector<double>{1.0, 2.0});
  CHECK(p.number("absent", 7) == 7);
  CHECK(p.numbers("absent", {4.0}) == std::vector<double>{4.0});
  CHECK(error_of([&] { (void)p.number("name", 0); }) == "parameter 'name': expected a number, got a string");
  CHECK(error_of([&] { (void)p.integer("k", 0); }) == "parameter 'k': expected an integer, got a number");
  CHECK(error_of([&] { (void)p.text("centre", ""); }) ==
        "parameter 'centre': expected a string, got an array of numbers");
  p.set_source("cases/x/case.toml", "plugin.demo.");
  CHECK(error_of([&] { (void)p.flag("k", false); }) ==
        "cases/x/case.toml: key 'plugin.demo.k': expected true or false, got a number");
  CHECK(error_of([&] { p.fail("k", "a number > 3"); }) == "cases/x/case.toml: key 'plugin.demo.k': expected a number > 3");
  CHECK(p.keys() == std::vector<std::string>{"centre", "k", "n", "name", "on"});
}

TEST_CASE("plug-in entries: registered systems only, lookup by name, case tables checked") {
  engine::system_registry r;
  r.add(system_named("demo_system"));
  CHECK_THROWS_AS(r.add_plugin({"broken", "lists a system nobody registered", {"missing_system"}, {}}),
                  engine::pipeline_error);
  CHECK_FALSE(r.has_plugin("broken"));
  r.add_plugin({"demo", "a demo", {"demo_system"},
                {{"rate", parameter_kind::number, "1/s"},
                 {"count", parameter_kind::integer, ""},
                 {"label", parameter_kind::text, ""},
                 {"on", parameter_kind::boolean, ""},
                 {"centre", parameter_kind::numbers, "m"}}});
  CHECK_THROWS_AS(r.add_plugin({"demo", "again", {}, {}}), engine::pipeline_error);
  REQUIRE(r.has_plugin("demo"));
  CHECK(r.find_plugin("demo").systems == std::vector<std::string>{"demo_system"});
  r.add_plugin({"other", "no keys", {}, {}});
  CHECK(r.plugins().size() == 2);
  CHECK(error_of([&] { (void)r.find_plugin("dmeo"); }) == "unknown plug-in 'dmeo' (available: demo, other)");

  const auto& demo = r.find_plugin("demo");
  engine::parameters ok;
  ok.set_source("c.toml", "plugin.demo.");
  ok.set("rate", std::int64_t(2));  // an integer is a number
  ok.set("count", std::int64_t(4));
  ok.set("label", "x");
  ok.set("on", false);
  ok.set("centre", std::vector<double>{0.5, 0.5});
  CHECK_NOTHROW(demo.check(ok));
  engine::parameters unknown = ok;
  unknown.set("rat", 1.0);
  CHECK(error_of([&] { demo.check(unknown); }) ==
        "c.toml: unknown key 'plugin.demo.rat' (plug-in 'demo' accepts rate, count, label, on, centre)");
  engine::parameters wrong = ok;
  wrong.set("count", 4.0);
  CHECK(error_of([&] { demo.check(wrong); }) == "c.toml: key 'plugin.demo.count': expected an integer, got a number");
  wrong = ok;
  wrong.set("centre", 0.5);
  CHECK(error_of([&] { demo.check(wrong); }) ==
        "c.toml: key 'plugin.demo.centre': expected an array of numbers, got a number");
  engine::parameters any;
  any.set_source("c.toml", "plugin.other.");
  any.set("x", 1.0);
  CHECK(error_of([&] { r.find_plugin("other").check(any); }) ==
        "c.toml: unknown key 'plugin.other.x' (plug-in 'other' accepts no keys)");
}
