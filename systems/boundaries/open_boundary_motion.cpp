/// \file open_boundary_motion.cpp
/// Normal drift of the buffer particles (scheme.md §16.3).

#include "systems/boundaries/open_boundary_motion.hpp"

#include "components/neighbours.hpp"
#include "components/open_boundary.hpp"
#include "components/particle.hpp"
#include "components/shallow_water.hpp"
#include "engine/step_context.hpp"
#include "systems/boundaries/open_boundary_frame.hpp"

namespace swsph::systems {

using namespace components;

namespace {
const std::string ob_set(sets::open_boundary);
}

void open_boundary_motion::declare(engine::access& a) const {
  a.read<half_velocity_x>(ob_set).read<half_velocity_y>(ob_set).read<open_boundary_index>(ob_set);
  a.write<position_x>(ob_set).write<position_y>(ob_set);
  a.read_resource(open_boundaries_resource).read_resource("clock");
}

void open_boundary_motion::run(engine::step_context& ctx) {
  const auto& obs = ctx.read_resource<std::vector<open_boundary_config>>(open_boundaries_resource);
  auto hu = ctx.read<half_velocity_x>(ob_set);
  auto hv = ctx.read<half_velocity_y>(ob_set);
  auto k = ctx.read<open_boundary_index>(ob_set);
  auto x = ctx.write<position_x>(ob_set);
  auto y = ctx.write<position_y>(ob_set);
  const real dt = static_cast<real>(ctx.clock().dt);
  engine::parallel_for(ctx.par(), x.size(), [&](std::size_t o) {
    const auto& b = obs[k[o]];
    const real nx = static_cast<real>(b.nx), ny = static_cast<real>(b.ny);
    const real un = hu[o] * nx + hv[o] * ny;
    x[o] += dt * un * nx;
    y[o] += dt * un * ny;
  });
}

}  // namespace swsph::systems
