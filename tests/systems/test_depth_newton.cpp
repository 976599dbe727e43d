// Proves that depth_newton (scheme.md §9.1-9.2) recovers the depth of a uniform 1-D and 2-D lattice in a few
// Newton iterations, that its update uses the exact derivative F' = (d_m R + α)/(d_m ρ) of F = ρ − S(ρ)
// (Appendix A.3, checked by finite differences), that an isolated particle falls back to a finite positive
// depth with h ≤ h_cap·h0 (the default bound; smoothing_length_cap.hpp has the others), that
// the cap is the h at which the law gives numerics.min_depth (so a particle at the cap may be shallower than
// min_depth, not held at a fraction of its own d0), that a thin particle at its bound (the fixed cap, the
// minimum-depth cap, the growth bound) converges to ρ = S(h_bound) at once, that particles
// whose h outgrows the lists get their lists grown in place (every pair of the criterion, both ways) and are
// solved again to the depth complete lists give (with the canonical order, lists against the open-boundary
// buffer in buffer id order: the same bits for any buffer store order), and that the results are
// bit-identical under every backend and thread count.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>
#include <vector>

#include "components/neighbours.hpp"
#include "engine/profiler.hpp"
#include "systems/depth_newton/depth_newton.hpp"
#include "systems/depth_newton/smoothing_length_cap.hpp"
#include "systems/kernels/kernels.hpp"
#include "systems/setup/initial_particles.hpp"
#include "solver_test_world.hpp"

using namespace swsph;
using namespace swsph::components;

namespace {

constexpr real spacing = real(0.1);  // Δ
constexpr real depth0 = 2;           // d [m]
constexpr int side = 24;             // lattice particles per side (2-D) / 2.5·side in 1-D

struct lattice {
  std::vector<real> x, y;
  std::vector<bool> interior;  // ≥ 5Δ from every lattice edge (beyond 2·skin·h of the edge particles' growth)
};

lattice make_lattice(int dim) {
  lattice l;
  const int nx = dim == 2 ? side : 5 * side / 2, ny = dim == 2 ? side : 1;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      l.x.push_back(spacing * (static_cast<real>(i) + real(0.5)));
      l.y.push_back(dim == 2 ? spacing * (static_cast<real>(j) + real(0.5)) : real(0));
      const bool in_x = i >= 5 && i < nx - 5, in_y = dim == 1 || (j >= 5 && j < ny - 5);
      l.interior.push_back(in_x && in_y);
    }
  return l;
}

systems::solver_settings settings(int dim) {
  systems::solver_settings st;
  st.dim = dim;
  return st;
}

/// A world holding the lattice (still water of depth 2 m, h = h0 = 1.2Δ, D = 0) and, optionally, one isolated
/// particle of the same mass far away. Clock dt = 0 (no predictor).
void make_world(engine::world& w, int dim, const lattice& l, bool isolated) {
  const auto st = settings(dim);
  test::put_settings(w, st);
  auto x = l.x, y = l.y;
  if (isolated) {
    x.push_back(real(10));
    y.push_back(dim == 2 ? real(10) : real(0));
  }
  auto& f = test::add_fluid(w, x.size());
  test::still_water(f, x, y, spacing, dim == 2 ? spacing * spacing : spacing, depth0, st);
  w.clock().dt = 0;
}

/// neighbour_search (skin 1.1) + depth_newton.
void build(engine::pipeline& p, const systems::solver_settings& st) {
  test::add_search(p, st, false, false, st.search_skin);
  p.emplace<systems::depth_newton>(false);
}

/// S(ρ), α(ρ) of particle i at density ρ (h from the law), by brute force over the store (fluid sources only).
struct sums {
  double S, alpha, h;
};
sums summation(engine::world& w, std::size_t i, double rho, int dim) {
  auto& f = w.set("fluid");
  auto x = f.get<position_x>(), y = f.get<position_y>(), m = f.get<mass>();
  auto h0 = f.get<reference_smoothing_length>(), d0 = f.get<reference_depth>();
  const auto& st = w.get<systems::solver_settings>(systems::settings_resource);
  const double h = h0[i] * std::pow(st.water_density * d0[i] / rho, 1.0 / dim);
  const systems::cubic_spline k;
  sums s{m[i] * k.w(0, static_cast<real>(h), dim), 0, h};
  for (std::size_t j = 0; j < f.size(); ++j) {
    if (j == i) continue;
    const double dx = x[i] - x[j], dy = y[i] - y[j], r = std::sqrt(dx * dx + dy * dy);
    if (r >= 2 * h) continue;
    const auto kv = k.eval(static_cast<real>(r), static_cast<real>(h), dim);
    s.S += m[j] * kv.w;
    s.alpha -= m[j] * r * kv.dw;
  }
  return s;
}

