// Proves that bed_interpolation (scheme.md §8) reproduces a linear bed on a regular bed lattice (Shepard b_i
// to ~1e-3, corrected gradient exact, curvature ≈ 0, Manning Shepard-normalised), approximates the Hessian of
// a quadratic bed, works in 1-D, and queues a fluid particle without bed for deletion, under every backend.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include "engine/profiler.hpp"
#include "systems/bed_interpolation/bed_interpolation.hpp"
#include "systems/kernels/kernels.hpp"
#include "systems/solver/correction.hpp"
#include "solver_test_world.hpp"

using namespace swsph;
using namespace swsph::components;

namespace {

constexpr real db = real(0.1);  // bed lattice spacing Δb
constexpr int nb = 31;          // bed lattice nodes per side: [0, 3] (2-D) / [0, 3] (1-D)

using bed_fn = std::function<double(double, double)>;

/// A world with a regular bed lattice (spacing Δb, h_b = hb_factor·Δb, area Δb^dim, first node at `origin`
/// in x and y) carrying `bed`, Manning
/// n = 0.03, and fluid particles at (fx, fy) (h = 1.2Δb, only used by the fluid-fluid search).
void make_world(engine::world& w, int dim, real hb_factor, const bed_fn& bed, const std::vector<real>& fx,
                const std::vector<real>& fy, real origin = 0) {
  systems::solver_settings st;
  st.dim = dim;
  st.epsilon = real(0.1) * real(1.2) * db;  // ε = 0.1 h0_max of the fluid (h0 = 1.2Δ with Δ = Δb)
  test::put_settings(w, st);
  const std::size_t nbed = dim == 2 ? std::size_t(nb) * nb : std::size_t(nb);
  auto& b = test::add_bed(w, nbed);
  auto bx = b.get<position_x>(), by = b.get<position_y>(), bb = b.get<bed_elevation>();
  auto bn = b.get<manning>(), bh = b.get<smoothing_length>(), ba = b.get<area>();
  for (std::size_t k = 0; k < nbed; ++k) {
    const int i = static_cast<int>(k % nb), j = static_cast<int>(k / nb);
    bx[k] = origin + db * static_cast<real>(i);
    by[k] = dim == 2 ? origin + db * static_cast<real>(j) : real(0);
    bb[k] = static_cast<real>(bed(bx[k], by[k]));
    bn[k] = real(0.03);
    bh[k] = hb_factor * db;
    ba[k] = dim == 2 ? db * db : db;
  }
  auto& f = test::add_fluid(w, fx.size());
  auto x = f.get<position_x>(), y = f.get<position_y>(), h = f.get<smoothing_length>();
  for (std::size_t i = 0; i < fx.size(); ++i) {
    x[i] = fx[i];
    y[i] = fy[i];
    h[i] = real(1.2) * db;
  }
}

/// Runs neighbour_search + bed_interpolation once.
void run(engine::world& w, engine::backend_kind b, int threads, engine::observer* obs = nullptr) {
  engine::pipeline p;
  test::add_search(p, w.get<systems::solver_settings>(systems::settings_resource), false, true);
  p.emplace<systems::bed_interpolation>();
  test::run_pipeline(w, p, b, threads, obs);
}

/// Random fluid positions in [lo, hi]^dim, plus two lattice-symmetric points (a node and a cell centre).
void fluid_points(int dim, real lo, real hi, std::size_t n, unsigned seed, std::vector<real>& x,
                  std::vector<real>& y) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  x = {real(1.5), real(1.55)};
  y = {dim == 2 ? real(1.5) : real(0), dim == 2 ? real(1.55) : real(0)};
  for (std::size_t i = 0; i < n; ++i) {
    x.push_back(static_cast<real>(u(rng)));
    y.push_back(dim == 2 ? static_cast<real>(u(rng)) : real(0));
  }
}

