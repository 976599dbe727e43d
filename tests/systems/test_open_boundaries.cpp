// Proves the open-boundary systems (scheme.md §16): the boundary conditions keep the outgoing Riemann
// invariant (inflow by velocity or discharge, subcritical outflow) and switch correctly when supercritical;
// tables interpolate linearly; and on the channel case, under every backend, the fluid mass equals initial +
// inflow − outflow to round-off at every step, particles enter and leave, the buffer keeps two layers, a
// restart from a checkpoint continues the tally bit-identically, and backends agree.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "components/neighbours.hpp"
#include "components/particle.hpp"
#include "components/shallow_water.hpp"
#include "systems/boundaries/open_boundary_state.hpp"
#include "systems/solver/simulation.hpp"
#include "test_support.hpp"

using namespace swsph;
using systems::open_boundary_config;

namespace {
const double g = 9.81;
const double none = std::numeric_limits<double>::quiet_NaN();  // "not given"

open_boundary_config boundary(const std::string& kind, double d, double u, double q) {
  open_boundary_config b;
  b.kind = kind;
  b.x1 = 0;
  b.y1 = 1;
  b.nx = 1;
  b.spacing = 0.1;
  b.times = {0.0};
  b.depth = {d};
  b.velocity = {u};
  b.discharge = {q};
  return b;
}
double outgoing(double un, double d) { return un - 2 * std::sqrt(g * d); }
}  // namespace

TEST_CASE("inflow by velocity keeps the outgoing invariant u_n - 2 sqrt(g d)") {
  const auto b = boundary("inflow", none, 0.8, none);
  systems::interior_state in{true, 0.5, 0.6, 0.05, 0.6, 0.05};
  const auto s = systems::boundary_condition(b, 0, in, 0.0, g);
  CHECK(s.un == doctest::Approx(0.8));
  CHECK(s.ut == 0);
  CHECK(outgoing(s.un, s.d) == doctest::Approx(outgoing(in.un, in.d)).epsilon(1e-12));
  // A faster inflow than the interior raises the depth (the code's reversed sign would lower it).
  CHECK(s.d > in.d);
}

TEST_CASE("inflow by discharge solves q/d - 2 sqrt(g d) = the interior invariant") {
  const auto b = boundary("inflow", none, none, 0.3);
  systems::interior_state in{true, 0.5, 0.55, 0, 0.55, 0};
  const auto s = systems::boundary_condition(b, 0, in, 0.0, g);
  CHECK(s.un * s.d == doctest::Approx(0.3).epsilon(1e-10));
  CHECK(outgoing(s.un, s.d) == doctest::Approx(outgoing(in.un, in.d)).epsilon(1e-10));
}

TEST_CASE("supercritical inflow imposes the depth, dry interior falls back to the table") {
  const auto b = boundary("inflow", 0.1, 3.0, none);  // 3 m/s > sqrt(g 0.1) = 0.99 m/s
  systems::interior_state in{true, 0.5, 0.2, 0, 0.2, 0};
  CHECK(systems::boundary_condition(b, 0, in, 0.0, g).d == doctest::Approx(0.1));
  const auto sub = boundary("inflow", 0.4, 0.5, none);
  CHECK(systems::boundary_condition(sub, 0, systems::interior_state{}, 0.0, g).d == doctest::Approx(0.4));
}

TEST_CASE("outflow: subcritical imposes the depth with the invariant, supercritical copies the interior") {
  const auto b = boundary("outflow", 0.3, none, none);
  systems::interior_state in{true, 0.35, -0.5, 0.1, -0.52, 0.1};  // normal inward: outflow has u_n < 0
  const auto s = systems::boundary_condition(b, 0, in, 0.0, g);
  CHECK(s.d == doctest::Approx(0.3));
  CHECK(outgoing(s.un, s.d) == doctest::Approx(outgoing(in.un, in.d)).epsilon(1e-12));
  CHECK(outgoing(s.hun, s.d) == doctest::Approx(outgoing(in.hun, in.d)).epsilon(1e-12));
  CHECK(s.ut == doctest::Approx(0.1));
  systems::interior_state fast{true, 0.05, -2.0, 0.0, -2.0, 0.0};  // |u| > sqrt(g d) = 0.7
  const auto c = systems::boundary_condition(b, 0, fast, 0.0, g);
  CHECK(c.d == doctest::Approx(0.05));
  CHECK(c.un == doctest::Approx(-2.0));
}

TEST_CASE("boundary tables interpolate linearly and clamp") {
  auto b = boundary("outflow", 0, none, none);
  b.times = {0.0, 10.0, 20.0};
  b.depth = {1.0, 2.0, 0.5};
  CHECK(b.at(b.depth, -1) == 1.0);
  CHECK(b.at(b.depth, 5) == doctest::Approx(1.5));
  CHECK(b.at(b.depth, 15) == doctest::Approx(1.25));
  CHECK(b.at(b.depth, 30) == 0.5);
}

