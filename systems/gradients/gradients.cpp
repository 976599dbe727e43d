/// \file gradients.cpp
/// α, correction matrix and corrected gradients (scheme.md §9.4, §10).

#include "systems/gradients/gradients.hpp"

#include <cmath>

#include "components/neighbours.hpp"
#include "components/particle.hpp"
#include "components/shallow_water.hpp"
#include "engine/neighbour_list.hpp"
#include "engine/scratch.hpp"
#include "engine/simd.hpp"
#include "engine/step_context.hpp"
#include "systems/boundaries/buffer_view.hpp"
#include "systems/boundaries/virtual_images.hpp"
#include "systems/solver/correction.hpp"
#include "systems/solver/solver_settings.hpp"

namespace swsph::systems {

using namespace components;
namespace stdx = engine::stdx;

void gradients::declare(engine::access& a) const {
  a.read<position_x>("fluid").read<position_y>("fluid").read<mass>("fluid").read<density>("fluid");
  a.read<depth>("fluid").read<smoothing_length>("fluid").read<velocity_x>("fluid").read<velocity_y>("fluid");
  a.read<reference_mass>("fluid").read<reference_smoothing_length>("fluid");
  a.read_resource(neighbours::fluid_fluid).read_resource(settings_resource);
  a.write<alpha>("fluid").write<correction_matrix>("fluid");
  a.write<grad_depth_x>("fluid").write<grad_depth_y>("fluid").write<grad_u_x>("fluid").write<grad_u_y>("fluid");
  a.write<grad_v_x>("fluid").write<grad_v_y>("fluid");
  if (walls_) {
    declare_virtual_reads(a);
    // On a bed the images follow the bed along the wall (systems/boundaries/virtual_images.hpp).
    if (bed_) a.read<bed_gradient_x>("fluid").read<bed_gradient_y>("fluid");
  }
  if (open_) declare_buffer_reads(a);
  if (surface_) {
    a.read<bed_elevation>("fluid").read<bed_gradient_x>("fluid").read<bed_gradient_y>("fluid");
    a.write<grad_surface_x>("fluid").write<grad_surface_y>("fluid");
  }
  a.write_resource(engine::scratch_resource);
}

void gradients::attach(engine::world& w) {
  if (!w.has(engine::scratch_resource)) w.emplace<engine::scratch>(engine::scratch_resource);
}

void gradients::run(engine::step_context& ctx) {
  const auto& st = ctx.read_resource<solver_settings>(settings_resource);
  auto x = ctx.read<position_x>("fluid");
  auto y = ctx.read<position_y>("fluid");
  auto m = ctx.read<mass>("fluid");
  auto rho = ctx.read<density>("fluid");
  auto d = ctx.read<depth>("fluid");
  auto h = ctx.read<smoothing_length>("fluid");
  auto u = ctx.read<velocity_x>("fluid");
  auto v = ctx.read<velocity_y>("fluid");
  auto mref = ctx.read<reference_mass>("fluid");
  auto h0 = ctx.read<reference_smoothing_length>("fluid");
  const auto& ff = ctx.read_resource<engine::neighbour_list>(neighbours::fluid_fluid);
  auto al = ctx.write<alpha>("fluid");
  // L is stored only where an output writes it (simulation.hpp, stores_correction_matrix); each L_i is
  // applied below as soon as it is computed.
  std::span<matrix2> L;
  if (ctx.has_column("fluid", correction_matrix::label)) L = ctx.write<correction_matrix>("fluid");
  auto gdx = ctx.write<grad_depth_x>("fluid");
  auto gdy = ctx.write<grad_depth_y>("fluid");
  auto gux = ctx.write<grad_u_x>("fluid");
  auto guy = ctx.write<grad_u_y>("fluid");
  auto gvx = ctx.write<grad_v_x>("fluid");
  auto gvy = ctx.write<grad_v_y>("fluid");
  const engine::neighbour_list* fv = nullptr;
  virtual_view vv;
  std::span<const real> gbx, gby;  // the bed gradient, where images follow the bed along the wall
  if (walls_) {
    fv = &ctx.read_resource<engine::neighbour_list>(neighbours::fluid_virtual);
    vv = read_virtual(ctx);
    if (bed_) {
      gbx = ctx.read<bed_gradient_x>("fluid");
      gby = ctx.read<bed_gradient_y>("fluid");
    }
  }
  buffer_view bv;
  if (open_) bv = read_buffer(ctx);
  std::span<const real> bed;  // the bed at the fluid particles (surface gradient only)
  std::span<const real> bgx, bgy;  // the bed gradient: the surface slope of a particle without a support
  std::span<real> gsx, gsy;
  if (surface_) {
    bed = ctx.read<bed_elevation>("fluid");
    bgx = ctx.read<bed_gradient_x>("fluid");
    bgy = ctx.read<bed_gradient_y>("fluid");
    gsx = ctx.write<grad_surface_x>("fluid");
    gsy = ctx.write<grad_surface_y>("fluid");
  }
  const real rho_w = st.water_density;
  const int dim = st.dim;
  const real image_factor = 2 * st.h_over_dx;
  const std::uint32_t* index = ff.index.data();
  // V_j = m_j/ρ_j of every row (halo rows are neighbours too), once per row instead of once per pair: the
  // same division, so the same bits.
  auto& pool = ctx.write_resource<engine::scratch>(engine::scratch_resource);
  engine::scratch_vector<real> vol_buf(&pool, 2);
  auto& vol = vol_buf.v;
  vol.resize(x.size());
  engine::parallel_for(ctx.par(), x.size(), [&](std::size_t i) { vol[i] = m[i] / rho[i]; });
  const std::span<const real> V(vol);
  with_kernel(st.kernel, [&](auto kern) {
    const real kappa = decltype(kern)::support;
    // Owned rows (halo rows are neighbours), shared out by their pairs (internal_forces).
    const std::size_t owned = ctx.owned("fluid");
    const std::span<const std::uint32_t> pairs_before(ff.offset.data(), owned + 1);
    engine::parallel_for_by_cost(ctx.par(), owned, pairs_before, engine::lanes, [&](std::size_t i) {
      const real reach2 = kappa * kappa * h[i] * h[i];
      matrix2 M = matrix2::Zero();
      real a = 0, sd[2] = {0, 0}, su[2] = {0, 0}, sv[2] = {0, 0}, sb[2] = {0, 0};
      // A buffer particle's share of α, L, the three gradient sums and, with the surface gradient, of the bed's
      // part Σ V_o (b_o − b_i) ∇W, with the bed at the buffer particle b_o = b_i + ∇b_i · (x_o − x_i) (header).
      auto add = [&](real dx, real dy, real mj, real Vj, real dj, real uj, real vj) {
        const real r2 = dx * dx + dy * dy;
        if (r2 >= reach2 || r2 <= real(1e-18)) return;
        const real r = std::sqrt(r2);
        const real dw = kern.dw(r, h[i], dim);
        a -= mj * r * dw;
        const real dwr = dw / r, wx = dwr * dx, wy = dwr * dy;  // as for the fluid pairs
        M(0, 0) -= Vj * wx * dx;
        M(0, 1) -= Vj * wx * dy;
        M(1, 0) -= Vj * wy * dx;
        M(1, 1) -= Vj * wy * dy;
        const real ddd = Vj * (dj - d[i]), ddu = Vj * (uj - u[i]), ddv = Vj * (vj - v[i]);
        sd[0] += ddd * wx;
        sd[1] += ddd * wy;
        su[0] += ddu * wx;
        su[1] += ddu * wy;
        sv[0] += ddv * wx;
        sv[1] += ddv * wy;
        if (surface_) {
          const real ddb = -Vj * (bgx[i] * dx + (dim == 2 ? bgy[i] * dy : real(0)));
          sb[0] += ddb * wx;
          sb[1] += ddb * wy;
        }
      };
      {
        // Fluid neighbours in lane-width blocks (engine/simd.hpp); padding lanes are i itself (r = 0, masked).
        using engine::vreal;
        const vreal xi = x[i], yi = y[i], di = d[i], ui = u[i], vi = v[i], ih = real(1) / h[i];
        vreal va = 0, m00 = 0, m01 = 0, m10 = 0, m11 = 0, sdx = 0, sdy = 0, sux = 0, suy = 0, svx = 0, svy = 0;
        vreal sbx = 0, sby = 0;  // Σ V_j (b_j − b_i) ∇W (surface gradient only)
        const vreal bi = surface_ ? bed[i] : real(0);
        const auto self = static_cast<std::uint32_t>(i);
        const std::uint32_t end = ff.offset[i + 1];
        for (std::uint32_t e = ff.offset[i]; e < end; e += static_cast<std::uint32_t>(engine::lanes)) {
          const auto b = engine::block_at(index, e, end, self);
          const vreal dx = xi - engine::gather(x, b), dy = yi - engine::gather(y, b);
          const vreal r2 = dx * dx + dy * dy;
          const auto in = r2 < reach2 && r2 > real(1e-18);
          if (stdx::none_of(in)) continue;
          const vreal r = sqrt(r2);
          const vreal dw = decltype(kern)::dw_inv(r, ih, dim);
          const vreal mj = engine::gather(m, b), Vj = engine::gather(V, b);
          stdx::where(in, va) -= mj * r * dw;
          const vreal dwr = dw / r, wx = dwr * dx, wy = dwr * dy;  // one division for both
          stdx::where(in, m00) -= Vj * wx * dx;
          stdx::where(in, m01) -= Vj * wx * dy;
          stdx::where(in, m10) -= Vj * wy * dx;
          stdx::where(in, m11) -= Vj * wy * dy;
          const vreal ddd = Vj * (engine::gather(d, b) - di), ddu = Vj * (engine::gather(u, b) - ui),
                      ddv = Vj * (engine::gather(v, b) - vi);
          stdx::where(in, sdx) += ddd * wx;
          stdx::where(in, sdy) += ddd * wy;
          stdx::where(in, sux) += ddu * wx;
          stdx::where(in, suy) += ddu * wy;
          stdx::where(in, svx) += ddv * wx;
          stdx::where(in, svy) += ddv * wy;
          if (surface_) {
            const vreal ddb = Vj * (engine::gather(bed, b) - bi);
            stdx::where(in, sbx) += ddb * wx;
            stdx::where(in, sby) += ddb * wy;
          }
        }
        a = stdx::reduce(va);
        M(0, 0) = stdx::reduce(m00);
        M(0, 1) = stdx::reduce(m01);
        M(1, 0) = stdx::reduce(m10);
        M(1, 1) = stdx::reduce(m11);
        sd[0] = stdx::reduce(sdx);
        sd[1] = stdx::reduce(sdy);
        su[0] = stdx::reduce(sux);
        su[1] = stdx::reduce(suy);
        sv[0] = stdx::reduce(svx);
        sv[1] = stdx::reduce(svy);
        sb[0] = stdx::reduce(sbx);
        sb[1] = stdx::reduce(sby);
      }
      if (open_)
        for (auto o : bv.list->of(i))
          add(x[i] - bv.x[o], y[i] - bv.y[o], bv.m[o], bv.m[o] / (rho_w * bv.d[o]), bv.d[o], bv.u[o], bv.v[o]);
      if (walls_) {
        image_source src{x[i], y[i], u[i], v[i], h[i], h0[i], mref[i]};
        if (!gbx.empty() && d[i] > 0) {
          src.slope_x = gbx[i] / d[i];
          src.slope_y = gby[i] / d[i];
        }
        for_each_image(vv, *fv, i, src, image_factor, [&](const mirror_image& im) {
          const real dx = x[i] - im.x, dy = y[i] - im.y;
          const real r2 = dx * dx + dy * dy;
          if (r2 >= reach2 || r2 <= real(1e-18)) return;
          const real r = std::sqrt(r2);
          a -= im.mass * r * kern.dw(r, h[i], dim);
        });
      }
      al[i] = a;
      const matrix2 Li = invert_correction(M, dim);
      if (!L.empty()) L[i] = Li;
      auto apply = [&](const real* s, real& gx, real& gy) {
        gx = Li(0, 0) * s[0] + Li(0, 1) * s[1];
        gy = dim == 2 ? Li(1, 0) * s[0] + Li(1, 1) * s[1] : real(0);
      };
      apply(sd, gdx[i], gdy[i]);
      apply(su, gux[i], guy[i]);
      apply(sv, gvx[i], gvy[i]);
      if (surface_) {
        // ∇̃η = L Σ V_j ((d_j + b_j) − (d_i + b_i)) ∇W, summed as the depth and bed parts (fluid and buffer
        // neighbours, as L).
        const real ss[2] = {sd[0] + sb[0], sd[1] + sb[1]};
        apply(ss, gsx[i], gsy[i]);
        // Too few neighbours to correct (L fell back to I, correction.hpp): no surface gradient can be formed, so
        // the surface is taken parallel to the bed (no pressure from it, as the symmetric form gives a lone
        // particle). With ∇̃η = 0 instead, a detached film particle on a slope got a_int = g∇b and coasted
        // without gravity: Thacker at 50 m lost 5 such particles out of the domain (2 with this).
        const bool corrected = dim == 1 ? std::abs(M(0, 0)) > real(1e-6)
                                        : std::abs(M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0)) > real(1e-6);
        if (!corrected) {
          gsx[i] = bgx[i];
          gsy[i] = dim == 2 ? bgy[i] : real(0);
        }
      }
    });
  });
}

}  // namespace swsph::systems
