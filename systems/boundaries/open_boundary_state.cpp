/// \file open_boundary_state.cpp
/// Buffer-particle states from the interior fluid and the boundary tables (scheme.md §16.2).

#include "systems/boundaries/open_boundary_state.hpp"

#include <algorithm>
#include <cmath>

#include "components/neighbours.hpp"
#include "components/open_boundary.hpp"
#include "components/particle.hpp"
#include "components/shallow_water.hpp"
#include "engine/cell_grid.hpp"
#include "engine/halo_exchange.hpp"
#include "engine/step_context.hpp"
#include "systems/boundaries/open_boundary_frame.hpp"
#include "systems/boundaries/open_boundary_records.hpp"
#include "systems/kernels/kernels.hpp"
#include "systems/solver/solver_settings.hpp"

namespace swsph::systems {

using namespace components;

namespace {
const std::string ob_set(sets::open_boundary);

/// d with q/d − 2√(g d) = R (the left side falls from +∞ to −∞ as d grows): bisection in log d.
double depth_for_discharge(double q, double R, double g, double guess) {
  auto f = [&](double d) { return q / d - 2 * std::sqrt(g * d) - R; };
  double lo = std::max(guess, 1e-6), hi = lo;
  while (f(lo) < 0 && lo > 1e-12) lo *= 0.5;
  while (f(hi) > 0 && hi < 1e6) hi *= 2;
  for (int k = 0; k < 200 && hi - lo > 1e-14 * hi; ++k) {
    const double mid = std::sqrt(lo * hi);
    (f(mid) > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}
}  // namespace

buffer_state boundary_condition(const open_boundary_config& b, double t, const interior_state& in,
                                double fallback_depth, double g) {
  const double sg = std::sqrt(g);
  const double d_bc = b.at(b.depth, t);
  const bool has_depth = !std::isnan(d_bc);
  buffer_state s;
  if (b.kind == "inflow") {
    const bool by_discharge = !std::isnan(b.discharge.front());
    const double q = by_discharge ? b.at(b.discharge, t) : 0.0;
    double u_bc = by_discharge ? 0.0 : b.at(b.velocity, t);
    if (has_depth && (by_discharge ? q / d_bc : u_bc) > std::sqrt(g * d_bc)) {
      s.d = d_bc;  // supercritical inflow: both characteristics enter
    } else if (in.valid && in.d > 0) {
      const double R = in.un - 2 * std::sqrt(g * in.d);
      if (by_discharge) {
        s.d = depth_for_discharge(q, R, g, in.d);
      } else {
        const double root = std::max(std::sqrt(in.d) + (u_bc - in.un) / (2 * sg), 0.1 * std::sqrt(in.d));
        s.d = root * root;
      }
    } else {
      s.d = has_depth ? d_bc : fallback_depth;
    }
    if (by_discharge) u_bc = s.d > 0 ? q / s.d : 0.0;
    s.un = s.hun = u_bc;
    s.ut = s.hut = 0;
    return s;
  }
  // Outflow: depth imposed.
  if (!in.valid || !(in.d > 0)) {
    s.d = d_bc;
    return s;
  }
  if (std::abs(in.un) > std::sqrt(g * in.d)) {
    s = {in.d, in.un, in.ut, in.hun, in.hut};
    return s;
  }
  const double shift = 2 * sg * (std::sqrt(d_bc) - std::sqrt(in.d));
  s.d = d_bc;
  s.un = in.un + shift;
  s.hun = in.hun + shift;
  s.ut = in.ut;
  s.hut = in.hut;
  return s;
}

void open_boundary_state::declare(engine::access& a) const {
  a.read<position_x>("fluid").read<position_y>("fluid").read<velocity_x>("fluid").read<velocity_y>("fluid");
  a.read<half_velocity_x>("fluid").read<half_velocity_y>("fluid").read<mass>("fluid").read<density>("fluid");
  a.read<depth>("fluid");
  a.read<position_x>(ob_set).read<position_y>(ob_set).read<smoothing_length>(ob_set);
  a.read<open_boundary_index>(ob_set).read<open_boundary_lateral_spacing>(ob_set);
  a.write<velocity_x>(ob_set).write<velocity_y>(ob_set).write<half_velocity_x>(ob_set);
  a.write<half_velocity_y>(ob_set).write<depth>(ob_set).write<density>(ob_set).write<mass>(ob_set);
  a.write<reference_depth>(ob_set);
  a.read_resource(settings_resource).read_resource(open_boundaries_resource);
  if (canonical_) a.read<engine::particle_id>("fluid");
  if (distributed_) a.read_resource(engine::distributed_resource);
}

void open_boundary_state::run(engine::step_context& ctx) {
  const auto& st = ctx.read_resource<solver_settings>(settings_resource);
  const auto& obs = ctx.read_resource<std::vector<open_boundary_config>>(open_boundaries_resource);
  auto fx = ctx.read<position_x>("fluid");
  auto fy = ctx.read<position_y>("fluid");
  auto fu = ctx.read<velocity_x>("fluid");
  auto fv = ctx.read<velocity_y>("fluid");
  auto fhu = ctx.read<half_velocity_x>("fluid");
  auto fhv = ctx.read<half_velocity_y>("fluid");
  auto fm = ctx.read<mass>("fluid");
  auto frho = ctx.read<density>("fluid");
  auto fd = ctx.read<depth>("fluid");
  auto ox = ctx.read<position_x>(ob_set);
  auto oy = ctx.read<position_y>(ob_set);
  auto oh = ctx.read<smoothing_length>(ob_set);
  auto ok = ctx.read<open_boundary_index>(ob_set);
  auto olat = ctx.read<open_boundary_lateral_spacing>(ob_set);
  auto ou = ctx.write<velocity_x>(ob_set);
  auto ov = ctx.write<velocity_y>(ob_set);
  auto ohu = ctx.write<half_velocity_x>(ob_set);
  auto ohv = ctx.write<half_velocity_y>(ob_set);
  auto od = ctx.write<depth>(ob_set);
  auto orho = ctx.write<density>(ob_set);
  auto om = ctx.write<mass>(ob_set);
  auto od0 = ctx.write<reference_depth>(ob_set);
  const double t = ctx.clock().time, g = st.gravity;
  const real kappa = st.support;
  real ho_max = 0;
  for (auto h : oh) ho_max = std::max(ho_max, 2 * h);
  const double reach = kappa * ho_max;

  // Fluid particles within reach of some boundary's buffer zone (|ξ| < reach, lateral range ± reach), binned
  // in cells of side `reach` so each buffer particle visits its 3x3 block only.
  std::vector<boundary_frame> frames;
  for (const auto& b : obs) frames.emplace_back(b);
  // Owned rows only: over MPI the halo rows of the last search are still there (their owners list them).
  const std::size_t nf = ctx.owned("fluid");
  flag_.assign(nf, 0);
  for (const auto& fr : frames) {
    engine::parallel_for(ctx.par(), nf, [&](std::size_t i) {
      const double xi = fr.xi(fx[i], fy[i]), z = fr.zeta(fx[i], fy[i]);
      if (xi < reach && xi > -reach && z > -reach && z < fr.length + reach) flag_[i] = 1;
    });
  }
  near_.clear();
  const auto fid = canonical_ ? ctx.read<engine::particle_id>("fluid") : std::span<const engine::particle_id_t>{};
  for (std::uint32_t i = 0; i < nf; ++i)
    if (flag_[i])
      near_.push_back({canonical_ ? fid[i] : i, fx[i], fy[i], fu[i], fv[i], fhu[i], fhv[i], fm[i], frho[i], fd[i]});
  order_records(near_, canonical_,
                distributed_ ? ctx.read_resource<engine::distributed_run>(engine::distributed_resource).comm : nullptr);
  near_x_.clear();
  near_y_.clear();
  for (const auto& n : near_) {
    near_x_.push_back(n.x);
    near_y_.push_back(n.y);
  }
  grid_.build(near_x_, near_y_, static_cast<real>(reach), ctx.par(), "fluid near open boundaries");
  with_kernel(st.kernel, [&](auto kern) {
    engine::parallel_for(ctx.par(), ox.size(), [&](std::size_t o) {
      const auto& b = obs[ok[o]];
      const auto& fr = frames[ok[o]];
      const real ho = 2 * oh[o], r2max = kappa * kappa * ho * ho;
      double sw = 0, sd = 0, su = 0, sv = 0, shu = 0, shv = 0;
      grid_.for_each_candidate(ox[o], oy[o], [&](std::uint32_t k) {
        const near_fluid& j = near_[k];
        const real dx = ox[o] - j.x, dy = oy[o] - j.y;
        const real r2 = dx * dx + dy * dy;
        if (r2 >= r2max || r2 < real(1e-18)) return;
        const double w = j.m / j.rho * kern.w(std::sqrt(r2), ho, st.dim);
        sw += w;
        sd += w * j.d;
        su += w * j.u;
        sv += w * j.v;
        shu += w * j.hu;
        shv += w * j.hv;
      });
      interior_state in;
      if (sw > 0) {
        in.valid = true;
        in.d = sd / sw;
        in.un = (su * fr.nx + sv * fr.ny) / sw;
        in.ut = (su * fr.tx + sv * fr.ty) / sw;
        in.hun = (shu * fr.nx + shv * fr.ny) / sw;
        in.hut = (shu * fr.tx + shv * fr.ty) / sw;
      }
      const buffer_state s = boundary_condition(b, t, in, od0[o], g);
      od[o] = static_cast<real>(s.d);
      if (s.d > 0) od0[o] = static_cast<real>(s.d);
      ou[o] = static_cast<real>(s.un * fr.nx + s.ut * fr.tx);
      ov[o] = static_cast<real>(s.un * fr.ny + s.ut * fr.ty);
      ohu[o] = static_cast<real>(s.hun * fr.nx + s.hut * fr.tx);
      ohv[o] = static_cast<real>(s.hun * fr.ny + s.hut * fr.ty);
      orho[o] = static_cast<real>(st.water_density * s.d);
      om[o] = static_cast<real>(st.water_density * s.d * b.spacing * olat[o]);
    });
  });
}

}  // namespace swsph::systems
