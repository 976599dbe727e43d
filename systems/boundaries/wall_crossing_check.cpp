/// \file wall_crossing_check.cpp
/// Test of every particle's last path against the walls near it.

#include "systems/boundaries/wall_crossing_check.hpp"

#include <spdlog/spdlog.h>

#include "components/particle.hpp"
#include "engine/step_context.hpp"

namespace swsph::systems {

using namespace components;

void wall_crossing_check::declare(engine::access& a) const {
  a.read<position_x>("fluid").read<position_y>("fluid").read<step_start_x>("fluid").read<step_start_y>("fluid");
  a.read<engine::particle_id>("fluid").read_resource(wall_grid_resource);
}

void wall_crossing_check::run(engine::step_context& ctx) {
  const auto& grid = ctx.read_resource<wall_grid>(wall_grid_resource);
  auto x = ctx.read<position_x>("fluid");
  auto y = ctx.read<position_y>("fluid");
  auto x0 = ctx.read<step_start_x>("fluid");
  auto y0 = ctx.read<step_start_y>("fluid");
  auto crossed = [&](std::size_t i) -> std::size_t { return grid.crosses(x0[i], y0[i], x[i], y[i]) ? 1 : 0; };
  const std::size_t n = engine::parallel_reduce(
      ctx.par(), x.size(), std::size_t(0), crossed, [](std::size_t a, std::size_t b) { return a + b; });
  if (n) {
    auto id = ctx.read<engine::particle_id>("fluid");
    for (std::size_t i = 0; i < x.size(); ++i)
      if (crossed(i)) {
        spdlog::error("fluid particle id {} crossed a wall at t = {} s (step {}): from ({}, {}) to ({}, {})", id[i],
                      ctx.clock().time, ctx.clock().step, x0[i], y0[i], x[i], y[i]);
        break;
      }
  }
  ctx.report("wall_crossings", static_cast<double>(n));
}

}  // namespace swsph::systems
