// Proves the surface-gradient pressure (numerics.pressure = "surface_gradient"; systems/fluxes/internal_forces.hpp):
// on a random cloud with free edges on every side (the one-sided kernel sums of a shoreline), a flat surface
// η = d + b at rest gives a_int = g∇b at every particle to round-off for every stabiliser, with and without
// MUSCL, whatever the masses and depths (the symmetric pressure on the same state is far from balanced); a linear
// surface gives
// a_int = −g(∇η − ∇b) exactly (the corrected gradient is exact for linear fields); the dissipative part of each
// stabiliser vanishes at rest and is Π/2 (Lax-Friedrichs) or the velocity part of p* (Riemann, positive for
// approaching particles of equal depth); the results are the same bits under every backend and thread count.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "systems/fluxes/internal_forces.hpp"
#include "systems/fluxes/stabilisers.hpp"
#include "systems/gradients/gradients.hpp"
#include "systems/neighbour_search/neighbour_search.hpp"
#include "systems/setup/initial_particles.hpp"
#include "components/neighbours.hpp"
#include "solver_test_world.hpp"

using namespace swsph;
using namespace swsph::components;

namespace {

using systems::stabiliser_kind;

/// A jittered lattice of 20 × 20 particles (Δ = 0.05 m) in [0, 1]², h = 1.2Δ·(0.9 .. 1.1), depths d in
/// [0.005, 0.3] m (thin ones among them), masses ρw d Δ²·(0.8 .. 1.2), ρ = ρw d; bed gradients in [−0.3, 0.3].
struct cloud {
  std::vector<real> x, y, h, m, d, gbx, gby;
};
cloud jittered_cloud(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1), u11(-1, 1);
  cloud c;
  const double dx = 0.05;
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 20; ++i) {
      c.x.push_back(static_cast<real>(dx * (i + 0.5 + 0.2 * u11(rng))));
      c.y.push_back(static_cast<real>(dx * (j + 0.5 + 0.2 * u11(rng))));
      c.h.push_back(static_cast<real>(1.2 * dx * (1 + 0.1 * u11(rng))));
      c.d.push_back(static_cast<real>(0.005 + 0.295 * u01(rng)));
      c.m.push_back(static_cast<real>(1000 * c.d.back() * dx * dx * (1 + 0.2 * u11(rng))));
      c.gbx.push_back(static_cast<real>(0.3 * u11(rng)));
      c.gby.push_back(static_cast<real>(0.3 * u11(rng)));
    }
  return c;
}

/// The cloud at rest in a world with the surface-gradient columns, the bed at each particle b_i = surface(x, y) − d_i.
template <class Surface>
engine::particle_store& put(engine::world& w, const cloud& c, const systems::solver_settings& st, Surface surface) {
  test::put_settings(w, st);
  auto& f = test::add_fluid(w, c.x.size());
  f.add<grad_surface_x>();
  f.add<grad_surface_y>();
  auto cp = [](const std::vector<real>& from, std::span<real> to) { std::copy(from.begin(), from.end(), to.begin()); };
  cp(c.x, f.get<position_x>());
  cp(c.y, f.get<position_y>());
  cp(c.h, f.get<smoothing_length>());
  cp(c.h, f.get<reference_smoothing_length>());
  cp(c.m, f.get<mass>());
  cp(c.m, f.get<reference_mass>());
  cp(c.d, f.get<depth>());
  cp(c.d, f.get<reference_depth>());
  cp(c.gbx, f.get<bed_gradient_x>());
  cp(c.gby, f.get<bed_gradient_y>());
  auto rho = f.get<density>();
  auto b = f.get<bed_elevation>();
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    rho[i] = st.water_density * c.d[i];
    b[i] = static_cast<real>(surface(c.x[i], c.y[i]) - c.d[i]);
  }
  return f;
}

/// Search, gradients and the force pass with the surface-gradient pressure on or off.
void passes(engine::world& w, engine::backend_kind backend, int threads, bool surface) {
  const auto& st = w.get<systems::solver_settings>(systems::settings_resource);
  engine::pipeline p;
  test::add_search(p, st, false, false, st.search_skin);
  p.emplace<systems::gradients>(false, false, false, true);  // the surface gradient is always computed here
  test::run_pipeline(w, p, backend, threads);
  engine::pipeline q;
  q.emplace<systems::internal_forces>(false, std::nullopt, false, false, surface);
  test::run_pipeline(w, q, backend, threads);
}

