// Proves that internal_forces (scheme.md §11) conserves total momentum to round-off on a random cloud for every
// stabiliser (none included) with and without MUSCL, that a system made with its own stabiliser ignores the
// settings' and that `none` is the bare pressure term, that the two-shocks solver gives p* = P for equal states at rest and
// p* > P for approaching ones (Appendix A.7), and that still water next to a straight wall of mirror images
// (§15) has a first-row depth within 1 % of the interior and a nearly balanced first-row force (Appendix A.4),
// under every backend, and that the vector (SIMD) evaluators equal the scalar ones lane by lane.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>
#include <utility>

#include "systems/depth_newton/depth_newton.hpp"
#include "systems/fluxes/internal_forces.hpp"
#include "engine/simd.hpp"
#include "systems/fluxes/stabilisers.hpp"
#include "systems/gradients/gradients.hpp"
#include "solver_test_world.hpp"

using namespace swsph;
using namespace swsph::components;

namespace {

using systems::stabiliser_kind;
constexpr stabiliser_kind all_stabilisers[] = {stabiliser_kind::artificial_viscosity,
                                               stabiliser_kind::lax_friedrichs, stabiliser_kind::riemann,
                                               stabiliser_kind::none};

/// A random cloud: n particles in [0,1]², h log-uniform in [0.04, 0.09], random masses, depths in [1, 3] m,
/// velocities in [−1, 1]² m/s.
struct cloud {
  std::vector<real> x, y, h, m, d, u, v;
};
cloud random_cloud(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1), u11(-1, 1);
  cloud c;
  for (std::size_t i = 0; i < n; ++i) {
    c.x.push_back(static_cast<real>(u01(rng)));
    c.y.push_back(static_cast<real>(u01(rng)));
    c.h.push_back(static_cast<real>(0.04 * std::pow(0.09 / 0.04, u01(rng))));
    c.d.push_back(static_cast<real>(1 + 2 * u01(rng)));
    c.m.push_back(static_cast<real>(1000 * c.d.back() * (0.5 + u01(rng)) * 0.05 * 0.05));
    c.u.push_back(static_cast<real>(u11(rng)));
    c.v.push_back(static_cast<real>(u11(rng)));
  }
  return c;
}

/// A world holding the cloud as its fluid (ρ = ρw d) with settings `st`.
engine::particle_store& put_cloud(engine::world& w, const cloud& c, const systems::solver_settings& st) {
  test::put_settings(w, st);
  auto& f = test::add_fluid(w, c.x.size());
  std::copy(c.x.begin(), c.x.end(), f.get<position_x>().begin());
  std::copy(c.y.begin(), c.y.end(), f.get<position_y>().begin());
  std::copy(c.h.begin(), c.h.end(), f.get<smoothing_length>().begin());
  std::copy(c.h.begin(), c.h.end(), f.get<reference_smoothing_length>().begin());
  std::copy(c.m.begin(), c.m.end(), f.get<mass>().begin());
  std::copy(c.m.begin(), c.m.end(), f.get<reference_mass>().begin());
  std::copy(c.d.begin(), c.d.end(), f.get<depth>().begin());
  std::copy(c.u.begin(), c.u.end(), f.get<velocity_x>().begin());
  std::copy(c.v.begin(), c.v.end(), f.get<velocity_y>().begin());
  auto rho = f.get<density>();
  for (std::size_t i = 0; i < c.x.size(); ++i) rho[i] = st.water_density * c.d[i];
  return f;
}

/// Runs the state pass (search, optionally depth, then α/L/gradients) and then the force pass on `w`.
void state_pass(engine::world& w, engine::backend_kind b, int threads, bool walls, bool with_depth) {
  const auto& st = w.get<systems::solver_settings>(systems::settings_resource);
  engine::pipeline p;
  test::add_search(p, st, walls, false, st.search_skin);
  if (with_depth) p.emplace<systems::depth_newton>(walls);
  p.emplace<systems::gradients>(walls);
  test::run_pipeline(w, p, b, threads);
}

void force_pass(engine::world& w, engine::backend_kind b, int threads, bool walls,
                std::optional<systems::flux_choice> choice = std::nullopt) {
  engine::pipeline p;
  p.emplace<systems::internal_forces>(walls, choice);
  test::run_pipeline(w, p, b, threads);
}

}  // namespace

