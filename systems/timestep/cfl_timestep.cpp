/// \file cfl_timestep.cpp
/// CFL reduction and landing on stop times (scheme.md §13).

#include "systems/timestep/cfl_timestep.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "components/neighbours.hpp"
#include "components/particle.hpp"
#include "components/shallow_water.hpp"
#include "engine/error.hpp"
#include "engine/neighbour_list.hpp"
#include "engine/simd.hpp"
#include "engine/step_context.hpp"
#include "systems/boundaries/virtual_images.hpp"
#include "systems/solver/solver_settings.hpp"

namespace swsph::systems {

using namespace components;

namespace {

/// Whether the wall term of fluid row i, min over its images of 0.5 r_k/(|u·e_k| + 10⁻¹⁰), can be below `least`
/// (false only where it cannot). A lower bound of it: every image lies at least as far from the particle as its
/// virtual particle (the seed's image point is x_v − m∘s, s along x_i − x_v and at least as long, m of
/// components in (0, 3]: x_i − x_k = (x_i − x_v) + m∘s, no shorter component by component), and |u·e_k| ≤ |u|
/// for the unit e_k. With margins for rounding (10⁻³ relative, and 64 ε of the coordinates' size for the
/// differences of large coordinates), so a row is skipped only where its images cannot give the step: a row
/// whose flow term is not above its bound keeps that term as its t exactly; a row whose flow term is cannot be
/// the least (its t is above `least`, which is at least the step's t). A virtual particle without a positive
/// spacing is not bounded (the images' scale ℓ would not be positive): the row is evaluated.
bool wall_term_may_bind(const virtual_view& vv, const engine::neighbour_list& fv, std::size_t i, real xi, real yi,
                        real speed, real least) {
  if (!(least < std::numeric_limits<real>::infinity())) return true;
  real d2 = std::numeric_limits<real>::infinity(), size = std::abs(xi) + std::abs(yi), far = 0;
  for (std::uint32_t k = fv.offset[i]; k < fv.offset[i + 1]; ++k) {
    const std::uint32_t v = fv.index[k];
    if (!(vv.spacing[v] > 0)) return true;
    const real dx = xi - vv.x[v], dy = yi - vv.y[v];
    d2 = std::min(d2, dx * dx + dy * dy);
    far = std::max(far, std::abs(vv.x[v]) + std::abs(vv.y[v]));
  }
  const real tol = real(1e-3), eps = std::numeric_limits<real>::epsilon();
  const real r_low = std::sqrt(d2) * (1 - tol) - 64 * eps * (size + far);
  if (!(r_low > 0)) return true;
  const real t_low = real(0.5) * r_low / (speed * (1 + tol) + real(1e-10)) * (1 - tol);
  return !(t_low > least);
}

}  // namespace

void cfl_timestep::declare(engine::access& a) const {
  a.read<velocity_x>("fluid").read<velocity_y>("fluid").read<depth>("fluid").read<smoothing_length>("fluid");
  a.read<position_x>("fluid").read<position_y>("fluid").read<reference_smoothing_length>("fluid");
  a.read<engine::particle_id>("fluid").read_resource(settings_resource).write_resource("clock");
  if (walls_) {
    declare_virtual_reads(a);
  }
}

void cfl_timestep::run(engine::step_context& ctx) {
  const auto& st = ctx.read_resource<solver_settings>(settings_resource);
  auto u = ctx.read<velocity_x>("fluid");
  auto v = ctx.read<velocity_y>("fluid");
  auto d = ctx.read<depth>("fluid");
  auto h = ctx.read<smoothing_length>("fluid");
  auto x = ctx.read<position_x>("fluid");
  auto y = ctx.read<position_y>("fluid");
  auto h0 = ctx.read<reference_smoothing_length>("fluid");
  auto ids = ctx.read<engine::particle_id>("fluid");
  auto& clock = ctx.write_clock();
  const engine::neighbour_list* fv = nullptr;
  virtual_view vv;
  if (walls_) {
    fv = &ctx.read_resource<engine::neighbour_list>(neighbours::fluid_virtual);
    vv = read_virtual(ctx);
  }
  double dt = st.dt_max;
  if (!st.fixed_step) {
    const real g = st.gravity, kappa = st.support;
    struct best {
      real t;
      std::size_t i;
      int bound;  // what gave t: 0 the flow term with h, 1 with the bed length c_h√V_b, 2 τ_wall
    };
    const real inf = std::numeric_limits<real>::infinity();
    const real bed_len = st.bed_dt_length;
    const std::size_t n = u.size();
    // The flow term a lane-width block of rows at a time (engine/simd.hpp; the same operations as row by row,
    // min and max written as std::min and std::max are, so a NaN passes as it did; v² + u² in this order is
    // contracted to the same fused multiply-add as the row-by-row u² + v² was: the same bits), the wall term
    // row by row where a row has images and its lower bound (wall_term_may_bind) does not clear the block's
    // least flow term; the blocks' earliest least t folded in block order (parallel_reduce): the earliest of
    // equal minima, whatever the thread count.
    auto combine = [](best a, best c) {
      if (std::isnan(a.t)) return a;
      if (std::isnan(c.t)) return c;
      return c.t < a.t ? c : a;
    };
    const best b = engine::parallel_reduce(
        ctx.par(), (n + engine::lanes - 1) / engine::lanes, best{inf, 0, 0},
        [&](std::size_t blk) {
          using engine::vreal;
          const std::size_t i0 = blk * engine::lanes, count = std::min(engine::lanes, n - i0);
          auto load = [&](std::span<const real> c) { return engine::load_rows(c.data(), i0, count); };
          const vreal ub = load(u), vb = load(v), db = load(d), hb = load(h);
          const vreal speed = sqrt(vb * vb + ub * ub);
          const vreal len = bed_len > 0 ? engine::select(vreal(bed_len) < hb, vreal(bed_len), hb) : hb;
          const vreal wave = sqrt(g * engine::select(db < vreal(0), vreal(0), db));
          const vreal flow = len / (speed + wave);
          vreal t = flow;
          const bool images = fv && fv->offset[i0] != fv->offset[i0 + count];
          if (count < engine::lanes || images) {
            real t_of[engine::lanes], speed_of[engine::lanes];
            t.copy_to(t_of, engine::stdx::element_aligned);
            std::fill(t_of + count, t_of + engine::lanes, inf);  // the rows past n as +∞: never the least
            if (images) {
              speed.copy_to(speed_of, engine::stdx::element_aligned);
              // The block's least flow term: no less than the least t of all rows.
              const real least = *std::min_element(t_of, t_of + engine::lanes);
              for (std::size_t l = 0; l < count; ++l) {
                const std::size_t i = i0 + l;
                if (!wall_term_may_bind(vv, *fv, i, x[i], y[i], speed_of[l], least)) continue;
                const image_source src{x[i], y[i], u[i], v[i], h[i], h0[i], 0};
                for_each_image(vv, *fv, i, src, 0, [&](const mirror_image& im) {
                  // The seed's image position (scheme.md §15): half the distance to it is the distance to the wall.
                  const real r = im.r_seed;
                  if (r >= kappa * h[i] || r <= real(1e-9)) return;
                  const real t_wall = real(0.5) * r / (std::abs(u[i] * im.ex_seed + v[i] * im.ey_seed) + real(1e-10));
                  t_of[l] = std::min(t_of[l], t_wall);
                });
              }
            }
            t.copy_from(t_of, engine::stdx::element_aligned);
          }
          // The block's earliest NaN, else its earliest least t, and what gave that t.
          const auto nan = engine::stdx::isnan(t);
          if (engine::stdx::any_of(nan)) {
            const auto l = static_cast<std::size_t>(engine::stdx::find_first_set(nan));
            return best{std::numeric_limits<real>::quiet_NaN(), i0 + l, 0};
          }
          const real least = engine::stdx::hmin(t);
          const auto l = static_cast<std::size_t>(engine::stdx::find_first_set(t == least));
          return best{least, i0 + l, least < flow[l] ? 2 : len[l] < h[i0 + l] ? 1 : 0};
        },
        combine);
    if (std::isnan(b.t))
      throw engine::simulation_error("non-finite state at t = " + std::to_string(clock.time) + " s (step " +
                                std::to_string(clock.step) + "): fluid particle id " + std::to_string(ids[b.i]) +
                                " has depth " + std::to_string(d[b.i]) + ", velocity (" + std::to_string(u[b.i]) +
                                ", " + std::to_string(v[b.i]) + ")");
    dt = std::min<double>(dt, st.cfl * static_cast<double>(b.t));
    // Which bound set the step: counted over the run (swsph run prints the counters).
    static constexpr const char* bound_names[] = {"timestep_flow_limited", "timestep_bed_limited",
                                                  "timestep_wall_limited"};
    if (dt == st.cfl * static_cast<double>(b.t)) ctx.report(bound_names[b.bound], 1);
    if (!(dt > 1e-12 * std::max(1.0, clock.time))) {
      char msg[320];
      std::snprintf(msg, sizeof msg,
                    "time step collapsed to %g s at t = %g s (step %llu), limited by fluid particle id %llu "
                    "(h %g m, depth %g m, speed %g m/s)",
                    dt, clock.time, static_cast<unsigned long long>(clock.step),
                    static_cast<unsigned long long>(ids[b.i]), static_cast<double>(h[b.i]),
                    static_cast<double>(d[b.i]), std::hypot(static_cast<double>(u[b.i]), static_cast<double>(v[b.i])));
      throw engine::simulation_error(msg);
    }
  }
  const double to_stop = clock.next_stop - clock.time;
  if (to_stop > 0 && dt > to_stop) dt = to_stop;
  // Avoid a sliver step just before a stop: stretch by at most 1 % or split evenly.
  else if (to_stop > 0 && to_stop - dt < 0.01 * dt) dt = to_stop;
  clock.dt = dt;
}

}  // namespace swsph::systems