void check_lattice(int dim) {
  const auto l = make_lattice(dim);
  const auto st = settings(dim);
  const std::size_t iso = l.x.size();  // row of the isolated particle
  std::vector<real> ref_rho, ref_h;
  for (auto [backend, threads] : test::all_runs()) {
    CAPTURE(engine::backend_name(backend));
    CAPTURE(threads);
    engine::world w;
    make_world(w, dim, l, true);
    engine::pipeline p;
    build(p, st);
    p.build();
    for (auto& n : p.nodes()) n.sys->attach(w);
    auto s = engine::make_scheduler(backend, threads);
    engine::profiler prof;
    s->add_observer(&prof);
    s->prepare(p);
    s->run_step(w);

    auto& f = w.set("fluid");
    auto d = f.get<depth>(), rho = f.get<density>(), h = f.get<smoothing_length>();
    auto h0 = f.get<reference_smoothing_length>();
    // Interior depth within 1 % of 2 m (measured deviation printed; a uniform lattice sum with h ≈ 1.2Δ is
    // within ~1e-3 of ρw·d). The in-test residual |ρ − S(ρ)|/ρ is below the tolerance 1e-3.
    double dev = 0, resid = 0;
    for (std::size_t i = 0; i < l.x.size(); ++i) {
      if (!l.interior[i]) continue;
      dev = std::max<double>(dev, std::abs(d[i] - depth0) / depth0);
      const auto sm = summation(w, i, rho[i], dim);
      resid = std::max(resid, std::abs(rho[i] - sm.S) / rho[i]);
      CHECK(h[i] == doctest::Approx(sm.h).epsilon(sizeof(real) == 8 ? 1e-12 : 1e-5));  // h follows the law
    }
    const auto& c = prof.counters();
    REQUIRE(c.count("newton_iterations") == 1);
    REQUIRE(c.count("newton_max_iterations") == 1);
    const double rebuilds = c.count("newton_list_patches") ? c.at("newton_list_patches").total : 0.0;
    MESSAGE(dim << "-D lattice: interior max |d - 2|/2 = " << dev << ", residual " << resid << ", iterations "
                << c.at("newton_iterations").total << " over " << f.size() << " particles, worst (edge) "
                << c.at("newton_max_iterations").total << ", list patches " << rebuilds);
    CHECK(dev < 0.01);
    CHECK(resid < st.newton_tolerance);

    // Isolated particle: the Newton update gives ρ = 0 (α = 0), so it falls back to the fixed point ρ = S with
    // h ≥ h0, capped at h_cap·h0 (the default bound): finite, positive, no NaN.
    CHECK(std::isfinite(d[iso]));
    CHECK(d[iso] > 0);
    CHECK(h[iso] <= st.h_cap_factor * h0[iso] * (1 + 1e-12));
    CHECK(h[iso] <= systems::smoothing_length_bound(st, h0[iso], depth0, h0[iso]) * (1 + 1e-12));
    CHECK(h[iso] >= h0[iso]);
    REQUIRE(c.count("newton_fallbacks") == 1);
    CHECK(c.at("newton_fallbacks").total >= 1);
    MESSAGE(dim << "-D isolated particle: d = " << d[iso] << " m, h/h0 = " << h[iso] / h0[iso]);

    // Bit-identical under every backend and thread count.
    if (ref_rho.empty()) {
      ref_rho.assign(rho.begin(), rho.end());
      ref_h.assign(h.begin(), h.end());
    } else {
      CHECK(std::equal(rho.begin(), rho.end(), ref_rho.begin()));
      CHECK(std::equal(h.begin(), h.end(), ref_h.begin()));
    }

    // Iterations of the interior particles alone: restart them from ρ = factor·ρw·d0 while every other
    // particle keeps its converged state (its sum does not depend on the others' densities, so it converges
    // again at once). The worst particle of this solve is then an interior one: ≤ 4 updates at tol 1e-3
    // (Appendix A.3: 2-3; the loop always takes one more update after convergence). factor = 1 is the
    // initial state of a run; 0.8 and 1.25 are far starts.
    for (double factor : {1.0, 0.8, 1.25}) {
      CAPTURE(factor);
      for (std::size_t i = 0; i < l.x.size(); ++i)
        if (l.interior[i]) {
          rho[i] = static_cast<real>(factor * st.water_density * depth0);
          h[i] = h0[i];
        }
      prof.reset();
      s->run_step(w);
      REQUIRE(c.count("newton_max_iterations") == 1);
      const double worst = c.at("newton_max_iterations").total;
      MESSAGE(dim << "-D lattice, interior restarted at " << factor << " rho_w d0: worst " << worst
                  << " iterations");
      CHECK(worst <= 4);
      for (std::size_t i = 0; i < l.x.size(); ++i)
        if (l.interior[i]) CHECK(rho[i] == doctest::Approx(ref_rho[i]).epsilon(sizeof(real) == 8 ? 1e-6 : 1e-4));
    }
  }
}

