// Proves, under every backend at 1 and 2 threads, that the pollutant's SPH diffusion (pollutant_transport)
// spreads a Gaussian patch in still water (uniform depth, lattice, far from the edges) with the analytical
// variance growth σ²(t) = σ0² + 2Kt per direction within 5 % (the SPH Laplacian of the cubic spline at
// h = 1.2Δ gives ≈ 2 % less), sub-cycles a step longer than its explicit limit, keeps the pollutant mass
// Σ (m/ρw) C to round-off and the concentration non-negative; that a split (clone_row) and a merge
// (merge_rows, mass-weighted) keep Σ m C; and that a step which would need more than max_substeps is a clear
// simulation_error.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "engine/error.hpp"
#include "engine/profiler.hpp"
#include "systems/plugins/pollutant/pollutant_plugin.hpp"
#include "systems/solver_test_world.hpp"

using namespace swsph;
using namespace swsph::components;
namespace pol = swsph::plugins::pollutant;

namespace {
/// Mass-weighted mean and variance of the pollutant along x and y.
struct moments {
  double mass = 0, mx = 0, my = 0, vx = 0, vy = 0;
};
moments moments_of(engine::particle_store& f, double rho_w) {
  auto x = f.get<position_x>(), y = f.get<position_y>(), m = f.get<mass>();
  auto c = f.column_data<real>(pol::concentration_column);
  moments r;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double w = double(m[i]) / rho_w * double(c[i]);
    r.mass += w;
    r.mx += w * double(x[i]);
    r.my += w * double(y[i]);
  }
  r.mx /= r.mass;
  r.my /= r.mass;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double w = double(m[i]) / rho_w * double(c[i]);
    r.vx += w * (double(x[i]) - r.mx) * (double(x[i]) - r.mx);
    r.vy += w * (double(y[i]) - r.my) * (double(y[i]) - r.my);
  }
  r.vx /= r.mass;
  r.vy /= r.mass;
  return r;
}

/// A still-water lattice of n × n particles (spacing dx, depth 1 m) with the neighbour lists built.
engine::particle_store& still_lattice(engine::world& w, int n, real dx, engine::backend_kind b, int threads) {
  systems::solver_settings st;
  test::put_settings(w, st);
  std::vector<real> x, y;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      x.push_back(dx * static_cast<real>(i));
      y.push_back(dx * static_cast<real>(j));
    }
  auto& f = test::add_fluid(w, x.size());
  test::still_water(f, x, y, dx, dx * dx, real(1), st);
  engine::pipeline search;
  test::add_search(search, st, false, false);
  test::run_pipeline(w, search, b, threads);  // the particles do not move: these lists hold for every step
  return f;
}

engine::parameters patch(double K, double centre, double sigma) {
  engine::parameters p;
  p.set("diffusivity", K);
  p.set("patch_peak", 2.0);
  p.set("patch_centre", std::vector<double>{centre, centre});
  p.set("patch_sigma", sigma);
  return p;
}
}  // namespace

TEST_CASE("a Gaussian patch in still water spreads with variance sigma0^2 + 2Kt") {
  // 61 × 61 lattice, Δ = 0.01 m, σ0 = 0.03 m at the centre; K = 1e-4 m²/s for T = 9 s, so 2KT = 2σ0² and the
  // final σ (0.052 m) stays 5.8σ from the edges. Steps of 0.75 s exceed the explicit limit (0.36 s), so each is
  // sub-cycled; checked at T/2 and T.
  engine::system_registry reg;
  pol::register_plugin(reg);
  const double K = 1e-4, sigma0 = 0.03, T = 9, dt = 0.75;
  double worst = 0;
  for (auto [backend, threads] : test::all_runs()) {
    CAPTURE(engine::backend_name(backend));
    CAPTURE(threads);
    engine::world w;
    auto& f = still_lattice(w, 61, real(0.01), backend, threads);
    const double rho_w = w.get<systems::solver_settings>(systems::settings_resource).water_density;
    engine::pipeline p;
    p.add(reg.find("pollutant_transport").make(patch(K, 0.3, sigma0)));
    p.build();
    for (auto& node : p.nodes()) node.sys->attach(w);
    const auto m0 = moments_of(f, rho_w);
    CHECK(m0.vx == doctest::Approx(sigma0 * sigma0).epsilon(1e-3));  // the sampled patch is the continuous one
    engine::profiler prof;
    auto s = engine::make_scheduler(backend, threads);
    s->add_observer(&prof);
    s->prepare(p);
    w.clock().dt = dt;
    const int steps = static_cast<int>(std::lround(T / dt));
    for (int k = 1; k <= steps; ++k) {
      s->run_step(w);
      if (k != steps / 2 && k != steps) continue;
      const double t = k * dt;
      const auto mt = moments_of(f, rho_w);
      for (double grown : {mt.vx - m0.vx, mt.vy - m0.vy}) {
        const double err = std::abs(grown / (2 * K * t) - 1);
        worst = std::max(worst, err);
        CHECK(err < 0.05);
      }
      CHECK(std::abs(mt.mass - m0.mass) <= 1e-13 * m0.mass);
      CHECK(std::abs(mt.mx - m0.mx) < 1e-9);  // a symmetric patch does not drift
    }
    const auto c = f.column_data<real>(pol::concentration_column);
    CHECK(*std::min_element(c.begin(), c.end()) >= 0);  // the sub-stepped update is a convex combination
    const auto& sub = prof.counters().at("pollutant_substeps");
    CHECK(sub.max > 1);
    MESSAGE("sub-steps per 0.75 s step: " << sub.max);
  }
  MESSAGE("worst relative error of the variance growth against 2Kt: " << worst);
}