TEST_CASE("channel: mass = initial + inflow - outflow at every step, under every backend") {
  engine::system_registry reg;
  systems::register_solver_systems(reg);
  const std::string path = std::string(SWSPH_SOURCE_DIR) + "/cases/channel_uniform/case.toml";
  const auto cfg = systems::load_case(path, {"time.end=0.6"});
  std::vector<double> final_mass;
  for (auto backend : test::all_backends()) {
    CAPTURE(engine::backend_name(backend));
    systems::simulation sim(cfg, backend, test::test_threads(), reg);
    sim.initialise();
    const double m0 = sim.total_mass();
    const std::size_t n0 = sim.fluid_count(), nb0 = sim.world().set("open_boundary").size();
    CHECK(nb0 == 40);  // two boundaries of 10 lateral slots, two layers each
    double worst = 0;
    while (sim.world().clock().time < 0.6 - 1e-12) {
      sim.step(0.6);
      const auto [in, out] = sim.open_boundary_mass();
      worst = std::max(worst, std::abs(sim.total_mass() - (m0 + in - out)) / m0);
    }
    CHECK(worst < 1e-13);
    const auto [in, out] = sim.open_boundary_mass();
    // 0.6 s at 0.48 m/s moves 0.29 m, about 14 of the 250 columns, in and out: 5.8 % of the mass.
    CHECK(in > 0.05 * m0);
    CHECK(out > 0.05 * m0);
    const auto& c = sim.profiler().counters();
    const double entered = c.at("open_boundary_entered").total, left = c.at("open_boundary_left").total;
    CHECK(entered >= 100);
    CHECK(static_cast<double>(sim.fluid_count()) == static_cast<double>(n0) + entered - left);
    // The buffer keeps its two layers: no growth, no loss.
    const auto nb = sim.world().set("open_boundary").size();
    CHECK(nb >= nb0 - 2);
    CHECK(nb <= nb0 + 2);
    final_mass.push_back(sim.total_mass());
  }
  for (double m : final_mass) CHECK(m == doctest::Approx(final_mass.front()).epsilon(1e-9));
}

TEST_CASE("channel: a restart continues the open-boundary tally bit-identically") {
  engine::system_registry reg;
  systems::register_solver_systems(reg);
  const std::string path = std::string(SWSPH_SOURCE_DIR) + "/cases/channel_uniform/case.toml";
  const auto cfg = systems::load_case(path, {"time.end=0.4"});
  const auto b = engine::backend_kind::openmp;
  const std::string ckpt = "test_open_boundaries_t" + std::to_string(test::test_threads()) + ".bin";
  systems::simulation a(cfg, b, test::test_threads(), reg);
  a.initialise();
  a.advance_to(0.2);
  a.save_checkpoint(ckpt, 0);
  a.advance_to(0.4);
  systems::simulation r(systems::simulation::checkpoint_case(ckpt), b, test::test_threads(), reg);
  r.restore(ckpt);
  r.advance_to(0.4);
  CHECK(r.open_boundary_mass().first == a.open_boundary_mass().first);
  CHECK(r.open_boundary_mass().second == a.open_boundary_mass().second);
  CHECK(r.total_mass() == a.total_mass());
  CHECK(r.fluid_count() == a.fluid_count());
  std::remove(ckpt.c_str());
}

TEST_CASE("a tabulated inflow discharge drives the inflow mass") {
  engine::system_registry reg;
  systems::register_solver_systems(reg);
  const std::string path = std::string(SWSPH_SOURCE_DIR) + "/tests/data/open_boundary_series/case.toml";
  const auto cfg = systems::load_case(path);
  REQUIRE(cfg.open_boundaries.front().times.size() == 2);
  systems::simulation sim(cfg, engine::backend_kind::openmp, test::test_threads(), reg);
  sim.initialise();
  sim.advance_to(1.0);
  // ρw · width · ∫ q dt with q from 0.02 to 0.04 m²/s over 1 s.
  const double expected = 1000.0 * 0.199 * 0.03;
  CHECK(sim.open_boundary_mass().first == doctest::Approx(expected).epsilon(0.1));
  // The inflow buffer carries q(t = 1) = 0.04 m²/s: u_n d_o = q.
  auto& ob = sim.world().set("open_boundary");
  auto u = ob.get<components::velocity_x>();
  auto d = ob.get<components::depth>();
  auto x = ob.get<components::position_x>();
  std::size_t inflow = 0;
  for (std::size_t k = 0; k < ob.size(); ++k)
    if (x[k] < 0.5) {
      ++inflow;
      CHECK(static_cast<double>(u[k] * d[k]) == doctest::Approx(0.04).epsilon(1e-4));
    }
  CHECK(inflow == 20);
}

TEST_CASE("inflow into a dry flat bed without bed particles: new fluid gets the bed's elevation and Manning n") {
  engine::system_registry reg;
  systems::register_solver_systems(reg);
  const std::string path = std::string(SWSPH_SOURCE_DIR) + "/tests/data/open_boundary_series/case.toml";
  auto cfg = systems::load_case(path);
  // The fluid starts far from the inflow and there is no outflow: no fluid lies within 4Δ of a boundary to
  // copy. The flat bed is raised and rough.
  cfg.fluid.front().x_min = 0.6;
  cfg.open_boundaries.resize(1);
  cfg.bed->elevation = 0.05;
  cfg.bed->manning = 0.02;
  auto& in = cfg.open_boundaries.front();
  in.times = {0.0};
  in.depth = {0.1};
  in.velocity = {0.3};
  in.discharge = {none};
  systems::simulation sim(cfg, engine::backend_kind::openmp, test::test_threads(), reg);
  sim.initialise();
  sim.advance_to(0.3);
  REQUIRE(sim.open_boundary_mass().first > 0);
  auto& f = sim.world().set("fluid");
  auto x = f.get<components::position_x>();
  auto b = f.get<components::bed_elevation>();
  auto n = f.get<components::manning>();
  std::size_t near_inflow = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (x[i] < 0.3) ++near_inflow;
    CHECK(static_cast<double>(b[i]) == doctest::Approx(0.05));
    CHECK(static_cast<double>(n[i]) == doctest::Approx(0.02));
  }
  CHECK(near_inflow > 0);
}
