// Proves that the profiler's per-system counts are exact and that the per-system totals add up to the
// measured step time within 5 %, under every scheduler; and that counters and the Chrome trace are recorded.
#include <doctest/doctest.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "engine/profiler.hpp"
#include "engine/scheduler.hpp"
#include "engine/step_context.hpp"
#include "test_support.hpp"

using namespace swsph;

namespace {
// Busy-waits a fixed time (so timings are not dominated by the scheduler's own overhead) and reports a counter.
struct spin final : engine::system {
  std::string n;
  double ms;
  engine::timing_group g;
  spin(std::string name, double m, engine::timing_group grp) : n(std::move(name)), ms(m), g(grp) {}
  std::string name() const override { return n; }
  engine::phase phase() const override { return engine::phase::fluxes; }
  engine::timing_group group() const override { return g; }
  void declare(engine::access& a) const override { a.write_resource("chain"); }  // a chain: runs one by one
  void run(engine::step_context& ctx) override {
    const auto t0 = std::chrono::steady_clock::now();
    while (std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() < ms) {
    }
    ctx.report("iterations", 3);
  }
};
}  // namespace

TEST_CASE("profiler totals add up to the step time") {
  for (auto b : test::all_backends()) {
    CAPTURE(engine::backend_name(b));
    engine::world w;
    engine::pipeline p;
    p.emplace<spin>("search", 1.0, engine::timing_group::search);
    p.emplace<spin>("depth", 2.0, engine::timing_group::depth);
    p.emplace<spin>("accel", 1.5, engine::timing_group::acceleration);
    p.emplace<spin>("misc", 0.5, engine::timing_group::other);
    auto s = engine::make_scheduler(b, test::test_threads());
    s->prepare(p);
    engine::profiler prof;
    prof.enable_trace(true);
    s->add_observer(&prof);
    const int steps = 25;
    for (int k = 0; k < steps; ++k) s->run_step(w);
    CHECK(prof.steps() == steps);
    double sum = 0;
    for (const auto& t : prof.systems()) {
      CHECK(t.calls == steps);
      CHECK(t.min_s <= t.total_s / steps);
      CHECK(t.max_s >= t.total_s / steps);
      sum += t.total_s;
    }
    CHECK(sum <= prof.step_total_s() * 1.0000001);
    CHECK(sum >= 0.95 * prof.step_total_s());
    CHECK(prof.group_total_s(engine::timing_group::depth) >= 2.0e-3 * steps);
    CHECK(prof.counters().at("iterations").total == doctest::Approx(3.0 * 4 * steps));
    const auto table = prof.table();
    CHECK(table.find("R(t)") != std::string::npos);
    CHECK(table.find("C(t)") != std::string::npos);
    CHECK(table.find("A(t)") != std::string::npos);
    const std::string path = "test_profiler_trace_" + std::string(engine::backend_name(b)) + ".json";
    prof.write_chrome_trace(path);
    std::ifstream f(path);
    std::stringstream ss;
    ss << f.rdbuf();
    CHECK(ss.str().find("\"name\":\"depth\"") != std::string::npos);
    std::remove(path.c_str());
  }
}