/// The cloud at rest under `surface` with the default stabiliser and the slope s0, balanced or symmetric:
/// {a_x, a_y, ∇̃η_x, ∇̃η_y} per particle.
template <class Surface>
std::vector<std::vector<real>> accelerations(const cloud& c, Surface surface, engine::backend_kind backend, int threads,
                                             bool balanced, real s0) {
  engine::world w;
  systems::solver_settings st;
  st.epsilon = real(0.1 * 0.066);
  st.surface_gradient_slope = s0;
  engine::particle_store& f = put(w, c, st, surface);
  passes(w, backend, threads, balanced);
  auto ax = f.get<accel_x>(), ay = f.get<accel_y>();
  auto gsx = f.get<grad_surface_x>(), gsy = f.get<grad_surface_y>();
  return {{ax.begin(), ax.end()}, {ay.begin(), ay.end()}, {gsx.begin(), gsx.end()}, {gsy.begin(), gsy.end()}};
}

constexpr stabiliser_kind stabilisers[] = {stabiliser_kind::artificial_viscosity, stabiliser_kind::lax_friedrichs,
                                           stabiliser_kind::riemann};

}  // namespace

TEST_CASE("surface-gradient pressure: a flat surface at rest gives a_int = g grad b at every particle, edges included") {
  // η = 0.4 m everywhere (b_i = 0.4 − d_i), u = 0. With the surface gradient |a_int − g∇b| ≤ 1e-9 m/s² [float: 1e-2]
  // at all 400 particles, the free edges included, whatever the masses (random here) and depths. The symmetric
  // pressure on the same state is far from g∇b (> 0.1 m/s², printed): its balance needs masses that sum to the
  // depths and a full kernel support, which a shoreline lacks.
  const cloud c = jittered_cloud(3);
  const double tol = sizeof(real) == 8 ? 1e-9 : 1e-2;
  const real g = real(9.81);
  std::vector<real> first_x;
  bool first_run = true;
  for (auto [backend, threads] : test::all_runs()) {
    CAPTURE(engine::backend_name(backend));
    CAPTURE(threads);
    for (auto stab : stabilisers)
      for (bool muscl : {false, true}) {
        CAPTURE(systems::stabiliser_name(stab));
        CAPTURE(muscl);
        double worst_sg = 0, worst_sym = 0;
        for (bool surface : {true, false}) {
          engine::world w;
          systems::solver_settings st;
          st.stabiliser = stab;
          st.muscl = muscl;
          st.epsilon = real(0.1 * 0.066);
          auto& f = put(w, c, st, [](real, real) { return 0.4; });
          passes(w, backend, threads, surface);
          auto ax = f.get<accel_x>(), ay = f.get<accel_y>();
          double worst = 0;
          for (std::size_t i = 0; i < c.x.size(); ++i)
            worst = std::max(worst, std::hypot(double(ax[i]) - g * c.gbx[i], double(ay[i]) - g * c.gby[i]));
          (surface ? worst_sg : worst_sym) = worst;
          if (surface && stab == stabiliser_kind::riemann && muscl) {
            if (first_x.empty()) first_x.assign(ax.begin(), ax.end());
            CHECK(std::equal(first_x.begin(), first_x.end(), ax.begin()));  // the same bits everywhere
          }
        }
        CHECK(worst_sg <= tol);
        CHECK(worst_sym > 0.1);
        const std::string name = std::string(systems::stabiliser_name(stab)) + (muscl ? " + MUSCL" : "");
        if (first_run)
          MESSAGE(name << ": max |a_int - g grad b| " << worst_sg << " (surface gradient), " << worst_sym
                       << " (symmetric)");
      }
    first_run = false;
  }
}