TEST_CASE("a split and a mass-weighted merge keep the pollutant mass") {
  engine::world w;
  test::put_settings(w, {});
  auto& f = test::add_fluid(w, 50);
  pol::pollutant_transport sys(pol::pollutant_settings{});
  sys.attach(w);
  REQUIRE(f.rule_of(pol::concentration_column) == engine::merge_rule::mass_weighted);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.5, 2);
  auto m = f.get<mass>();
  auto c = f.column_data<real>(pol::concentration_column);
  for (std::size_t i = 0; i < f.size(); ++i) {
    m[i] = static_cast<real>(u(rng));
    c[i] = static_cast<real>(u(rng));
  }
  auto total = [&] {
    double s = 0;
    auto mm = f.get<mass>();
    auto cc = f.column_data<real>(pol::concentration_column);
    for (std::size_t i = 0; i < f.size(); ++i) s += double(mm[i]) * double(cc[i]);
    return s;
  };
  const double before = total();
  // Split particle 7 into a centre and two daughters: clones inherit C, the masses split the parent's.
  const real mp = f.get<mass>()[7];
  const real c7 = f.column_data<real>(pol::concentration_column)[7];
  for (int k = 0; k < 2; ++k) {
    const auto row = f.clone_row(7);
    CHECK(f.column_data<real>(pol::concentration_column)[row] == c7);
    f.get<mass>()[row] = mp / 4;
  }
  f.get<mass>()[7] = mp / 2;
  CHECK(total() == doctest::Approx(before).epsilon(1e-14));
  // Merge 3 into 11: row 11 gets the mass-weighted C and the summed mass, row 3 goes.
  const double ma = f.get<mass>()[11], mb = f.get<mass>()[3];
  const double ca = f.column_data<real>(pol::concentration_column)[11];
  const double cb = f.column_data<real>(pol::concentration_column)[3];
  f.merge_rows(11, 3, ma, mb);
  CHECK(f.column_data<real>(pol::concentration_column)[11] == doctest::Approx((ma * ca + mb * cb) / (ma + mb)));
  f.get<mass>()[11] = static_cast<real>(ma + mb);
  std::vector<std::uint8_t> keep(f.size(), 1);
  keep[3] = 0;
  f.erase(keep);
  CHECK(total() == doctest::Approx(before).epsilon(1e-14));
}

TEST_CASE("a step that needs more diffusion sub-steps than allowed is a simulation_error") {
  engine::system_registry reg;
  pol::register_plugin(reg);
  for (auto [backend, threads] : test::all_runs()) {
    engine::world w;
    still_lattice(w, 11, real(0.01), backend, threads);
    auto params = patch(1.0, 0.05, 0.02);  // K = 1 m²/s: the explicit limit is ~1e-5 s
    params.set("max_substeps", std::int64_t(10));
    engine::pipeline p;
    p.add(reg.find("pollutant_transport").make(params));
    w.clock().dt = 0.01;
    try {
      test::run_pipeline(w, p, backend, threads);
      FAIL("no error");
    } catch (const engine::simulation_error& e) {
      const std::string what = e.what();
      CHECK(what.find("pollutant_transport: the step dt = 0.01") != std::string::npos);
      CHECK(what.find("max_substeps = 10") != std::string::npos);
    }
  }
}