TEST_CASE("total momentum is conserved to round-off for every stabiliser, with and without MUSCL") {
  // Random cloud (400 particles in [0,1]², h log-uniform in [0.04, 0.09], random masses, depths in [1, 3] m,
  // velocities in [−1, 1]² m/s); α and the MUSCL gradients from the gradients system. Pairs are evaluated
  // from both sides with the same symmetric coefficients, so |Σ m_i a_i| ≤ 1e-13·Σ m_i|a_i| [float: 1e-5].
  const std::size_t n = 400;
  const cloud c = random_cloud(n, 41);
  const double tol = sizeof(real) == 8 ? 1e-13 : 1e-5;
  double worst = 0;
  for (auto [backend, threads] : test::all_runs()) {
    CAPTURE(engine::backend_name(backend));
    CAPTURE(threads);
    for (auto stab : all_stabilisers)
      for (bool muscl : {false, true}) {
        CAPTURE(systems::stabiliser_name(stab));
        CAPTURE(muscl);
        engine::world w;
        systems::solver_settings st;
        st.stabiliser = stab;
        st.muscl = muscl;
        st.epsilon = real(0.1 * 0.09);
        auto& f = put_cloud(w, c, st);
        state_pass(w, backend, threads, false, false);
        force_pass(w, backend, threads, false);
        auto ax = f.get<accel_x>(), ay = f.get<accel_y>();
        double sx = 0, sy = 0, sabs = 0;
        for (std::size_t i = 0; i < n; ++i) {
          sx += double(c.m[i]) * ax[i];
          sy += double(c.m[i]) * ay[i];
          sabs += double(c.m[i]) * std::hypot(double(ax[i]), double(ay[i]));
          REQUIRE(std::isfinite(ax[i]));
        }
        CHECK(sabs > 0);
        CHECK(std::abs(sx) <= tol * sabs);
        CHECK(std::abs(sy) <= tol * sabs);
        worst = std::max({worst, std::abs(sx) / sabs, std::abs(sy) / sabs});
      }
  }
  MESSAGE("worst |sum m a| / sum m|a| over stabilisers, MUSCL on/off, backends: " << worst);
}

TEST_CASE("a system's own stabiliser overrides the settings; none is the bare pressure term") {
  // Random cloud of 300 particles with MUSCL gradients. (1) internal_forces made with its own choice
  // (Lax-Friedrichs + MUSCL) while the settings say Riemann gives bitwise the result of settings that say
  // Lax-Friedrichs + MUSCL. (2) `none`: with every velocity set to 0 Lax-Friedrichs has Π = 0, so its
  // acceleration is the bare pressure term, which `none` must give bitwise on the moving cloud (pressures do
  // not depend on u); the continuity rate of `none` is the moving cloud's (the same D for every stabiliser).
  const cloud c = random_cloud(300, 7);
  auto run = [&](engine::backend_kind backend, int threads, systems::stabiliser_kind in_settings,
                 std::optional<systems::flux_choice> choice, bool at_rest) {
    engine::world w;
    systems::solver_settings st;
    st.stabiliser = in_settings;
    st.epsilon = real(0.1 * 0.09);
    auto& f = put_cloud(w, c, st);
    state_pass(w, backend, threads, false, false);
    if (at_rest) {
      std::fill(f.get<velocity_x>().begin(), f.get<velocity_x>().end(), real(0));
      std::fill(f.get<velocity_y>().begin(), f.get<velocity_y>().end(), real(0));
    }
    force_pass(w, backend, threads, false, choice);
    const auto ax = f.get<accel_x>(), ay = f.get<accel_y>(), D = f.get<continuity_rate>();
    return std::vector<std::vector<real>>{{ax.begin(), ax.end()}, {ay.begin(), ay.end()}, {D.begin(), D.end()}};
  };
  using systems::flux_choice;
  for (auto [backend, threads] : test::all_runs()) {
    CAPTURE(engine::backend_name(backend));
    CAPTURE(threads);
    const auto own = run(backend, threads, stabiliser_kind::riemann, flux_choice{stabiliser_kind::lax_friedrichs, true},
                         false);
    const auto set = run(backend, threads, stabiliser_kind::lax_friedrichs, std::nullopt, false);
    CHECK(own == set);
    const auto riemann = run(backend, threads, stabiliser_kind::riemann, std::nullopt, false);
    CHECK(own[0] != riemann[0]);  // the override did change something
    const auto none = run(backend, threads, stabiliser_kind::riemann, flux_choice{stabiliser_kind::none, true}, false);
    const auto lf_rest = run(backend, threads, stabiliser_kind::lax_friedrichs, std::nullopt, true);
    CHECK(none[0] == lf_rest[0]);
    CHECK(none[1] == lf_rest[1]);
    CHECK(none[2] == riemann[2]);
    CHECK(none[0] != set[0]);
  }
  CHECK(systems::internal_forces(false, flux_choice{stabiliser_kind::none, true}).detail() == "stabiliser none");
  CHECK(systems::internal_forces(false, flux_choice{stabiliser_kind::riemann, true}).detail() ==
        "stabiliser riemann + MUSCL");
  CHECK(systems::internal_forces(false).detail().empty());
}