TEST_CASE("surface-gradient pressure: a linear surface, balanced where flat, blended where steeper than s0") {
  // η = 0.4 + 0.02 x − 0.01 y at rest (|∇η| = 0.0224). (1) With s0 = 1e6 (w = 1): the corrected gradient is exact
  // for a linear field, so ∇̃η = (0.02, −0.01) and a_int = −g((0.02, −0.01) − ∇b_i) to 1e-9 m/s² [float: 1e-2] at
  // every particle, edges included. (2) With the default s0 = 0.01: w = 1/(1 + 5) and a_int = w·(1) + (1 − w)·the
  // symmetric pressure of the same state, to 1e-12 of the symmetric magnitude [float: 1e-4].
  const cloud c = jittered_cloud(4);
  const double tol = sizeof(real) == 8 ? 1e-9 : 1e-2, rel = sizeof(real) == 8 ? 1e-12 : 1e-4;
  const double g = 9.81;
  auto surface = [](real x, real y) { return 0.4 + 0.02 * x - 0.01 * y; };
  for (auto [backend, threads] : test::all_runs()) {
    CAPTURE(engine::backend_name(backend));
    CAPTURE(threads);
    auto accel = [&](bool balanced, real s0) { return accelerations(c, surface, backend, threads, balanced, s0); };
    const auto flat = accel(true, real(1e6)), blend = accel(true, real(0.01)), sym = accel(false, real(0.01));
    const double w = 1 / (1 + (0.02 * 0.02 + 0.01 * 0.01) / (0.01 * 0.01));
    for (std::size_t i = 0; i < c.x.size(); ++i) {
      CHECK(std::abs(flat[2][i] - 0.02) <= tol / g);
      CHECK(std::abs(flat[3][i] + 0.01) <= tol / g);
      CHECK(std::abs(flat[0][i] + g * (0.02 - c.gbx[i])) <= tol);
      CHECK(std::abs(flat[1][i] + g * (-0.01 - c.gby[i])) <= tol);
      const double scale = std::hypot(double(sym[0][i]), double(sym[1][i])) + 1;
      CHECK(std::abs(blend[0][i] - (w * flat[0][i] + (1 - w) * sym[0][i])) <= rel * scale + tol);
      CHECK(std::abs(blend[1][i] - (w * flat[1][i] + (1 - w) * sym[1][i])) <= rel * scale + tol);
    }
  }
}

/// What the pair loop keeps of a stabiliser with the balanced pressure: its coefficients minus their value at rest.
template <class Stab>
systems::pair_coefficients dissipation(const systems::pair_state& s, const systems::flux_constants& k) {
  const auto full = Stab{}(s, k), still = Stab{}(systems::at_rest(s), k);
  return {full.ci - still.ci, full.cj - still.cj};
}