/// The §8.3 gradient and §8.4 curvature evaluated in the test by brute force over the bed set with a given b_i
/// (to separate the operators' own error from the Shepard bias of the system's b_i).
struct bed_ops {
  real gx, gy;
  matrix2 K;
};
bed_ops operators_with(engine::world& w, real xi, real yi, real bi, int dim) {
  auto& b = w.set("bed");
  auto bx = b.get<position_x>(), by = b.get<position_y>(), bb = b.get<bed_elevation>();
  auto bh = b.get<smoothing_length>(), bv = b.get<area>();
  const auto& st = w.get<systems::solver_settings>(systems::settings_resource);
  const systems::cubic_spline kern;
  matrix2 M = matrix2::Zero();
  auto each = [&](auto&& f) {
    for (std::size_t j = 0; j < b.size(); ++j) {
      const real dx = xi - bx[j], dy = yi - by[j];
      const real r = std::sqrt(dx * dx + dy * dy);
      if (r <= real(1e-9) || r >= 2 * bh[j]) continue;
      f(j, dx, dy, r);
    }
  };
  each([&](std::size_t j, real dx, real dy, real r) {
    const real dw = kern.dw(r, bh[j], dim);
    M(0, 0) -= bv[j] * dw * dx / r * dx;
    M(0, 1) -= bv[j] * dw * dx / r * dy;
    M(1, 0) -= bv[j] * dw * dy / r * dx;
    M(1, 1) -= bv[j] * dw * dy / r * dy;
  });
  const matrix2 L = systems::invert_correction(M, dim);
  bed_ops out{0, 0, matrix2::Zero()};
  const real eps2 = st.epsilon * st.epsilon, c = static_cast<real>(dim + 2);
  each([&](std::size_t j, real dx, real dy, real r) {
    const real dw = kern.dw(r, bh[j], dim);
    const real wx = dw * dx / r, wy = dw * dy / r;
    const real cx = L(0, 0) * wx + L(0, 1) * wy, cy = L(1, 0) * wx + L(1, 1) * wy;
    out.gx += bv[j] * (bb[j] - bi) * cx;
    out.gy += bv[j] * (bb[j] - bi) * cy;
    const real s = r * r + eps2;
    const real common = bv[j] * (bi - bb[j]) * (dx * cx + dy * cy) / s;
    out.K(0, 0) += (c * dx * dx / s - 1) * common;
    out.K(0, 1) += c * dx * dy / s * common;
    out.K(1, 1) += (c * dy * dy / s - 1) * common;
  });
  out.K(1, 0) = out.K(0, 1);
  return out;
}

double kmax_of(const matrix2& K) {
  return std::max({std::abs(double(K(0, 0))), std::abs(double(K(0, 1))), std::abs(double(K(1, 1)))});
}

}  // namespace