void check_derivative(int dim) {
  // F(ρ) = ρ − S(ρ) with h(ρ) = h0 (ρ_ref/ρ)^{1/d_m}; central difference with δ = 1e-5 ρ [float: 1e-3 ρ] vs
  // the analytic F' = (d_m R + α)/(d_m ρ) of §9.2, at ρ/ρ_ref = 0.8, 1, 1.25 (both sides of the solution), at
  // an interior particle. Tolerance 1e-6 relative (FD truncation ~δ², the cubic spline is C² so its pieces
  // join smoothly; measured ~1e-11) [float: 1e-2].
  // Then the system itself: with k_max = 0 it takes exactly one update, which must be the Newton step
  // ρ − F(ρ)/F'_FD computed here (1e-8 relative [float: 1e-3]). Lists and skin 2 so no h outgrows them.
  const auto l = make_lattice(dim);
  std::size_t i = 0;
  while (!l.interior[i]) ++i;
  i += dim == 2 ? 3 + 3 * side : 7;  // a few rows/columns further in
  REQUIRE(l.interior[i]);
  const double rho_ref = 1000.0 * depth0;
  const bool dbl = sizeof(real) == 8;
  for (double factor : {0.8, 1.0, 1.25}) {
    CAPTURE(factor);
    engine::world w;
    make_world(w, dim, l, false);
    const double rho = factor * rho_ref, delta = (dbl ? 1e-5 : 1e-3) * rho;
    const auto a = summation(w, i, rho, dim);
    const double R = rho - a.S;
    const double analytic = (dim * R + a.alpha) / (dim * rho);
    const double Fp = (rho + delta) - summation(w, i, rho + delta, dim).S;
    const double Fm = (rho - delta) - summation(w, i, rho - delta, dim).S;
    const double fd = (Fp - Fm) / (2 * delta);
    MESSAGE(dim << "-D Newton derivative at " << factor << " rho_ref: analytic " << analytic << ", FD " << fd
                << ", rel diff " << std::abs(analytic - fd) / std::abs(fd));
    CHECK(analytic == doctest::Approx(fd).epsilon(dbl ? 1e-6 : 1e-2));

    auto& st = w.get<systems::solver_settings>(systems::settings_resource);
    st.newton_max_iterations = 0;
    st.search_skin = 2;
    auto rh = w.set("fluid").get<density>();
    std::fill(rh.begin(), rh.end(), static_cast<real>(rho));
    engine::pipeline p;
    test::add_search(p, st, false, false, st.search_skin);
    p.emplace<systems::depth_newton>(false);
    engine::profiler prof;
    test::run_pipeline(w, p, engine::backend_kind::serial, 1, &prof);
    CHECK(prof.counters().count("newton_list_patches") == 0);  // skin 2: no list outgrown
    const double expected = rho - (rho - a.S) / fd;
    CHECK(rh[i] == doctest::Approx(expected).epsilon(dbl ? 1e-8 : 1e-3));
  }
}