TEST_CASE("two-shocks Riemann solver: equal states at rest give p* = P, approaching states p* > P") {
  // Tolerance 1e-12 relative [float: 1e-5].
  const systems::flux_constants k{real(9.81), real(1000), real(0), real(2)};
  const double tol = sizeof(real) == 8 ? 1e-12 : 1e-5;
  for (real d : {real(0.01), real(0.5), real(2), real(10)}) {
    CAPTURE(d);
    const double P = 0.5 * 1000 * 9.81 * double(d) * d;
    const double ps = systems::riemann_two_shocks::star_pressure(d, d, 0, 0, k);
    CHECK(ps == doctest::Approx(P).epsilon(tol));
    // Moving together with the same velocity is still "at rest" relative to each other.
    CHECK(systems::riemann_two_shocks::star_pressure(d, d, real(0.7), real(0.7), k) ==
          doctest::Approx(P).epsilon(tol));
    // Approaching (v_L > v_R: left moves right, right moves left) raises p*, receding lowers it.
    CHECK(systems::riemann_two_shocks::star_pressure(d, d, real(0.3), real(-0.3), k) > P);
    CHECK(systems::riemann_two_shocks::star_pressure(d, d, real(-0.3), real(0.3), k) < P);
  }
  // Unequal depths at rest: p* lies between the two pressures.
  const double ps = systems::riemann_two_shocks::star_pressure(real(1), real(2), 0, 0, k);
  CHECK(ps > 0.5 * 1000 * 9.81 * 1);
  CHECK(ps < 0.5 * 1000 * 9.81 * 4);
  // Vacuum (strong rarefaction) and dry states give 0, not a division by zero.
  CHECK(systems::riemann_two_shocks::star_pressure(real(0.1), real(0.1), real(-10), real(10), k) == 0);
  CHECK(systems::riemann_two_shocks::star_pressure(real(0), real(1), 0, 0, k) == 0);
}

TEST_CASE("two-shocks Riemann weights: the pair weight puts p*/(rho_i rho_j sqrt(Omega_i Omega_j)) on both halves") {
  // p_i, p_j are 1/(Omega rho^2). The seed's ("particle") weight gives (p* p_i, p* p_j); the pair weight gives
  // p* sqrt(p_i p_j) on both halves: the same for equal densities, and for a thin particle (rho_i = 0.1, its pair
  // 300) the thin half's coefficient 3000 times smaller than the particle weight's, the deep half's 3000 times
  // larger (tolerance 1e-12 relative [float: 1e-5]).
  const double tol = sizeof(real) == 8 ? 1e-12 : 1e-5;
  systems::flux_constants own{real(9.81), real(1000), real(0), real(2)}, pair = own;
  pair.pair_weight = true;
  systems::pair_state s;
  s.r = real(0.1), s.ex = 1, s.ey = 0, s.dl = real(0.3), s.dr = real(1e-4);
  s.ulx = real(0.2), s.uly = 0, s.urx = real(0.5), s.ury = 0;
  for (auto [rho_i, rho_j] : {std::pair<real, real>{real(300), real(300)}, {real(0.1), real(300)}}) {
    CAPTURE(rho_i);
    s.rho_i = rho_i, s.rho_j = rho_j, s.p_i = 1 / (rho_i * rho_i), s.p_j = 1 / (rho_j * rho_j);
    const auto a = systems::riemann_two_shocks{}(s, own), b = systems::riemann_two_shocks{}(s, pair);
    const double ps = systems::riemann_two_shocks::star_pressure(s.dl, s.dr, s.ulx, s.urx, own);
    CHECK(double(a.ci) == doctest::Approx(ps * s.p_i).epsilon(tol));
    CHECK(double(a.cj) == doctest::Approx(ps * s.p_j).epsilon(tol));
    CHECK(double(b.ci) == doctest::Approx(ps / (double(rho_i) * rho_j)).epsilon(tol));
    CHECK(b.ci == b.cj);
    if (rho_i == rho_j) {
      CHECK(double(b.ci) == doctest::Approx(double(a.ci)).epsilon(tol));
    } else {
      CHECK(double(a.ci) / double(b.ci) == doctest::Approx(3000).epsilon(1e-6));
      CHECK(double(b.cj) / double(a.cj) == doctest::Approx(3000).epsilon(1e-6));
    }
  }
}