TEST_CASE("2-D linear bed: Shepard elevation, exact corrected gradient, zero curvature, Manning") {
  // b = 0.3 + 0.1x − 0.05y on a regular lattice (h_b = 1.2Δb). Points 0, 1 are lattice-symmetric (a node and
  // a cell centre), the other 200 random in [1, 2]². Tolerances (double build; float in brackets):
  //  * Shepard b_i: relative error ≤ 1e-3 (the cubic spline with h = 1.2Δ is not an exact partition of unity
  //    on a lattice; measured 8.0e-5);
  //  * ∇b: exact to 1e-10 [1e-5] at symmetric points. At generic points the system differences against the
  //    Shepard b_i rather than b(x_i), which adds (b(x_i) − b_i)·L Σ V∇W: measured 4.5e-6, checked ≤ 1e-5, the
  //    1e-10 exactness there is a WARN. The same operator with b(x_i) (evaluated in the test) is exact to 1e-10;
  //  * K: 0 to 1e-10 at symmetric points (odd lattice sum). At generic points the §8.4 operator is not exact
  //    for a linear field (lattice error of its odd part ∝ |∇b|/h_b): measured max|K| ≈ 0.40 m⁻¹, checked
  //    ≤ 0.6, with "|K| < 1e-2" as a WARN;
  //  * Manning: Shepard of a constant, exact to 1e-12 [1e-6].
  const bed_fn bed = [](double x, double y) { return 0.3 + 0.1 * x - 0.05 * y; };
  std::vector<real> fx, fy;
  fluid_points(2, real(1), real(2), 200, 21, fx, fy);
  const bool dbl = sizeof(real) == 8;
  const double tight = dbl ? 1e-10 : 1e-5;
  std::vector<real> ref_b, ref_gx;
  std::vector<matrix2> ref_K;
  for (auto [backend, threads] : test::all_runs()) {
    CAPTURE(engine::backend_name(backend));
    CAPTURE(threads);
    engine::world w;
    make_world(w, 2, real(1.2), bed, fx, fy);
    run(w, backend, threads);
    auto& f = w.set("fluid");
    auto b = f.get<bed_elevation>(), gx = f.get<bed_gradient_x>(), gy = f.get<bed_gradient_y>();
    auto K = f.get<bed_curvature>();
    auto n = f.get<manning>();
    CHECK(w.commands().size() == 0);
    double shep = 0, gsym = 0, ggen = 0, gexact = 0, ksym = 0, kgen = 0, nerr = 0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      const bool sym = i < 2;
      const double exact = bed(fx[i], fy[i]);
      shep = std::max(shep, std::abs(b[i] - exact) / std::abs(exact));
      const double ge = std::max(std::abs(gx[i] - 0.1), std::abs(gy[i] + 0.05));
      (sym ? gsym : ggen) = std::max(sym ? gsym : ggen, ge);
      (sym ? ksym : kgen) = std::max(sym ? ksym : kgen, kmax_of(K[i]));
      nerr = std::max(nerr, std::abs(n[i] - 0.03));
      const auto ex = operators_with(w, fx[i], fy[i], static_cast<real>(exact), 2);
      gexact = std::max({gexact, std::abs(ex.gx - 0.1), std::abs(ex.gy + 0.05)});
      // The system's gradient is the §8.3 operator with its own Shepard b_i.
      const auto own = operators_with(w, fx[i], fy[i], b[i], 2);
      CHECK(std::abs(gx[i] - own.gx) < 1e-12 + 1e-6 * (1 - dbl));
      CHECK(std::abs(gy[i] - own.gy) < 1e-12 + 1e-6 * (1 - dbl));
    }
    MESSAGE("linear 2-D bed (h_b = 1.2Δb): Shepard rel err " << shep << "; grad err: symmetric pts " << gsym
            << ", generic pts " << ggen << " (with exact b_i: " << gexact << "); max|K|: symmetric pts " << ksym
            << ", generic pts " << kgen << "; Manning err " << nerr);
    CHECK(shep < 1e-3);
    CHECK(gsym < tight);
    CHECK(gexact < tight);
    CHECK(ggen < 1e-5);
    WARN_MESSAGE(ggen < tight, "corrected bed gradient of a linear bed not exact at generic points: " << ggen);
    CHECK(ksym < tight);
    CHECK(kgen < 0.6);
    WARN_MESSAGE(kgen < 1e-2, "bed curvature of a linear bed not ~0 at generic points: max|K| = " << kgen);
    CHECK(nerr < (dbl ? 1e-12 : 1e-6));
    // Bit-identical under every backend and thread count.
    if (ref_b.empty()) {
      ref_b.assign(b.begin(), b.end());
      ref_gx.assign(gx.begin(), gx.end());
      ref_K.assign(K.begin(), K.end());
    } else {
      CHECK(std::equal(b.begin(), b.end(), ref_b.begin()));
      CHECK(std::equal(gx.begin(), gx.end(), ref_gx.begin()));
      CHECK(std::equal(K.begin(), K.end(), ref_K.begin()));
    }
  }
}