/// A thin particle with h at the cap: a centre particle with four neighbours at 1.8 h_cap (Ω ≈ 0.1, as at a
/// dry front) starting from ρ = 0.02 ρ_ref, so h(ρ) is far above the cap. There S does not depend on ρ and the
/// solve must give ρ = S(h_cap) at once: no fallback, at most two updates per round. (The variable-h Newton
/// step has slope 1 − d_m ρ/α at the root there and oscillates with growing amplitude: before the fix this
/// configuration took the fallback.)
enum class bound_kind { factor, depth, growth };
void check_capped(bound_kind kind) {
  const int dim = 2;
  auto st = settings(dim);  // the default: h_cap_factor = 4, no minimum depth, no growth bound
  const real h0 = st.h_over_dx * spacing;
  real expect = 4 * h0;
  if (kind != bound_kind::factor) {
    st.h_cap_factor = 0;
    st.min_depth = depth0 / 16;  // in 2-D the minimum-depth cap at 4 h0
    if (kind == bound_kind::growth) {
      st.min_depth = real(1e-3);  // cap 44.7 h0; the growth bound 2 h0 from h = h0 binds
      st.h_growth_limit = 2;
      expect = 2 * h0;
    }
  }
  const real hcap = systems::smoothing_length_bound(st, h0, depth0, h0);
  CHECK(hcap == doctest::Approx(expect));
  const real r = real(1.8) * hcap;
  const std::vector<real> x{0, r, -r, 0, 0}, y{0, 0, 0, r, -r};
  std::vector<real> ref;
  for (auto [backend, threads] : test::all_runs()) {
    CAPTURE(engine::backend_name(backend));
    CAPTURE(threads);
    engine::world w;
    test::put_settings(w, st);
    auto& f = test::add_fluid(w, x.size());
    test::still_water(f, x, y, spacing, spacing * spacing, depth0, st);
    w.clock().dt = 0;
    auto rho = f.get<density>();
    std::fill(rho.begin(), rho.end(), static_cast<real>(0.02 * st.water_density * depth0));
    engine::pipeline p;
    build(p, st);
    engine::profiler prof;
    test::run_pipeline(w, p, backend, threads, &prof);
    const auto& c = prof.counters();
    auto h = f.get<smoothing_length>(), m = f.get<mass>();
    const systems::cubic_spline k;
    const double S = m[0] * k.w(0, hcap, dim) + 4 * m[1] * k.w(r, hcap, dim);
    CHECK(h[0] == doctest::Approx(hcap));
    CHECK(rho[0] == doctest::Approx(S).epsilon(sizeof(real) == 8 ? 1e-12 : 1e-5));
    CHECK(rho[0] > m[0] * k.w(0, hcap, dim));  // never below the particle's own kernel term
    const double fallbacks = c.count("newton_fallbacks") ? c.at("newton_fallbacks").total : 0.0;
    CHECK(fallbacks == 0);  // a counter is reported only when it is not zero
    REQUIRE(c.count("newton_max_iterations") == 1);
    CHECK(c.at("newton_max_iterations").total <= 2);
    if (ref.empty()) ref.assign(rho.begin(), rho.end());
    else CHECK(std::equal(rho.begin(), rho.end(), ref.begin()));
  }
}