TEST_CASE("the vector stabilisers and MUSCL reconstruction equal the scalar ones lane by lane") {
  // Random pair states (wet, dry and vacuum lanes mixed) through the SIMD pair loop's evaluators, against the
  // scalar ones, to 8 ulp of the magnitudes involved (a vector FMA may round once where scalar code rounds twice).
  using engine::vreal;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> dep(-0.02, 0.3), vel(-2, 2), unit(-1, 1), pos(0.5, 3);
  const systems::flux_constants k{real(9.81), real(1000), real(1e-6), real(1)};
  for (int trial = 0; trial < 20; ++trial) {
    systems::pair_state_t<vreal> v;
    std::vector<systems::pair_state> s(engine::lanes);
    std::vector<real> phi_i(engine::lanes), phi_j(engine::lanes), pr_i(engine::lanes), pr_j(engine::lanes);
    for (std::size_t l = 0; l < engine::lanes; ++l) {
      auto& q = s[l];
      q.r = real(pos(rng) * 0.01);
      const double a = unit(rng) * 3.14159;
      q.ex = real(std::cos(a));
      q.ey = real(std::sin(a));
      q.dl = real(std::max(0.0, dep(rng)));
      q.dr = real(std::max(0.0, dep(rng)));
      q.ulx = real(vel(rng)), q.uly = real(vel(rng)), q.urx = real(vel(rng)), q.ury = real(vel(rng));
      q.rho_i = real(pos(rng) * 100), q.rho_j = real(pos(rng) * 100);
      q.p_i = real(pos(rng) * 1e-4), q.p_j = real(pos(rng) * 1e-4);
      q.c_bar = real(pos(rng)), q.h_bar = real(pos(rng) * 0.01);
      phi_i[l] = real(vel(rng)), phi_j[l] = l % 3 == 0 ? phi_i[l] : real(vel(rng));
      pr_i[l] = real(vel(rng)), pr_j[l] = real(vel(rng));
    }
    auto lanes_of = [&](auto member) { return vreal([&](auto l) { return s[l].*member; }); };
    using ps = systems::pair_state;
    v.r = lanes_of(&ps::r), v.ex = lanes_of(&ps::ex), v.ey = lanes_of(&ps::ey), v.dl = lanes_of(&ps::dl);
    v.dr = lanes_of(&ps::dr), v.ulx = lanes_of(&ps::ulx), v.uly = lanes_of(&ps::uly), v.urx = lanes_of(&ps::urx);
    v.ury = lanes_of(&ps::ury), v.rho_i = lanes_of(&ps::rho_i), v.rho_j = lanes_of(&ps::rho_j);
    v.p_i = lanes_of(&ps::p_i), v.p_j = lanes_of(&ps::p_j), v.c_bar = lanes_of(&ps::c_bar), v.h_bar = lanes_of(&ps::h_bar);
    auto near = [](double a, double b, double scale) {
      return std::abs(a - b) <= 8 * std::numeric_limits<real>::epsilon() * (std::abs(scale) + 1e-300);
    };
    auto compare_with = [&](auto stab, const systems::flux_constants& kk) {
      const auto cv = stab(v, kk);
      for (std::size_t l = 0; l < engine::lanes; ++l) {
        const auto c = stab(s[l], kk);
        const double scale = std::abs(double(c.ci)) + std::abs(double(c.cj)) + 1e-12;
        CHECK(near(cv.ci[l], c.ci, scale));
        CHECK(near(cv.cj[l], c.cj, scale));
      }
    };
    auto compare = [&](auto stab) { compare_with(stab, k); };
    compare(systems::riemann_two_shocks{});
    systems::flux_constants kp = k;
    kp.pair_weight = true;
    compare_with(systems::riemann_two_shocks{}, kp);
    compare(systems::lax_friedrichs{});
    compare(systems::artificial_viscosity{});
    compare(systems::no_stabiliser{});
    const vreal vi([&](auto l) { return phi_i[l]; }), vj([&](auto l) { return phi_j[l]; });
    const vreal qi([&](auto l) { return pr_i[l]; }), qj([&](auto l) { return pr_j[l]; });
    vreal left, right;
    systems::muscl(vi, vj, qi, qj, left, right);
    for (std::size_t l = 0; l < engine::lanes; ++l) {
      real sl, sr;
      systems::muscl(phi_i[l], phi_j[l], pr_i[l], pr_j[l], sl, sr);
      CHECK(real(left[l]) == sl);
      CHECK(real(right[l]) == sr);
    }
  }
}