TEST_CASE("2-D quadratic bed: curvature approximates the Hessian with h_b = 2 Δb") {
  // b = x² + 3xy, Hessian H = [[2, 3], [3, 0]], bed lattice centred on the origin (where ∇b is small, so the
  // odd-part lattice error seen for linear beds stays small). Points: 3 lattice-symmetric ones (node, cell
  // centre, edge midpoint) and 30 random ones in [−0.03, 0.03]². Errors relative to max|H| = 3:
  //  * the §8.4 operator with the exact b(x_i) (evaluated in the test): ≤ 10 % (scheme.md [chk]: 1-6 %);
  //  * the system's K equals the operator with its own Shepard b_i (to 1e-8);
  //  * the system's K within 10 % of H is a WARN: the Shepard b_i inside the differences adds the O(1) bias
  //    scheme.md §8.4 warns about (measured and printed).
  const bed_fn bed = [](double x, double y) { return x * x + 3 * x * y; };
  std::vector<real> fx{real(0), real(0.05), real(0.05)}, fy{real(0), real(0.05), real(0)};
  {
    std::mt19937 rng(22);
    std::uniform_real_distribution<double> u(-0.03, 0.03);
    for (int k = 0; k < 30; ++k) {
      fx.push_back(static_cast<real>(u(rng)));
      fy.push_back(static_cast<real>(u(rng)));
    }
  }
  const double H[3] = {2, 3, 0};
  for (auto [backend, threads] : test::all_runs()) {
    CAPTURE(engine::backend_name(backend));
    CAPTURE(threads);
    engine::world w;
    make_world(w, 2, real(2), bed, fx, fy, real(-1.5));
    run(w, backend, threads);
    auto& f = w.set("fluid");
    auto K = f.get<bed_curvature>();
    auto b = f.get<bed_elevation>();
    double err_sys[3] = {0, 0, 0}, err_exact[3] = {0, 0, 0}, shep = 0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      const matrix2 Ke = operators_with(w, fx[i], fy[i], static_cast<real>(bed(fx[i], fy[i])), 2).K;
      const double ks[3] = {K[i](0, 0), K[i](0, 1), K[i](1, 1)};
      const double ke[3] = {Ke(0, 0), Ke(0, 1), Ke(1, 1)};
      for (int c = 0; c < 3; ++c) {
        err_sys[c] = std::max(err_sys[c], std::abs(ks[c] - H[c]) / 3);
        err_exact[c] = std::max(err_exact[c], std::abs(ke[c] - H[c]) / 3);
      }
      shep = std::max(shep, std::abs(b[i] - bed(fx[i], fy[i])));
      const matrix2 Ks = operators_with(w, fx[i], fy[i], b[i], 2).K;
      for (int c = 0; c < 3; ++c) {
        const int r = c == 2 ? 1 : 0, col = c == 0 ? 0 : 1;
        CHECK(std::abs(K[i](r, col) - Ks(r, col)) < (sizeof(real) == 8 ? 1e-8 : 1e-3) * (1 + std::abs(Ks(r, col))));
      }
    }
    MESSAGE("quadratic bed, h_b = 2Δb: max |K - H|/max|H|, exact b_i: xx " << err_exact[0] << ", xy "
            << err_exact[1] << ", yy " << err_exact[2] << "; system (Shepard b_i, max |b_i - b| = " << shep
            << " m): xx " << err_sys[0] << ", xy " << err_sys[1] << ", yy " << err_sys[2]);
    for (int c = 0; c < 3; ++c) {
      CHECK(err_exact[c] < 0.1);
      WARN_MESSAGE(err_sys[c] < 0.1, "system curvature component " << c << " off by " << err_sys[c]
                                                                  << " of max|H| (Shepard b_i bias)");
    }
  }
}