TEST_CASE("the dissipative part of a stabiliser: zero at rest, Pi/2 for Lax-Friedrichs, velocity part of p*") {
  // Random pair states; relative tolerance 1e-9 [float: 1e-3] on the magnitudes involved.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> dep(0.01, 0.5), vel(-2, 2), unit(-1, 1), pos(0.5, 3);
  const systems::flux_constants k{real(9.81), real(1000), real(1e-6), real(2)};
  const double tol = sizeof(real) == 8 ? 1e-9 : 1e-3;
  for (int trial = 0; trial < 200; ++trial) {
    systems::pair_state s;
    s.r = real(pos(rng) * 0.01);
    const double a = unit(rng) * 3.14159;
    s.ex = real(std::cos(a));
    s.ey = real(std::sin(a));
    s.dl = real(dep(rng));
    s.dr = real(dep(rng));
    s.ulx = real(vel(rng)), s.uly = real(vel(rng)), s.urx = real(vel(rng)), s.ury = real(vel(rng));
    s.rho_i = 1000 * s.dr, s.rho_j = 1000 * s.dl;
    s.p_i = real(1 / (s.rho_i * s.rho_i)), s.p_j = real(1 / (s.rho_j * s.rho_j));
    s.c_bar = real(pos(rng)), s.h_bar = real(pos(rng) * 0.01);
    const systems::pair_state rest = systems::at_rest(s);
    // At rest: zero up to the rounding of the two evaluations (a fused multiply-add may round once where the
    // other rounds twice), relative to the pressure coefficient itself.
    const double zero_tol = sizeof(real) == 8 ? 1e-12 : 1e-5;
    auto rest_zero = [&](auto stab) {
      const auto c = dissipation<decltype(stab)>(rest, k);
      const auto p = stab(rest, k);
      CHECK(std::abs(double(c.ci)) <= zero_tol * std::abs(double(p.ci)));
      CHECK(std::abs(double(c.cj)) <= zero_tol * std::abs(double(p.cj)));
    };
    rest_zero(systems::riemann_two_shocks{});
    rest_zero(systems::lax_friedrichs{});
    rest_zero(systems::artificial_viscosity{});
    // Lax-Friedrichs: Π/2 on both halves, Π = −c̄ δ/(ρ̄ √(r² + ε²)).
    const double delta = s.r * (s.ex * (s.urx - s.ulx) + s.ey * (s.ury - s.uly));
    const double pi = -s.c_bar * delta / (0.5 * (s.rho_i + s.rho_j) * std::sqrt(s.r * s.r + k.eps2));
    const auto lf = dissipation<systems::lax_friedrichs>(s, k);
    const double scale = std::abs(pi) + std::abs(double(systems::lax_friedrichs{}(s, k).ci));
    CHECK(std::abs(lf.ci - 0.5 * pi) <= tol * scale);
    CHECK(std::abs(lf.cj - 0.5 * pi) <= tol * scale);
    // Riemann: (p*(v) − p*(0))·1/(Ωρ²) of each side; the sign of p*(v) − p*(0) is that of v_L − v_R.
    const double vl = s.ulx * s.ex + s.uly * s.ey, vr = s.urx * s.ex + s.ury * s.ey;
    const auto rs = dissipation<systems::riemann_two_shocks>(s, k);
    const double dp = systems::riemann_two_shocks::star_pressure(s.dl, s.dr, real(vl), real(vr), k) -
                      systems::riemann_two_shocks::star_pressure(s.dl, s.dr, real(0), real(0), k);
    CHECK(std::abs(rs.ci - dp * s.p_i) <= tol * std::abs(dp * s.p_i) + 1e-300);
    // Equal depths: the velocity part repels approaching particles and attracts receding ones (with unequal
    // depths the two-shocks weights G_K move with the velocities too, so the sign is not fixed there).
    const double dq = systems::riemann_two_shocks::star_pressure(s.dl, s.dl, real(vl), real(vr), k) -
                      systems::riemann_two_shocks::star_pressure(s.dl, s.dl, real(0), real(0), k);
    const bool vacuum = systems::riemann_two_shocks::star_pressure(s.dl, s.dl, real(vl), real(vr), k) == 0;
    if (std::abs(vl - vr) > 1e-6 && !vacuum) CHECK((dq > 0) == (vl > vr));
  }
}

TEST_CASE("internal_forces names the surface-gradient pressure in its detail") {
  CHECK(systems::internal_forces(false, std::nullopt, false, false, true).detail() == "surface-gradient pressure");
  CHECK(systems::internal_forces(false, systems::flux_choice{stabiliser_kind::riemann, true}, false, false, true)
            .detail() == "stabiliser riemann + MUSCL, surface-gradient pressure");
}

TEST_CASE("surface-gradient pressure: a lone particle feels no pressure, so it slides down the bed") {
  // Two particles 1 m apart (h = 0.06 m: no neighbours): the correction matrix has no support, the surface is taken
  // parallel to the bed (∇̃η = ∇b), and a_int = 0 exactly, as the symmetric form gives (not g∇b, which would cancel
  // gravity in bed_sources and let a detached film particle coast up a slope).
  cloud c;
  c.x = {real(0.2), real(1.2)};
  c.y = {real(0.3), real(0.3)};
  c.h = {real(0.06), real(0.06)};
  c.d = {real(1e-4), real(2e-4)};
  c.m = {real(1000 * 1e-4 * 0.0025), real(1000 * 2e-4 * 0.0025)};
  c.gbx = {real(0.05), real(-0.2)};
  c.gby = {real(-0.1), real(0.03)};
  for (auto [backend, threads] : test::all_runs()) {
    CAPTURE(engine::backend_name(backend));
    CAPTURE(threads);
    engine::world w;
    systems::solver_settings st;
    st.epsilon = real(0.006);
    auto& f = put(w, c, st, [](real x, real) { return 0.1 * x; });
    passes(w, backend, threads, true);
    auto ax = f.get<accel_x>(), ay = f.get<accel_y>();
    auto gsx = f.get<grad_surface_x>(), gsy = f.get<grad_surface_y>();
    for (std::size_t i = 0; i < 2; ++i) {
      CHECK(gsx[i] == c.gbx[i]);
      CHECK(gsy[i] == c.gby[i]);
      CHECK(ax[i] == 0);
      CHECK(ay[i] == 0);
    }
  }
}