/// From the 2-D lattice's converged state, `count` particles get twice the reference depth, so their h grows
/// by √2 in the solve,
/// beyond the lists' skin of 1.1: depth_newton must grow their lists (a few, up to 32: in place, one patch and
/// no new search; more: one new search of every list, or with the canonical order one patch through a cell
/// grid), leave lists that hold exactly the symmetric criterion's pairs for skin × the lists' h (with the
/// canonical order in id order), and give every particle the density a solve with lists wide enough from the
/// start (skin 2) gives, to the tolerance of a tight solve. Bit-identical under every backend and thread
/// count. (With more than 32 the search was once left out: the lists then missed pairs of the grown
/// particles' support, and the Malpasset run blew up at t = 1591 s.)
void check_outgrown(std::size_t count, bool canonical = false) {
  const int dim = 2;
  const auto l = make_lattice(dim);
  const std::size_t stride = count <= 3 ? 60 : 4;
  std::vector<std::size_t> grown;
  for (std::size_t i = 0, seen = 0; i < l.x.size(); ++i)
    if (l.interior[i] && ++seen % stride == 7 % stride) grown.push_back(i);
  REQUIRE(grown.size() >= count);
  grown.resize(count);
  const bool patched = canonical || count <= 32;
  auto solve = [&](engine::world& w, real skin, engine::backend_kind backend, int threads, engine::profiler& prof) {
    make_world(w, dim, l, false);
    auto& st = w.get<systems::solver_settings>(systems::settings_resource);
    st.newton_tolerance = real(1e-12);
    st.newton_max_iterations = 60;
    // First the lattice's own converged state (its edge particles' h grows too), with wide lists.
    st.search_skin = 2;
    engine::pipeline pre;
    test::add_search(pre, st, false, false, st.search_skin, canonical);
    pre.emplace<systems::depth_newton>(false, false, canonical);
    test::run_pipeline(w, pre, engine::backend_kind::serial, 1);
    st.search_skin = skin;
    auto d0 = w.set("fluid").get<reference_depth>();
    for (auto i : grown) d0[i] *= 2;
    engine::pipeline p;
    test::add_search(p, st, false, false, skin, canonical);
    p.emplace<systems::depth_newton>(false, false, canonical);
    test::run_pipeline(w, p, backend, threads, &prof);
  };
  engine::world wide;
  engine::profiler wide_prof;
  solve(wide, 2, engine::backend_kind::serial, 1, wide_prof);
  CHECK(wide_prof.counters().count("newton_list_patches") == 0);
  const auto wide_rho = wide.set("fluid").get<density>();
  std::vector<real> ref;
  for (auto [backend, threads] : test::all_runs()) {
    CAPTURE(engine::backend_name(backend));
    CAPTURE(threads);
    engine::world w;
    engine::profiler prof;
    solve(w, real(1.1), backend, threads, prof);
    const auto& c = prof.counters();
    const char* expected = patched ? "newton_list_patches" : "newton_researches";
    REQUIRE(c.count(expected) == 1);
    CHECK(c.at(expected).total == 1);
    CHECK(c.count(patched ? "newton_researches" : "newton_list_patches") == 0);
    auto& f = w.set("fluid");
    auto x = f.get<position_x>(), y = f.get<position_y>(), h = f.get<smoothing_length>();
    auto hs = f.get<search_smoothing_length>(), rho = f.get<density>();
    for (auto i : grown) {
      // The lists' h is the h the first round ended on; the second round's h stays within its skin.
      CHECK(hs[i] > real(1.3) * f.get<reference_smoothing_length>()[i]);
      CHECK(h[i] <= real(1.1) * hs[i]);
    }
    // The lists: exactly the brute-force pairs r < κ·1.1·max(hs_i, hs_j), each once.
    const auto& st = w.get<systems::solver_settings>(systems::settings_resource);
    const auto& ff = w.get<engine::neighbour_list>(neighbours::fluid_fluid);
    std::set<std::pair<std::uint32_t, std::uint32_t>> listed, brute;
    const auto ids = f.ids();
    for (std::uint32_t i = 0; i < ff.sources(); ++i) {
      for (auto j : ff.of(i)) CHECK(listed.emplace(i, j).second);
      const auto row = ff.of(i);
      if (canonical)
        CHECK(std::is_sorted(row.begin(), row.end(), [&](std::uint32_t a, std::uint32_t b) { return ids[a] < ids[b]; }));
    }
    const real s2 = st.support * st.support;
    for (std::uint32_t i = 0; i < x.size(); ++i)
      for (std::uint32_t j = 0; j < x.size(); ++j) {
        if (i == j) continue;
        const real dx = x[i] - x[j], dy = y[i] - y[j], hm = real(1.1) * std::max(hs[i], hs[j]);
        if (dx * dx + dy * dy < s2 * hm * hm) brute.emplace(i, j);
      }
    CHECK(listed == brute);
    for (std::size_t i = 0; i < x.size(); ++i) CHECK(rho[i] == doctest::Approx(wide_rho[i]).epsilon(1e-9));
    if (ref.empty()) ref.assign(rho.begin(), rho.end());
    else CHECK(std::equal(rho.begin(), rho.end(), ref.begin()));
  }
}

}  // namespace

TEST_CASE("particles whose h outgrows the lists get them grown in place and are solved again") {
  check_outgrown(3);
}

TEST_CASE("when more than 32 particles outgrow the lists, every list is searched again") {
  check_outgrown(40);
}

TEST_CASE("with the canonical order, more than 32 outgrown particles are patched through a cell grid, lists by id") {
  check_outgrown(40, true);
}

