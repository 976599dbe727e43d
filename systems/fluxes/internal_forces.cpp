/// \file internal_forces.cpp
/// The generic pair loop of the momentum and continuity equations (scheme.md §11).

#include "systems/fluxes/internal_forces.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "components/neighbours.hpp"
#include "components/particle.hpp"
#include "components/shallow_water.hpp"
#include "engine/neighbour_list.hpp"
#include "engine/scratch.hpp"
#include "engine/simd.hpp"
#include "engine/step_context.hpp"
#include "systems/boundaries/buffer_view.hpp"
#include "systems/boundaries/virtual_images.hpp"
#include "systems/depth_newton/smoothing_length_cap.hpp"
#include "systems/fluxes/stabilisers.hpp"
#include "systems/solver/solver_settings.hpp"

namespace swsph::systems {

using namespace components;
namespace stdx = engine::stdx;

void internal_forces::declare(engine::access& a) const {
  a.read<position_x>("fluid").read<position_y>("fluid").read<velocity_x>("fluid").read<velocity_y>("fluid");
  a.read<mass>("fluid").read<density>("fluid").read<depth>("fluid").read<smoothing_length>("fluid");
  a.read<alpha>("fluid").read<reference_mass>("fluid").read<reference_smoothing_length>("fluid");
  a.read<reference_depth>("fluid");
  a.read<grad_depth_x>("fluid").read<grad_depth_y>("fluid").read<grad_u_x>("fluid").read<grad_u_y>("fluid");
  a.read<grad_v_x>("fluid").read<grad_v_y>("fluid");
  a.read_resource(neighbours::fluid_fluid).read_resource(settings_resource);
  a.write<accel_x>("fluid").write<accel_y>("fluid").write<continuity_rate>("fluid");
  if (walls_) {
    declare_virtual_reads(a);
    // On a bed the images follow the bed along the wall (systems/boundaries/virtual_images.hpp).
    if (bed_) a.read<bed_gradient_x>("fluid").read<bed_gradient_y>("fluid");
  }
  if (open_) declare_buffer_reads(a);
  if (surface_) {
    a.read<grad_surface_x>("fluid").read<grad_surface_y>("fluid");
    a.read<bed_gradient_x>("fluid").read<bed_gradient_y>("fluid");
  }
  a.write_resource(engine::scratch_resource);
}

void internal_forces::attach(engine::world& w) {
  if (!w.has(engine::scratch_resource)) w.emplace<engine::scratch>(engine::scratch_resource);
}

namespace {

/// α as used in 1/Ω = d_m ρ/α. Ω = 1 (α = d_m ρ) where the grad-h correction does not apply: a non-positive
/// α (the super-Gaussian's negative lobe; scheme.md §9.5 [rec]) or a particle whose h sits at the cap
/// (h no longer follows h(ρ), so ∂h/∂ρ = 0 — without this, two isolated thin particles close together get
/// 1/Ω ~ 10² and are shot apart).
/// For a lane-width block of particles (the per-row factors below).
SWSPH_SIMD_INLINE engine::vreal safe_alpha(const engine::vreal& a, const engine::vreal& rho, real dm,
                                           const engine::vmask& capped) {
  return engine::select(a > real(1e-6) * dm * rho && !capped, a, engine::vreal(dm * rho));
}

struct fluid_view {
  std::span<const real> x, y, u, v, m, rho, d, h, al, mref, h0, gdx, gdy, gux, guy, gvx, gvy;
  std::span<const real> gbx, gby;  ///< bed gradient (empty: images mirror the depth)
};

/// With `Split`, also the pressure part of the same sums (every pair's coefficients with both velocities set
/// to 0: the stabiliser's value at rest) into sx, sy, for the surface-gradient pressure (header).
template <class Kernel, class Stab, bool Muscl, bool Split>
void force_loop(engine::parallel& par, const fluid_view& f, const engine::neighbour_list& ff,
                const engine::neighbour_list* fv, const virtual_view& vv, const buffer_view& bv,
                const solver_settings& st,
                std::span<const real> wave, std::span<const real> pcoef, std::span<const real> vol,
                std::span<real> ax, std::span<real> ay,
                std::span<real> D, std::span<real> sx, std::span<real> sy, std::size_t owned) {
  const Kernel kern;
  const Stab stab;
  const int dim = st.dim;
  const real kappa = Kernel::support;
  const flux_constants k{st.gravity, st.water_density, st.epsilon * st.epsilon, st.viscosity_alpha,
                         st.riemann_pair_weight};
  const real image_factor = 2 * st.h_over_dx;
  const real kappa2 = kappa * kappa;
  const std::uint32_t* index = ff.index.data();
  // Rows shared out by their pairs (a row costs its list's entries and about one block more).
  const std::span<const std::uint32_t> pairs_before(ff.offset.data(), owned + 1);
  engine::parallel_for_by_cost(par, owned, pairs_before, engine::lanes, [&](std::size_t i) SWSPH_SIMD_FLATTEN {
    using engine::vreal;
    using engine::select;
    const real hi = f.h[i], reach_i2 = kappa * kappa * hi * hi;
    const real ih_i = real(1) / hi;
    const real pi_i = pcoef[i];
    const real ci = Stab::reads_c_bar ? wave[i] : real(0);  // (no wave column otherwise)
    // Fluid neighbours, one lane-width block at a time (engine/simd.hpp): the padding lanes are i itself,
    // which r² > 10⁻¹⁸ masks out like a coincident particle.
    vreal vax = 0, vay = 0, vD = 0, vsx = 0, vsy = 0;
    const vreal xi = f.x[i], yi = f.y[i], ui = f.u[i], vi = f.v[i], di = f.d[i];
    const auto self = static_cast<std::uint32_t>(i);
    const std::uint32_t end = ff.offset[i + 1];
    for (std::uint32_t e = ff.offset[i]; e < end; e += static_cast<std::uint32_t>(engine::lanes)) {
      const auto b = engine::block_at(index, e, end, self);
      const vreal dx = xi - engine::gather(f.x, b), dy = yi - engine::gather(f.y, b);
      const vreal r2 = dx * dx + dy * dy;
      const vreal hj = engine::gather(f.h, b);
      const auto in_i = r2 < reach_i2, in_j = r2 < kappa2 * hj * hj;
      const auto pair = (in_i || in_j) && r2 > real(1e-18);
      if (stdx::none_of(pair)) continue;
      const vreal r = sqrt(r2);
      const vreal dwi = select(in_i, Kernel::dw_inv(r, vreal(ih_i), dim), vreal(0));
      const vreal dwj = select(in_j, Kernel::dw_inv(r, real(1) / hj, dim), vreal(0));
      const vreal uj = engine::gather(f.u, b), vj = engine::gather(f.v, b), dj = engine::gather(f.d, b);
      pair_state_t<vreal> s;
      s.r = r;
      const vreal ir = real(1) / r;  // one division for e_ij
      s.ex = dx * ir;
      s.ey = dy * ir;
      if constexpr (Muscl) {
        auto proj = [&](std::span<const real> gx, std::span<const real> gy, real gxi, real gyi, vreal& pi_, vreal& pj_) {
          pi_ = gxi * dx + gyi * dy;
          pj_ = engine::gather(gx, b) * dx + engine::gather(gy, b) * dy;
        };
        vreal p_i, p_j;
        proj(f.gux, f.guy, f.gux[i], f.guy[i], p_i, p_j);
        muscl(ui, uj, p_i, p_j, s.ulx, s.urx);
        proj(f.gvx, f.gvy, f.gvx[i], f.gvy[i], p_i, p_j);
        muscl(vi, vj, p_i, p_j, s.uly, s.ury);
        proj(f.gdx, f.gdy, f.gdx[i], f.gdy[i], p_i, p_j);
        muscl(di, dj, p_i, p_j, s.dl, s.dr);
      } else {
        s.ulx = uj;
        s.uly = vj;
        s.urx = ui;
        s.ury = vi;
        s.dl = dj;
        s.dr = di;
      }
      const vreal mj = engine::gather(f.m, b);
      s.rho_i = f.rho[i];
      s.rho_j = engine::gather(f.rho, b);  // gathered only where the stabiliser reads it (not Riemann)
      s.p_i = pi_i;
      s.p_j = engine::gather(pcoef, b);
      if constexpr (Stab::reads_c_bar) s.c_bar = engine::vmax(vreal(ci), engine::gather(wave, b));
      else s.c_bar = 0;
      s.h_bar = real(0.5) * (hi + hj);
      const auto c = stab(s, k);
      const vreal coef = mj * (c.ci * dwi + c.cj * dwj);
      stdx::where(pair, vax) -= coef * s.ex;
      stdx::where(pair, vay) -= coef * s.ey;
      if constexpr (Split) {
        // The part the balanced form replaces: the whole pair term less its dissipation with the two halves'
        // coefficients' geometric mean, (c − c⁰)_g = sign · √((c_i − c⁰_i)(c_j − c⁰_j)) for both (header).
        const auto c0 = stab(at_rest(s), k);
        const vreal qi = c.ci - c0.ci, qj = c.cj - c0.cj, qq = qi * qj;
        const vreal g = select(qq > vreal(0), sqrt(select(qq > vreal(0), qq, vreal(1))), vreal(0));
        const vreal q = select(qi < vreal(0), -g, g);
        const vreal coef_r = coef - mj * q * (dwi + dwj);
        stdx::where(pair, vsx) -= coef_r * s.ex;
        stdx::where(pair, vsy) -= coef_r * s.ey;
      }
      stdx::where(pair, vD) += engine::gather(vol, b) * ((ui - uj) * s.ex + (vi - vj) * s.ey) * dwi;
    }
    real axi = stdx::reduce(vax), ayi = stdx::reduce(vay), Di = stdx::reduce(vD);
    real sxi = 0, syi = 0;
    if constexpr (Split) {
      sxi = stdx::reduce(vsx);
      syi = stdx::reduce(vsy);
    }
    // A one-way source (mirror image or buffer particle): kernel h_i for both halves, no reconstruction,
    // its own state as the left state (scheme.md §11.4, §11.5).
    auto one_way = [&](real dx, real dy, real ms, real us, real vs, real ds, real rhos, real ps, real cs, real hs) {
      const real r2 = dx * dx + dy * dy;
      if (r2 >= reach_i2 || r2 <= real(1e-18)) return;
      const real r = std::sqrt(r2);
      const real dw = kern.dw(r, hi, dim);
      pair_state s;
      s.r = r;
      const real ir = real(1) / r;  // as for the fluid pairs
      s.ex = dx * ir;
      s.ey = dy * ir;
      s.ulx = us;
      s.uly = vs;
      s.urx = f.u[i];
      s.ury = f.v[i];
      s.dl = ds;
      s.dr = f.d[i];
      s.rho_i = f.rho[i];
      s.rho_j = rhos;
      s.p_i = pi_i;
      s.p_j = ps;
      s.c_bar = std::max(ci, cs);
      s.h_bar = real(0.5) * (hi + hs);
      const auto c = stab(s, k);
      const real coef = ms * (c.ci + c.cj) * dw;
      axi -= coef * s.ex;
      ayi -= coef * s.ey;
      if constexpr (Split) {
        const auto c0 = stab(at_rest(s), k);
        const real coef0 = ms * (c0.ci + c0.cj) * dw;
        sxi -= coef0 * s.ex;
        syi -= coef0 * s.ey;
      }
      Di += ms / rhos * ((f.u[i] - us) * s.ex + (f.v[i] - vs) * s.ey) * dw;
    };
    if (fv) {
      // Images carry the particle's Ω and wave speed, and its depth and density times s_k (1 on a flat
      // bed): 1/(Ωρ²) scales by 1/s_k², so P/ρ² stays g/(2ρ_w Ω) as for the particle.
      image_source src{f.x[i], f.y[i], f.u[i], f.v[i], hi, f.h0[i], f.mref[i]};
      if (!f.gbx.empty() && f.d[i] > 0) {
        src.slope_x = f.gbx[i] / f.d[i];
        src.slope_y = f.gby[i] / f.d[i];
      }
      for_each_image(vv, *fv, i, src, image_factor, [&](const mirror_image& im) {
        one_way(f.x[i] - im.x, f.y[i] - im.y, im.mass, im.u, im.v, f.d[i] * im.scale, f.rho[i] * im.scale,
                pi_i / (im.scale * im.scale), ci, hi);
      });
    }
    if (bv.list)
      for (auto o : bv.list->of(i)) {
        // Buffer particles: Ω_o = 1, so 1/(Ω ρ²) = 1/ρ_o².
        const real rho_o = k.rho_w * bv.d[o];
        const real c_o = Stab::reads_c_bar ? std::sqrt(k.g * bv.d[o]) + std::sqrt(bv.u[o] * bv.u[o] + bv.v[o] * bv.v[o])
                                           : real(0);
        one_way(f.x[i] - bv.x[o], f.y[i] - bv.y[o], bv.m[o], bv.u[o], bv.v[o], bv.d[o], rho_o,
                1 / (rho_o * rho_o), c_o, bv.h[o]);
      }
    ax[i] = axi;
    ay[i] = dim == 2 ? ayi : real(0);
    D[i] = Di;
    if constexpr (Split) {
      sx[i] = sxi;
      sy[i] = dim == 2 ? syi : real(0);
    }
  });
}

}  // namespace

void internal_forces::run(engine::step_context& ctx) {
  const auto& st = ctx.read_resource<solver_settings>(settings_resource);
  fluid_view f{ctx.read<position_x>("fluid"),    ctx.read<position_y>("fluid"),
                     ctx.read<velocity_x>("fluid"),    ctx.read<velocity_y>("fluid"),
                     ctx.read<mass>("fluid"),          ctx.read<density>("fluid"),
                     ctx.read<depth>("fluid"),         ctx.read<smoothing_length>("fluid"),
                     ctx.read<alpha>("fluid"),         ctx.read<reference_mass>("fluid"),
                     ctx.read<reference_smoothing_length>("fluid"),
                     ctx.read<grad_depth_x>("fluid"),  ctx.read<grad_depth_y>("fluid"),
                     ctx.read<grad_u_x>("fluid"),      ctx.read<grad_u_y>("fluid"),
                     ctx.read<grad_v_x>("fluid"),      ctx.read<grad_v_y>("fluid"), {}, {}};
  if (walls_ && bed_) {
    f.gbx = ctx.read<bed_gradient_x>("fluid");
    f.gby = ctx.read<bed_gradient_y>("fluid");
  }
  const auto& ff = ctx.read_resource<engine::neighbour_list>(neighbours::fluid_fluid);
  const engine::neighbour_list* fv = nullptr;
  virtual_view vv;
  if (walls_) {
    fv = &ctx.read_resource<engine::neighbour_list>(neighbours::fluid_virtual);
    vv = read_virtual(ctx);
  }
  buffer_view bv;
  if (open_) bv = read_buffer(ctx);
  auto ax = ctx.write<accel_x>("fluid");  // a_int; bed_sources adds the bed terms in place
  auto ay = ctx.write<accel_y>("fluid");
  auto D = ctx.write<continuity_rate>("fluid");
  // Per-particle factors, once per step instead of once per pair: c + |u| (for the stabilisers that read c̄;
  // two square roots a particle, 1 % of the DBDB step, that the Riemann solver does not need), 1/(Ω ρ²) =
  // d_m/(α ρ) and m/ρ, for every row (halo rows are neighbours too); the pair loop computes the owned rows.
  const std::size_t n = f.x.size(), owned = ctx.owned("fluid");
  auto& pool = ctx.write_resource<engine::scratch>(engine::scratch_resource);
  engine::scratch_vector<real> wave_buf(&pool, 0), pcoef_buf(&pool, 1), vol_buf(&pool, 2);
  auto& wave = wave_buf.v;
  auto& pcoef = pcoef_buf.v;
  auto& vol = vol_buf.v;
  const stabiliser_kind stabiliser = choice_ ? choice_->stabiliser : st.stabiliser;
  static_assert(lax_friedrichs::reads_c_bar && artificial_viscosity::reads_c_bar && !riemann_two_shocks::reads_c_bar &&
                !no_stabiliser::reads_c_bar);
  const bool need_wave = stabiliser == stabiliser_kind::lax_friedrichs ||
                         stabiliser == stabiliser_kind::artificial_viscosity;
  if (need_wave) wave.resize(n);
  pcoef.resize(n);
  vol.resize(n);
  // A particle is bounded (∂h/∂ρ = 0) where depth_newton held its h below the law's h(ρ): at the minimum-depth
  // cap or the growth bound (smoothing_length_cap.hpp); at the cap itself also when h(ρ) lies just below it.
  const real dm = static_cast<real>(st.dim), near = 1 - real(1e-6);
  const auto d0 = ctx.read<reference_depth>("fluid");
  // Lane-width blocks of rows (engine/simd.hpp): the same operations as row by row, so the same bits.
  engine::parallel_for_row_blocks(ctx.par(), n, [&](std::size_t i0, std::size_t count) {
    using engine::vreal;
    auto load = [&](std::span<const real> c) { return engine::load_rows(c.data(), i0, count); };
    if (need_wave) {
      const vreal u = load(f.u), v = load(f.v);
      engine::store_rows(sqrt(st.gravity * load(f.d)) + sqrt(u * u + v * v), wave.data(), i0, count);
    }
    const vreal hi = load(f.h), h0 = load(f.h0), d0i = load(d0), rho = load(f.rho);
    const auto bounded =
        hi >= near * smoothing_length_cap_of(st, h0, d0i) ||
        hi < near * law_smoothing_length_of(st.dim, h0, vreal(st.water_density * d0i), rho);
    engine::store_rows(dm / (safe_alpha(load(f.al), rho, dm, bounded) * rho), pcoef.data(), i0, count);
    // V_j = m_j/ρ_j of the continuity sum: the pair loop's division, once per row.
    engine::store_rows(load(f.m) / rho, vol.data(), i0, count);
  });
  // Nothing reads the reconstruction without a stabiliser, so MUSCL is skipped there.
  const bool muscl = (choice_ ? choice_->muscl : st.muscl) && stabiliser != stabiliser_kind::none;
  // With the surface-gradient pressure the loop also sums A − D, the part the balanced form replaces (slots 3-4, owned rows).
  engine::scratch_vector<real> sx_buf(&pool, 3), sy_buf(&pool, 4);
  if (surface_) {
    sx_buf.v.resize(owned);
    sy_buf.v.resize(owned);
  }
  std::span<real> sx(sx_buf.v), sy(sy_buf.v);
  with_kernel(st.kernel, [&](auto kern) {
    using K = decltype(kern);
    auto go = [&](auto stab) {
      // The two run-time switches as compile-time ones (std::bool_constant arguments).
      auto loop = [&](auto use_muscl, auto split) {
        force_loop<K, decltype(stab), decltype(use_muscl)::value, decltype(split)::value>(
            ctx.par(), f, ff, fv, vv, bv, st, wave, pcoef, vol, ax, ay, D, sx, sy, owned);
      };
      auto with_split = [&](auto use_muscl) {
        if (surface_) loop(use_muscl, std::true_type{});
        else loop(use_muscl, std::false_type{});
      };
      if (muscl) with_split(std::true_type{});
      else with_split(std::false_type{});
    };
    switch (stabiliser) {
      case stabiliser_kind::artificial_viscosity: go(artificial_viscosity{}); break;
      case stabiliser_kind::lax_friedrichs: go(lax_friedrichs{}); break;
      case stabiliser_kind::riemann: go(riemann_two_shocks{}); break;
      case stabiliser_kind::none: go(no_stabiliser{}); break;
    }
  });
  if (surface_) {
    // a_int −= w (A − D + g(∇̃η − ∇b)): the symmetric pair terms less their dissipation replaced by −g(∇̃η − ∇b), weight
    // w = 1/(1 + (S/s0)²), S the steepest |∇̃η| over the particle and its support (header).
    auto gsx = ctx.read<grad_surface_x>("fluid");
    auto gsy = ctx.read<grad_surface_y>("fluid");
    auto gbx = ctx.read<bed_gradient_x>("fluid");
    auto gby = ctx.read<bed_gradient_y>("fluid");
    const real g = st.gravity, inv_s0 = real(1) / st.surface_gradient_slope;
    const real kappa2 = st.support * st.support;
    const bool two_d = st.dim == 2;
    engine::parallel_for(ctx.par(), owned, [&](std::size_t i) {
      auto slope2 = [&](std::size_t j) { return gsx[j] * gsx[j] + (two_d ? gsy[j] * gsy[j] : real(0)); };
      // The list's pairs within the true radius κ max(h_i, h_j) only (not its skin): the same set on any
      // rank count, and the maximum does not depend on the order.
      real s2 = slope2(i);
      for (const auto j : ff.of(i)) {
        const real dx = f.x[i] - f.x[j], dy = f.y[i] - f.y[j], hm = std::max(f.h[i], f.h[j]);
        if (dx * dx + dy * dy < kappa2 * hm * hm) s2 = std::max(s2, slope2(j));
      }
      const real w = real(1) / (1 + s2 * inv_s0 * inv_s0);
      ax[i] -= w * (sx[i] + g * (gsx[i] - gbx[i]));
      if (two_d) ay[i] -= w * (sy[i] + g * (gsy[i] - gby[i]));
    });
  }
}

std::string internal_forces::detail() const {
  const std::string pressure = surface_ ? "surface-gradient pressure" : "";
  if (!choice_) return pressure;
  const bool muscl = choice_->muscl && choice_->stabiliser != stabiliser_kind::none;
  return "stabiliser " + std::string(stabiliser_name(choice_->stabiliser)) + (muscl ? " + MUSCL" : "") +
         (surface_ ? ", " + pressure : "");
}

}  // namespace swsph::systems