TEST_CASE("surface-gradient pressure: the weight follows the steepest surface in the support") {
  // η = 0.4 for x < 0.5, 0.4 + 0.3 (x − 0.5) beyond (a kink), at rest. Each particle's weight is
  // w_i = 1/(1 + (S_i/s0)²), S_i the largest |∇̃η_j| over i and the j within κ max(h_i, h_j), computed here by brute
  // force from the gradients' columns, and a_int = w_i a^(w=1) + (1 − w_i) a^sym (the blend is linear in w) to 1e-12
  // of the symmetric magnitude [float: 1e-4]. Some particles are flat themselves (w = 1 by their own slope) but see
  // the kink in their support (w < 0.5).
  cloud c = jittered_cloud(5);
  const double tol = sizeof(real) == 8 ? 1e-9 : 1e-2, rel = sizeof(real) == 8 ? 1e-12 : 1e-4;
  auto surface = [](real x, real) { return 0.4 + (x > 0.5 ? 0.3 * (x - 0.5) : 0.0); };
  for (auto [backend, threads] : test::all_runs()) {
    CAPTURE(engine::backend_name(backend));
    CAPTURE(threads);
    const real s0 = real(0.01);
    const auto flat = accelerations(c, surface, backend, threads, true, real(1e6)),
               sym = accelerations(c, surface, backend, threads, false, s0),
               blend = accelerations(c, surface, backend, threads, true, s0);
    const auto& gx = blend[2];
    const auto& gy = blend[3];
    int flat_but_blended = 0;
    for (std::size_t i = 0; i < c.x.size(); ++i) {
      double s2 = double(gx[i]) * gx[i] + double(gy[i]) * gy[i];
      const double own = s2;
      for (std::size_t j = 0; j < c.x.size(); ++j) {
        const double r = std::hypot(double(c.x[i]) - c.x[j], double(c.y[i]) - c.y[j]);
        if (r < 2 * std::max(c.h[i], c.h[j])) s2 = std::max(s2, double(gx[j]) * gx[j] + double(gy[j]) * gy[j]);
      }
      const double w = 1 / (1 + s2 / (double(s0) * s0));
      if (own < 1e-8 && w < 0.5) ++flat_but_blended;
      const double scale = std::hypot(double(sym[0][i]), double(sym[1][i])) + 1;
      CHECK(std::abs(blend[0][i] - (w * flat[0][i] + (1 - w) * sym[0][i])) <= rel * scale + tol);
      CHECK(std::abs(blend[1][i] - (w * flat[1][i] + (1 - w) * sym[1][i])) <= rel * scale + tol);
    }
    CHECK(flat_but_blended > 5);
  }
}