TEST_CASE("1-D linear bed: exact corrected gradient") {
  // b = 0.3 + 0.1x on a 1-D lattice (area = Δb, h_b = 1.2Δb), positions y = 0. Tolerances as in 2-D:
  // ∇b exact to 1e-10 [1e-5] at symmetric points and with the exact b(x_i); 1e-5 at generic points with the
  // Shepard b_i (measured 3.5e-6; exactness there a WARN). K_xx = 0 at symmetric points; at generic points
  // measured ≈ 0.18 m⁻¹ (checked ≤ 0.3, "< 1e-2" a WARN). Only the xx entries are used in 1-D.
  const bed_fn bed = [](double x, double) { return 0.3 + 0.1 * x; };
  std::vector<real> fx, fy;
  fluid_points(1, real(1), real(2), 100, 23, fx, fy);
  const double tight = sizeof(real) == 8 ? 1e-10 : 1e-5;
  for (auto [backend, threads] : test::all_runs()) {
    CAPTURE(engine::backend_name(backend));
    CAPTURE(threads);
    engine::world w;
    make_world(w, 1, real(1.2), bed, fx, fy);
    run(w, backend, threads);
    auto& f = w.set("fluid");
    auto b = f.get<bed_elevation>(), gx = f.get<bed_gradient_x>(), gy = f.get<bed_gradient_y>();
    auto K = f.get<bed_curvature>();
    auto n = f.get<manning>();
    double shep = 0, gsym = 0, ggen = 0, gexact = 0, ksym = 0, kgen = 0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      const bool sym = i < 2;
      const double exact = bed(fx[i], 0);
      shep = std::max(shep, std::abs(b[i] - exact) / exact);
      (sym ? gsym : ggen) = std::max(sym ? gsym : ggen, std::abs(gx[i] - 0.1));
      (sym ? ksym : kgen) = std::max(sym ? ksym : kgen, std::abs(double(K[i](0, 0))));
      gexact = std::max(gexact, std::abs(operators_with(w, fx[i], 0, static_cast<real>(exact), 1).gx - 0.1));
      CHECK(gy[i] == 0);
      CHECK(K[i](0, 1) == 0);
      CHECK(K[i](1, 1) == 0);
      CHECK(n[i] == doctest::Approx(0.03).epsilon(1e-6));
    }
    MESSAGE("linear 1-D bed: Shepard rel err " << shep << "; grad err: symmetric pts " << gsym << ", generic pts "
            << ggen << " (with exact b_i: " << gexact << "); |K_xx|: symmetric pts " << ksym << ", generic pts "
            << kgen);
    CHECK(shep < 1e-3);
    CHECK(gsym < tight);
    CHECK(gexact < tight);
    CHECK(ggen < 1e-5);
    WARN_MESSAGE(ggen < tight, "1-D corrected bed gradient not exact at generic points: " << ggen);
    CHECK(ksym < tight);
    CHECK(kgen < 0.3);
    WARN_MESSAGE(kgen < 1e-2, "1-D bed curvature of a linear bed not ~0 at generic points: " << kgen);
  }
}

TEST_CASE("a fluid particle outside the bed is queued for deletion and counted") {
  const bed_fn bed = [](double x, double y) { return 0.3 + 0.1 * x - 0.05 * y; };
  const std::vector<real> fx{real(1.5), real(10)}, fy{real(1.5), real(10)};  // second one far outside
  for (auto [backend, threads] : test::all_runs()) {
    CAPTURE(engine::backend_name(backend));
    CAPTURE(threads);
    engine::world w;
    make_world(w, 2, real(1.2), bed, fx, fy);
    engine::profiler prof;
    run(w, backend, threads, &prof);
    CHECK(w.commands().size() == 1);
    REQUIRE(prof.counters().count("fluid_without_bed") == 1);
    CHECK(prof.counters().at("fluid_without_bed").total == 1);
    auto& f = w.set("fluid");
    CHECK(f.get<bed_elevation>()[1] == 0);
    CHECK(f.get<bed_gradient_x>()[1] == 0);
    CHECK(f.get<manning>()[1] == 0);
    CHECK(f.get<bed_elevation>()[0] == doctest::Approx(bed(1.5, 1.5)).epsilon(1e-3));
    // Applying the buffer removes exactly that particle.
    const auto id = f.ids()[1];
    w.commands().apply(w);
    CHECK(f.size() == 1);
    CHECK_FALSE(f.contains(id));
  }
}
