/// \file wall_crossing_check.cpp
/// Segment-intersection test of every particle step against every wall.

#include "systems/boundaries/wall_crossing_check.hpp"

#include "components/particle.hpp"
#include "components/shallow_water.hpp"
#include <spdlog/spdlog.h>

#include "engine/step_context.hpp"

namespace swsph::systems {

bool segment_crosses_walls(const std::vector<wall_line>& walls, double px, double py, double qx, double qy) {
  auto cross = [](double ax, double ay, double bx, double by, double cx, double cy) {
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
  };
  for (const auto& w : walls) {
    if (w.x0 == w.x1 && w.y0 == w.y1) {
      if ((px - w.x0) * (qx - w.x0) <= 0) return true;
      continue;
    }
    const double d1 = cross(w.x0, w.y0, w.x1, w.y1, px, py), d2 = cross(w.x0, w.y0, w.x1, w.y1, qx, qy);
    const double d3 = cross(px, py, qx, qy, w.x0, w.y0), d4 = cross(px, py, qx, qy, w.x1, w.y1);
    if (((d1 >= 0 && d2 <= 0) || (d1 <= 0 && d2 >= 0)) && ((d3 >= 0 && d4 <= 0) || (d3 <= 0 && d4 >= 0)))
      return true;
  }
  return false;
}

using namespace components;

void wall_crossing_check::declare(engine::access& a) const {
  a.read<position_x>("fluid").read<position_y>("fluid").read<half_velocity_x>("fluid");
  a.read<half_velocity_y>("fluid").read<engine::particle_id>("fluid").read_resource(wall_segments_resource);
}

void wall_crossing_check::run(engine::step_context& ctx) {
  const auto& walls = ctx.read_resource<std::vector<wall_line>>(wall_segments_resource);
  auto x = ctx.read<position_x>("fluid");
  auto y = ctx.read<position_y>("fluid");
  auto hu = ctx.read<half_velocity_x>("fluid");
  auto hv = ctx.read<half_velocity_y>("fluid");
  const double dt = ctx.clock().dt;
  auto cross = [](double ax, double ay, double bx, double by, double cx, double cy) {
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
  };
  auto crossed = [&](std::size_t i) -> std::size_t {
        const double px = x[i] - dt * hu[i], py = y[i] - dt * hv[i], qx = x[i], qy = y[i];
        for (const auto& w : walls) {
          if (w.x0 == w.x1 && w.y0 == w.y1) {  // 1-D wall point
            if ((px - w.x0) * (qx - w.x0) < 0) return 1;
            continue;
          }
          const double d1 = cross(w.x0, w.y0, w.x1, w.y1, px, py), d2 = cross(w.x0, w.y0, w.x1, w.y1, qx, qy);
          const double d3 = cross(px, py, qx, qy, w.x0, w.y0), d4 = cross(px, py, qx, qy, w.x1, w.y1);
          if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return 1;
        }
        return 0;
  };
  const std::size_t n = engine::parallel_reduce(
      ctx.par(), x.size(), std::size_t(0), crossed, [](std::size_t a, std::size_t b) { return a + b; });
  if (n) {
    auto id = ctx.read<engine::particle_id>("fluid");
    for (std::size_t i = 0; i < x.size(); ++i)
      if (crossed(i)) {
        spdlog::warn("fluid particle id {} crossed a wall at t = {} s (step {}): from ({}, {}) to ({}, {})", id[i],
                     ctx.clock().time, ctx.clock().step, x[i] - dt * hu[i], y[i] - dt * hv[i], x[i], y[i]);
        break;
      }
  }
  ctx.report("wall_crossings", static_cast<double>(n));
}

}  // namespace swsph::systems