TEST_CASE("surface-gradient pressure with open-boundary buffer particles: a flat surface over a planar bed at rest") {
  // The jittered cloud over the plane b = −0.2 + 0.2 x + 0.1 y (∇b exact at every particle), η = 0.4 m, at rest,
  // next to two layers of inflow buffer particles left of it (x = −Δ/2, −3Δ/2) with the depth of the same flat
  // surface d_o = 0.4 − b(x_o). The buffer particles carry no bed: gradients takes theirs on each fluid particle's
  // bed plane. Every particle, those whose support reaches into the buffer included, is balanced, a_int = g∇b to
  // 1e-9 m/s² [float: 1e-2], ∇̃η = 0 to 1e-9, the same bits under every backend and thread count; the symmetric
  // form on the same state is not (> 0.1 m/s²). The buffer does enter ∇̃η: with its surface 1 cm higher the
  // particles of the first column see a slope above 0.02 and those out of its reach none.
  cloud c = jittered_cloud(7);
  auto plane = [](double x, double y) { return -0.2 + 0.2 * x + 0.1 * y; };
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    c.gbx[i] = real(0.2);
    c.gby[i] = real(0.1);
    c.d[i] = static_cast<real>(0.4 - plane(c.x[i], c.y[i]));
  }
  const double tol = sizeof(real) == 8 ? 1e-9 : 1e-2;
  const real g = real(9.81), dx = real(0.05);
  enum variant { balanced, symmetric, raised };
  std::vector<real> first;
  for (auto [backend, threads] : test::all_runs()) {
    CAPTURE(engine::backend_name(backend));
    CAPTURE(threads);
    for (variant v : {balanced, symmetric, raised}) {
      CAPTURE(static_cast<int>(v));
      engine::world w;
      systems::solver_settings st;
      st.epsilon = real(0.1 * 0.066);
      auto& f = put(w, c, st, [](real, real) { return 0.4; });
      auto& b = w.add_set(std::string(sets::open_boundary));
      systems::add_open_boundary_columns(b);
      b.append(40);
      auto bx = b.get<position_x>(), by = b.get<position_y>(), bm = b.get<mass>(), bd = b.get<depth>();
      auto bh = b.get<smoothing_length>(), brho = b.get<density>();
      for (int k = 0; k < 40; ++k) {
        bx[k] = -dx * (static_cast<real>(k % 2) + real(0.5));
        by[k] = dx * (static_cast<real>(k / 2) + real(0.5));
        bd[k] = static_cast<real>(0.4 + (v == raised ? 0.01 : 0.0) - plane(bx[k], by[k]));
        brho[k] = st.water_density * bd[k];
        bm[k] = brho[k] * dx * dx;
        bh[k] = real(1.2) * dx;
      }
      engine::pipeline p;
      p.emplace<systems::neighbour_search>("fluid", systems::neighbour_search::standard_targets(false, true, false),
                                           st.support, st.search_skin, 0, false);
      p.emplace<systems::gradients>(false, true, false, true);
      test::run_pipeline(w, p, backend, threads);
      engine::pipeline q;
      q.emplace<systems::internal_forces>(false, std::nullopt, true, false, v != symmetric);
      test::run_pipeline(w, q, backend, threads);
      auto ax = f.get<accel_x>(), ay = f.get<accel_y>();
      auto gsx = f.get<grad_surface_x>(), gsy = f.get<grad_surface_y>();
      const auto& fo = w.get<engine::neighbour_list>(neighbours::fluid_open_boundary);
      double worst = 0, worst_grad = 0, near_min = 1e30, far_max = 0;
      std::size_t touching = 0;
      for (std::size_t i = 0; i < c.x.size(); ++i) {
        worst = std::max(worst, std::hypot(double(ax[i]) - g * c.gbx[i], double(ay[i]) - g * c.gby[i]));
        const double slope = std::hypot(double(gsx[i]), double(gsy[i]));
        worst_grad = std::max(worst_grad, slope);
        if (fo.of(i).empty()) {
          // Beyond the buffer's reach and that of every particle that sees it.
          if (c.x[i] > 8 * dx) far_max = std::max(far_max, slope);
          continue;
        }
        ++touching;
        if (c.x[i] < dx) near_min = std::min(near_min, slope);  // the first column
      }
      CHECK(touching >= 20);  // the first column of the cloud sees the buffer
      if (v == balanced) {
        CHECK(worst <= tol);
        CHECK(worst_grad <= tol);
        if (first.empty()) first.assign(ax.begin(), ax.end());
        CHECK(std::equal(first.begin(), first.end(), ax.begin()));
        MESSAGE("with buffers: max |a_int - g grad b| " << worst << ", max |grad eta| " << worst_grad);
      } else if (v == symmetric) {
        CHECK(worst > 0.1);  // the symmetric form is not balanced at this cloud's free edges
      } else {
        CHECK(near_min > 0.02);
        CHECK(far_max <= tol);
      }
    }
  }
}
