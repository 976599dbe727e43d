// Proves that the gradients system (scheme.md §9.4, §10) gives corrected gradients of linear u, v, d that are
// exact to round-off on jittered 2-D and 1-D lattices (Appendix A.2), that α is the gather sum
// −Σ m_j r W'(r, h_i), that the results are bit-identical under every backend and thread count, and that they
// are the same bits whether or not the fluid set stores the correction matrix (kept only for output), which
// is written where the column exists.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "solver_test_world.hpp"
#include "systems/gradients/gradients.hpp"
#include "systems/kernels/kernels.hpp"

using namespace swsph;
using namespace swsph::components;

namespace {

constexpr real spacing = real(0.1);

double fu(double x, double y) { return 1 + 2 * x - y; }
double fv(double x, double y) { return -3 + 0.5 * x + 4 * y; }
double fd(double x, double y) { return 2 + 0.1 * x + 0.2 * y; }

/// A jittered lattice (±20 % of Δ per coordinate) with the linear fields, ρ = ρw·d, m = ρ·Δ^dim, h = 1.2Δ.
/// `interior` marks particles ≥ 3Δ from the lattice edges.
void make_world(engine::world& w, int dim, std::vector<bool>& interior, unsigned seed, bool store_l = true) {
  systems::solver_settings st;
  st.dim = dim;
  test::put_settings(w, st);
  const int nx = dim == 2 ? 20 : 60, ny = dim == 2 ? 20 : 1;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jit(-0.2, 0.2);
  auto& f = test::add_fluid(w, std::size_t(nx) * ny, store_l);
  auto x = f.get<position_x>(), y = f.get<position_y>(), u = f.get<velocity_x>(), v = f.get<velocity_y>();
  auto d = f.get<depth>(), rho = f.get<density>(), m = f.get<mass>(), mref = f.get<reference_mass>();
  auto h = f.get<smoothing_length>(), h0 = f.get<reference_smoothing_length>();
  interior.clear();
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::size_t k = std::size_t(j) * nx + i;
      x[k] = static_cast<real>(spacing * (i + jit(rng)));
      y[k] = dim == 2 ? static_cast<real>(spacing * (j + jit(rng))) : real(0);
      u[k] = static_cast<real>(fu(x[k], y[k]));
      v[k] = static_cast<real>(fv(x[k], y[k]));
      d[k] = static_cast<real>(fd(x[k], y[k]));
      rho[k] = st.water_density * d[k];
      m[k] = mref[k] = rho[k] * (dim == 2 ? spacing * spacing : spacing);
      h[k] = h0[k] = st.h_over_dx * spacing;
      interior.push_back(i >= 3 && i < nx - 3 && (dim == 1 || (j >= 3 && j < ny - 3)));
    }
}

void run(engine::world& w, engine::backend_kind b, int threads) {
  engine::pipeline p;
  test::add_search(p, w.get<systems::solver_settings>(systems::settings_resource), false, false);
  p.emplace<systems::gradients>(false);
  test::run_pipeline(w, p, b, threads);
}

void check(int dim) {
  // Tolerances: gradients exact to 1e-9 absolute (fields of slope O(1), so relative too) at interior
  // particles [float: 1e-3]; edge particles (one-sided neighbourhoods, still invertible M) are printed and
  // checked at 1e-7 [1e-2]. α vs the brute-force sum in the test: 1e-12 relative [1e-5].
  const bool dbl = sizeof(real) == 8;
  const double tol_in = dbl ? 1e-9 : 1e-3, tol_edge = dbl ? 1e-7 : 1e-2, tol_alpha = dbl ? 1e-12 : 1e-5;
  std::vector<real> ref;
  for (auto [backend, threads] : test::all_runs())
    for (bool store_l : {true, false}) {
      CAPTURE(engine::backend_name(backend));
      CAPTURE(threads);
      CAPTURE(store_l);
      engine::world w;
      std::vector<bool> interior;
      make_world(w, dim, interior, 31 + dim, store_l);
      run(w, backend, threads);
      auto& f = w.set("fluid");
      REQUIRE(f.has(correction_matrix::label) == store_l);
      if (store_l) {
        // Written where stored: on a lattice jittered by ±20 % of Δ, L is near the identity in its used
        // block.
        const auto L = f.get<correction_matrix>();
        for (std::size_t i = 0; i < f.size(); ++i) {
          if (!interior[i]) continue;
          CHECK(L[i](0, 0) > 0.5);
          CHECK(L[i](0, 0) < 2.0);
          if (dim == 2) CHECK(std::abs(L[i](0, 1)) < 0.5);
        }
      }
      auto x = f.get<position_x>(), y = f.get<position_y>(), m = f.get<mass>(), h = f.get<smoothing_length>();
      auto gdx = f.get<grad_depth_x>(), gdy = f.get<grad_depth_y>(), gux = f.get<grad_u_x>(),
           guy = f.get<grad_u_y>();
      auto gvx = f.get<grad_v_x>(), gvy = f.get<grad_v_y>();
      auto al = f.get<alpha>();
      // Exact gradients (y components 0 in 1-D).
      const double ex[6] = {2, dim == 2 ? -1.0 : 0.0, 0.5, dim == 2 ? 4.0 : 0.0, 0.1, dim == 2 ? 0.2 : 0.0};
      double err_in = 0, err_edge = 0, err_alpha = 0;
      const systems::cubic_spline k;
      for (std::size_t i = 0; i < f.size(); ++i) {
        const double g[6] = {gux[i], guy[i], gvx[i], gvy[i], gdx[i], gdy[i]};
        double e = 0;
        for (int c = 0; c < 6; ++c) e = std::max(e, std::abs(g[c] - ex[c]));
        (interior[i] ? err_in : err_edge) = std::max(interior[i] ? err_in : err_edge, e);
        double a = 0;
        for (std::size_t j = 0; j < f.size(); ++j) {
          const double dx = x[i] - x[j], dy = y[i] - y[j], r = std::sqrt(dx * dx + dy * dy);
          if (j == i || r >= 2 * h[i]) continue;
          a -= m[j] * r * k.dw(static_cast<real>(r), h[i], dim);
        }
        err_alpha = std::max(err_alpha, std::abs(al[i] - a) / a);
      }
      MESSAGE(dim << "-D jittered lattice: max gradient error interior " << err_in << ", edge " << err_edge
                  << "; alpha rel err " << err_alpha);
      CHECK(err_in < tol_in);
      CHECK(err_edge < tol_edge);
      CHECK(err_alpha < tol_alpha);
      if (dim == 1) {
        for (std::size_t i = 0; i < f.size(); ++i) {
          CHECK(guy[i] == 0);
          CHECK(gvy[i] == 0);
          CHECK(gdy[i] == 0);
        }
      }
      std::vector<real> now;
      for (auto s : {gdx, gdy, gux, guy, gvx, gvy, al}) now.insert(now.end(), s.begin(), s.end());
      if (ref.empty())
        ref = now;
      else
        CHECK(now == ref);
    }
}

}  // namespace

TEST_CASE("2-D jittered lattice: corrected gradients of linear fields are exact") { check(2); }

TEST_CASE("1-D jittered lattice: corrected gradients of linear fields are exact") { check(1); }