TEST_CASE("still water next to a straight wall: first-row depth and force balance") {
  // Fluid lattice 40 × 12 (Δ = 0.1 m, d = 2 m, h0 = 1.2Δ), first row Δ/2 above a wall of virtual particles on
  // y = 0 (spacing Δv = Δ/2, normal (0, 1), image mass factor 2·1.2), wall extending 5Δ beyond the fluid.
  // After one depth_newton + gradients pass (D = 0, dt = 0) in the 10 central columns:
  //  * first-row depth within 0.1 % of the interior (rows 5-6) depth (scheme.md §15: 0.9994 with the seed's
  //    images), printed with the second row and the ratio without images;
  //  * net first-row a_y with images ≤ 0.1 % of the one-sided value (the same force pass on the same state
  //    without images), for all stabilisers (the Riemann image term here is the full symmetric one); measured
  //    0.011 % with the second image at the first's tangential offset (virtual_images.hpp), 1.1 % with the
  //    seed's −3s_t (Appendix A.4's bound for builds 1/2 is 1.5 %), printed per stabiliser.
  const real dx = real(0.1), d0 = 2;
  const int nx = 40, ny = 12;
  std::vector<real> fx, fy;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      fx.push_back(dx * (static_cast<real>(i) + real(0.5)));
      fy.push_back(dx * (static_cast<real>(j) + real(0.5)));
    }
  auto row_mean = [&](std::span<const real> c, int j) {
    double s = 0;
    for (int i = 15; i < 25; ++i) s += c[std::size_t(j) * nx + i];
    return s / 10;
  };
  auto row_absmax = [&](std::span<const real> c, int j) {
    double s = 0;
    for (int i = 15; i < 25; ++i) s = std::max(s, std::abs(double(c[std::size_t(j) * nx + i])));
    return s;
  };
  for (auto [backend, threads] : test::all_runs()) {
    CAPTURE(engine::backend_name(backend));
    CAPTURE(threads);
    for (bool images : {true, false}) {
      CAPTURE(images);
      engine::world w;
      systems::solver_settings st;
      st.epsilon = real(0.1) * st.h_over_dx * dx;
      test::put_settings(w, st);
      auto& f = test::add_fluid(w, fx.size());
      test::still_water(f, fx, fy, dx, dx * dx, d0, st);
      const int nv = static_cast<int>(std::lround((nx * dx + 10 * dx) / (dx / 2))) + 1;
      auto& v = test::add_virtual(w, std::size_t(nv));
      for (int k = 0; k < nv; ++k) {
        v.get<position_x>()[k] = -5 * dx + static_cast<real>(k) * dx / 2;
        v.get<position_y>()[k] = 0;
        v.get<normal_x>()[k] = 0;
        v.get<normal_y>()[k] = 1;
        v.get<wall_spacing>()[k] = dx / 2;
      }
      state_pass(w, backend, threads, images, true);
      auto d = f.get<depth>();
      const double interior = 0.5 * (row_mean(d, 5) + row_mean(d, 6));
      const double r1 = row_mean(d, 0) / interior, r2 = row_mean(d, 1) / interior;
      const std::string label = images ? "with" : "without";
      MESSAGE(label << " images: first-row depth / interior " << r1 << ", second row " << r2 << ", interior / d0 "
                    << interior / d0);
      if (!images) {
        CHECK(r1 < 0.9);  // the images are what fills the first row (scheme.md: 0.7846 without)
        continue;
      }
      CHECK(std::abs(r1 - 1) < 0.001);
      CHECK(std::abs(r2 - 1) < 0.001);
      for (auto stab : all_stabilisers) {
        CAPTURE(systems::stabiliser_name(stab));
        w.get<systems::solver_settings>(systems::settings_resource).stabiliser = stab;
        force_pass(w, backend, threads, true);
        auto ay = f.get<accel_y>();
        const double full = row_mean(ay, 0), full2 = row_mean(ay, 1), inner = row_absmax(ay, 5);
        force_pass(w, backend, threads, false);  // same state, images left out: the one-sided force
        const double one_sided = row_mean(ay, 0);
        MESSAGE(systems::stabiliser_name(stab)
                << ": first-row a_y with images " << full << " m/s², one-sided " << one_sided << " m/s², ratio "
                << std::abs(full / one_sided) << "; second-row a_y " << full2 << ", interior max |a_y| " << inner);
        CHECK(std::abs(one_sided) > 1);
        CHECK(std::abs(full) <= 0.001 * std::abs(one_sided));
      }
    }
  }
}