TEST_CASE("a particle with h at the cap takes rho = S(h_cap) at once, with no fallback") {
  check_capped(bound_kind::factor);
}
TEST_CASE("a particle with h at the minimum-depth cap takes rho = S(h_cap) at once, with no fallback") {
  check_capped(bound_kind::depth);
}
TEST_CASE("a particle with h at its growth bound takes rho = S(h_bound) at once, with no fallback") {
  check_capped(bound_kind::growth);
}

/// The cap is the h at which the density law gives min_depth, for particles of any initial depth (d0 below
/// min_depth: h0, the law is not followed below d0); a particle alone at the cap has the depth of its own kernel
/// term, W(0,1)/c_h^{d_m} min_depth, below min_depth — where the former fixed cap 4 h0 held it at
/// W(0,1)/(4 c_h)^{d_m} d0 whatever its d0 (0.02 d0 in 2-D, 0.14 d0 in 1-D), and h_cap_factor still does.
TEST_CASE("the smoothing-length cap follows the density law down to min_depth") {
  for (int dim : {1, 2}) {
    CAPTURE(dim);
    auto st = settings(dim);
    st.min_depth = real(1e-3);  // as a case's min_depth = 0.001 sets it: no factor cap
    st.h_cap_factor = 0;
    const real h0 = st.h_over_dx * spacing, dmin = st.min_depth;
    const systems::cubic_spline k;
    for (real d0 : {real(0.01), real(0.5), real(10), real(100)}) {
      CAPTURE(d0);
      const real cap = systems::smoothing_length_cap(st, h0, d0);
      const real law = systems::law_smoothing_length(dim, h0, st.water_density * d0, st.water_density * dmin);
      CHECK(cap == doctest::Approx(law));
      const real m = st.water_density * d0 * (dim == 2 ? spacing * spacing : spacing);  // still_water's mass
      const real alone = m * k.w(0, cap, dim) / st.water_density;
      CHECK(alone < dmin);
      if (d0 >= real(0.5)) CHECK(alone < real(0.01) * d0);
    }
    CHECK(systems::smoothing_length_cap(st, h0, dmin / 2) == h0);
    st.h_cap_factor = 4;  // the optional bound relative to h0: the old floor
    const real floor4 = st.water_density * real(10) * std::pow(spacing, dim) *
                        k.w(0, systems::smoothing_length_cap(st, h0, 10), dim) / st.water_density;
    CHECK(floor4 > real(0.01) * 10);
  }
}

TEST_CASE("the cap and the h law give the same bits for a lane block as for each particle") {
  // internal_forces evaluates them a lane-width block at a time (engine/simd.hpp); depth_newton one particle at
  // a time: a bounded particle must be the same particle for both.
  using engine::vreal;
  for (int dim : {1, 2}) {
    CAPTURE(dim);
    auto st = settings(dim);
    for (auto [min_depth, factor] : {std::pair<real, real>{real(1e-3), 0}, {0, real(4)}, {real(0.02), real(3)}}) {
      st.min_depth = min_depth;
      st.h_cap_factor = factor;
      const vreal h0([](auto l) { return real(0.006) * (1 + real(0.1) * static_cast<real>(l)); });
      const vreal d0([](auto l) { return real(0.004) * std::pow(real(3), static_cast<real>(l)); });  // 0.004 .. 8.7 m
      const vreal rho([](auto l) { return real(40) + real(731) * static_cast<real>(l); });
      const vreal cap = systems::smoothing_length_cap_of(st, h0, d0);
      const vreal law = systems::law_smoothing_length_of(dim, h0, vreal(st.water_density * d0), rho);
      for (std::size_t l = 0; l < engine::lanes; ++l) {
        CHECK(real(cap[l]) == systems::smoothing_length_cap(st, real(h0[l]), real(d0[l])));
        CHECK(real(law[l]) == systems::law_smoothing_length(dim, real(h0[l]), st.water_density * real(d0[l]),
                                                             real(rho[l])));
      }
    }
  }
}

TEST_CASE("2-D lattice converges to its depth in a few iterations; isolated particle stays finite") {
  check_lattice(2);
}

TEST_CASE("1-D lattice converges to its depth in a few iterations; isolated particle stays finite") {
  check_lattice(1);
}

