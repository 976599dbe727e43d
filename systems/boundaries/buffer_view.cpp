/// \file buffer_view.cpp
/// Access helpers shared by the fluid passes that see open-boundary buffer particles.

#include "systems/boundaries/buffer_view.hpp"

#include "components/neighbours.hpp"
#include "components/particle.hpp"
#include "components/shallow_water.hpp"

namespace swsph::systems {

using namespace components;

void declare_buffer_reads(engine::access& a) {
  const std::string s(sets::open_boundary);
  a.read<position_x>(s).read<position_y>(s).read<velocity_x>(s).read<velocity_y>(s).read<mass>(s);
  a.read<depth>(s).read<smoothing_length>(s).read_resource(neighbours::fluid_open_boundary);
}

buffer_view read_buffer(engine::step_context& ctx) {
  const std::string s(sets::open_boundary);
  return {ctx.read<position_x>(s), ctx.read<position_y>(s), ctx.read<velocity_x>(s), ctx.read<velocity_y>(s),
          ctx.read<mass>(s),       ctx.read<depth>(s),      ctx.read<smoothing_length>(s),
          &ctx.read_resource<engine::neighbour_list>(neighbours::fluid_open_boundary)};
}

}  // namespace swsph::systems
