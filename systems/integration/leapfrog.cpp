/// \file leapfrog.cpp
/// Kick-drift leap-frog with variable step (scheme.md §14).

#include "systems/integration/leapfrog.hpp"

#include <cmath>

#include "components/particle.hpp"
#include "components/shallow_water.hpp"
#include "engine/error.hpp"
#include "engine/step_context.hpp"

namespace swsph::systems {

using namespace components;

void leapfrog::declare(engine::access& a) const {
  a.read<accel_x>("fluid").read<accel_y>("fluid").read<engine::particle_id>("fluid");
  a.write<position_x>("fluid").write<position_y>("fluid").write<velocity_x>("fluid").write<velocity_y>("fluid");
  a.write<half_velocity_x>("fluid").write<half_velocity_y>("fluid").write_resource("clock");
}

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
  const real dt = static_cast<real>(clock.dt);
  const real kick = static_cast<real>(0.5 * (clock.dt + clock.dt_prev));
  const std::size_t bad = engine::parallel_reduce(
      ctx.par(), x.size(), x.size(),
      [&](std::size_t i) {
        hu[i] += kick * ax[i];
        hv[i] += kick * ay[i];
        u[i] = hu[i] + real(0.5) * dt * ax[i];
        v[i] = hv[i] + real(0.5) * dt * ay[i];
        x[i] += dt * hu[i];
        y[i] += dt * hv[i];
        const bool ok = std::isfinite(x[i]) && std::isfinite(y[i]) && std::isfinite(u[i]) && std::isfinite(v[i]);
        return ok ? x.size() : i;
      },
      [](std::size_t a, std::size_t b) { return std::min(a, b); });
  if (bad < x.size())
    throw engine::simulation_error("non-finite position or velocity of fluid particle id " + std::to_string(ids[bad]) +
                              " at t = " + std::to_string(clock.time) + " s (step " + std::to_string(clock.step) +
                              ", acceleration " + std::to_string(ax[bad]) + ", " + std::to_string(ay[bad]) + ")");
  clock.time += clock.dt;
  clock.dt_prev = clock.dt;
  ++clock.step;
}

}  // namespace swsph::systems
