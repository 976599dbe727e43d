/// \file leapfrog.cpp
/// Kick-drift leap-frog with variable step (scheme.md §14) and the wall guard.

#include "systems/integration/leapfrog.hpp"

#include <algorithm>
#include <cmath>

#include <spdlog/spdlog.h>

#include "components/particle.hpp"
#include "components/shallow_water.hpp"
#include "engine/error.hpp"
#include "engine/simd.hpp"
#include "engine/step_context.hpp"
#include "systems/boundaries/wall_grid.hpp"
#include "systems/solver/solver_settings.hpp"

namespace swsph::systems {

using namespace components;

void leapfrog::declare(engine::access& a) const {
  a.read<accel_x>("fluid").read<accel_y>("fluid").read<engine::particle_id>("fluid");
  a.write<position_x>("fluid").write<position_y>("fluid").write<velocity_x>("fluid").write<velocity_y>("fluid");
  a.write<half_velocity_x>("fluid").write<half_velocity_y>("fluid").write_resource("clock");
  a.write<step_start_x>("fluid").write<step_start_y>("fluid").read<depth>("fluid").read<smoothing_length>("fluid");
  if (walls_) a.read_resource(wall_grid_resource);
  if (friction_) a.read<manning>("fluid").read_resource(settings_resource);
}

namespace {
/// Ends a drift p → q that meets a wall on the side of p, and removes the velocity components into it.
void stop_at_wall(const wall_grid& grid, const wall_hit& hit, real& x, real& y, real px, real py, real& hu, real& hv,
                  real& u, real& v) {
  const wall_line& w = grid.walls()[hit.wall];
  const double qx = x, qy = y;
  double nx = 0, ny = 0;
  if (w.x0 == w.x1 && w.y0 == w.y1) {  // 1-D wall point
    nx = px > w.x0 ? 1.0 : px < w.x0 ? -1.0 : (hu > 0 ? -1.0 : 1.0);
  } else {
    const double tx = w.x1 - w.x0, ty = w.y1 - w.y0, len = std::hypot(tx, ty);
    nx = -ty / len;
    ny = tx / len;
    const double side = (px - w.x0) * nx + (py - w.y0) * ny;
    const double into = hu * nx + hv * ny;
    if (side < 0 || (side == 0 && into > 0)) {
      nx = -nx;
      ny = -ny;
    }
  }
  const double delta = w.spacing > 0 ? 0.2 * w.spacing : 1e-3 * std::hypot(qx - px, qy - py);
  const double ex = px + hit.t * (qx - px) + delta * nx, ey = py + hit.t * (qy - py) + delta * ny;
  if (grid.crosses(px, py, ex, ey)) {
    x = px;
    y = py;
  } else {
    x = static_cast<real>(ex);
    y = static_cast<real>(ey);
  }
  auto remove_into = [&](real& a, real& b) {
    const double un = a * nx + b * ny;
    if (un < 0) {
      a = static_cast<real>(a - un * nx);
      b = static_cast<real>(b - un * ny);
    }
  };
  remove_into(hu, hv);
  remove_into(u, v);
}
}  // namespace

void leapfrog::run(engine::step_context& ctx) {
  auto& clock = ctx.write_clock();
  auto ax = ctx.read<accel_x>("fluid");
  auto ay = ctx.read<accel_y>("fluid");
  auto ids = ctx.read<engine::particle_id>("fluid");
  auto x = ctx.write<position_x>("fluid");
  auto y = ctx.write<position_y>("fluid");
  auto u = ctx.write<velocity_x>("fluid");
  auto v = ctx.write<velocity_y>("fluid");
  auto hu = ctx.write<half_velocity_x>("fluid");
  auto hv = ctx.write<half_velocity_y>("fluid");
  auto x0 = ctx.write<step_start_x>("fluid");
  auto y0 = ctx.write<step_start_y>("fluid");
  const wall_grid* grid = walls_ ? &ctx.read_resource<wall_grid>(wall_grid_resource) : nullptr;
  const real dt = static_cast<real>(clock.dt);
  const real kick = static_cast<real>(0.5 * (clock.dt + clock.dt_prev));
  // Point-implicit Manning friction (header): k_i from u^n, d^n; off (no manning column read) without it.
  const solver_settings* st = friction_ ? &ctx.read_resource<solver_settings>(settings_resource) : nullptr;
  const bool implicit = st && st->implicit_friction;
  const std::span<const real> nm = implicit ? ctx.read<manning>("fluid") : std::span<const real>{};
  auto d = ctx.read<depth>("fluid");
  const real g = st ? st->gravity : real(0), dmin = st ? st->friction_min_depth : real(1);
  struct outcome {
    std::size_t bad;        // first non-finite particle (size if none)
    std::size_t reflected;  // drifts stopped at a wall
    std::size_t first;      // the first of them (n if none)
  };
  const std::size_t n = x.size();
  // The kick and the drift, lane-width blocks at a time (engine/simd.hpp): the same operations in the same
  // order as for one particle, so the same bits; std::pow is called lane by lane (the TS's pow).
  engine::parallel_for_row_blocks(ctx.par(), n, [&](std::size_t i0, std::size_t count) {
    using engine::vreal;
    auto load = [&](const real* p) { return engine::load_rows(p, i0, count); };
    auto store = [&](const vreal& a, real* p) { engine::store_rows(a, p, i0, count); };
    vreal hu_ = load(hu.data()), hv_ = load(hv.data());
    const vreal ax_ = load(ax.data()), ay_ = load(ay.data());
    vreal u_, v_;
    if (implicit) {
      const vreal un = load(u.data()), vn = load(v.data()), dn = load(d.data()), mn = load(nm.data());
      // v² + u²: GCC contracts it as it did the scalar u² + v² (the same bits as the scalar form); std::max as a
      // select, which keeps a NaN depth as it does.
      const vreal dc = engine::select(dn < dmin, vreal(dmin), dn);
      const vreal k = g * mn * mn * sqrt(vn * vn + un * un) / pow(dc, vreal(real(4) / 3));
      const vreal kick_k = 1 + kick * k, half_k = 1 + real(0.5) * dt * k;
      hu_ = (hu_ + kick * ax_) / kick_k;
      hv_ = (hv_ + kick * ay_) / kick_k;
      u_ = (hu_ + real(0.5) * dt * ax_) / half_k;
      v_ = (hv_ + real(0.5) * dt * ay_) / half_k;
    } else {
      hu_ += kick * ax_;
      hv_ += kick * ay_;
      u_ = hu_ + real(0.5) * dt * ax_;
      v_ = hv_ + real(0.5) * dt * ay_;
    }
    const vreal xn = load(x.data()), yn = load(y.data());
    store(hu_, hu.data());
    store(hv_, hv.data());
    store(u_, u.data());
    store(v_, v.data());
    store(xn, x0.data());
    store(yn, y0.data());
    store(xn + dt * hu_, x.data());
    store(yn + dt * hv_, y.data());
  });
  // The checks, particle by particle: a non-finite state, and the drift's wall guard.
  const outcome r = engine::parallel_reduce(
      ctx.par(), n, outcome{n, 0, n},
      [&](std::size_t i) {
        const bool ok = std::isfinite(x[i]) && std::isfinite(y[i]) && std::isfinite(u[i]) && std::isfinite(v[i]);
        if (!ok) return outcome{i, 0, n};
        if (grid) {
          if (const auto hit = grid->first_hit(x0[i], y0[i], x[i], y[i])) {
            stop_at_wall(*grid, *hit, x[i], y[i], x0[i], y0[i], hu[i], hv[i], u[i], v[i]);
            return outcome{n, 1, i};
          }
        }
        return outcome{n, 0, n};
      },
      [](outcome a, outcome b) {
        return outcome{std::min(a.bad, b.bad), a.reflected + b.reflected, std::min(a.first, b.first)};
      });
  if (r.bad < n)
    throw engine::simulation_error("non-finite position or velocity of fluid particle id " + std::to_string(ids[r.bad]) +
                              " at t = " + std::to_string(clock.time) + " s (step " + std::to_string(clock.step) +
                              ", acceleration " + std::to_string(ax[r.bad]) + ", " + std::to_string(ay[r.bad]) + ")");
  if (grid) ctx.report("wall_reflections", static_cast<double>(r.reflected));
  if (r.reflected && spdlog::should_log(spdlog::level::debug)) {
    auto h = ctx.read<smoothing_length>("fluid");
    const std::size_t i = r.first;
    spdlog::debug("wall guard: {} drift(s) stopped at a wall at t = {} s (step {}), e.g. fluid particle id {} at "
                  "({}, {}), depth {} m, h {} m, velocity ({}, {})",
                  r.reflected, clock.time, clock.step, ids[i], x[i], y[i], d[i], h[i], u[i], v[i]);
  }
  clock.time += clock.dt;
  clock.dt_prev = clock.dt;
  ++clock.step;
}

}  // namespace swsph::systems