TEST_CASE("Newton derivative matches a finite difference of rho - S(rho)") {
  check_derivative(2);
  check_derivative(1);
}

/// With open boundaries and the canonical order, lists against the buffer that depth_newton grows stay in
/// buffer id order, so the solve gives the same bits whatever the buffer store's order (over MPI the buffer
/// is replicated; on one rank the cell sort reorders it): a buffer of two layers left of the lattice, stored
/// once in id order and once reversed, and particles next to it whose depth doubles (their h outgrows the
/// lists).
TEST_CASE("canonical order: lists grown against the open-boundary buffer stay in buffer id order") {
  const int dim = 2;
  const auto l = make_lattice(dim);
  auto solve = [&](engine::world& w, bool reversed, engine::backend_kind backend, int threads,
                   engine::profiler& prof) {
    make_world(w, dim, l, false);
    auto& b = w.add_set(std::string(sets::open_boundary));
    systems::add_open_boundary_columns(b);
    b.append(2 * side);
    auto bx = b.get<position_x>(), by = b.get<position_y>(), bm = b.get<mass>(), bd = b.get<depth>();
    auto bh = b.get<smoothing_length>(), brho = b.get<density>();
    for (int k = 0; k < 2 * side; ++k) {
      bx[k] = -spacing * (static_cast<real>(k % 2) + real(0.5));
      by[k] = spacing * (static_cast<real>(k / 2) + real(0.5));
      bd[k] = depth0;
      brho[k] = real(1000) * depth0;
      bm[k] = real(1000) * depth0 * spacing * spacing;
      bh[k] = real(1.2) * spacing;
    }
    if (reversed) {
      std::vector<std::uint32_t> order(b.size());
      for (std::uint32_t k = 0; k < order.size(); ++k)
        order[k] = static_cast<std::uint32_t>(order.size() - 1 - k);
      b.reorder(order);
    }
    auto& st = w.get<systems::solver_settings>(systems::settings_resource);
    st.newton_tolerance = real(1e-12);
    st.newton_max_iterations = 60;
    auto search = [&](engine::pipeline& p, real skin) {
      p.emplace<systems::neighbour_search>("fluid",
                                           systems::neighbour_search::standard_targets(false, true, false),
                                           st.support, skin, 0, true);
      p.emplace<systems::depth_newton>(false, true, true);
    };
    st.search_skin = 2;
    engine::pipeline pre;
    search(pre, st.search_skin);
    test::run_pipeline(w, pre, engine::backend_kind::serial, 1);
    st.search_skin = real(1.1);
    auto d0 = w.set("fluid").get<reference_depth>();
    for (std::size_t i = 0; i < l.x.size(); ++i)
      if (l.x[i] < 2 * spacing && l.y[i] > 8 * spacing && l.y[i] < 16 * spacing) d0[i] *= 2;
    engine::pipeline p;
    search(p, st.search_skin);
    test::run_pipeline(w, p, backend, threads, &prof);
  };
  std::vector<real> ref;
  for (auto [backend, threads] : test::all_runs()) {
    CAPTURE(engine::backend_name(backend));
    CAPTURE(threads);
    engine::world a, r;
    engine::profiler pa, pr;
    solve(a, false, backend, threads, pa);
    solve(r, true, backend, threads, pr);
    REQUIRE(pa.counters().count("newton_list_patches") == 1);  // the lists grew
    for (auto* w : {&a, &r}) {
      const auto ids = w->set(std::string(sets::open_boundary)).ids();
      const auto& fo = w->get<engine::neighbour_list>(neighbours::fluid_open_boundary);
      std::size_t pairs = 0;
      for (std::uint32_t i = 0; i < fo.sources(); ++i) {
        const auto row = fo.of(i);
        pairs += row.size();
        CHECK(std::is_sorted(row.begin(), row.end(),
                             [&](std::uint32_t x, std::uint32_t y) { return ids[x] < ids[y]; }));
      }
      CHECK(pairs > 0);
    }
    const auto ra = a.set("fluid").get<density>(), rr = r.set("fluid").get<density>();
    CHECK(std::equal(ra.begin(), ra.end(), rr.begin()));
    if (ref.empty())
      ref.assign(ra.begin(), ra.end());
    else
      CHECK(std::equal(ra.begin(), ra.end(), ref.begin()));
  }
}
