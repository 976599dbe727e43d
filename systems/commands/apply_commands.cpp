/// \file apply_commands.cpp
/// Applying the command buffer at a barrier.

#include "systems/commands/apply_commands.hpp"

#include "engine/step_context.hpp"

namespace swsph::systems {

void apply_commands::run(engine::step_context& ctx) {
  for (const auto& s : sets_)
    if (ctx.has_set(s)) (void)ctx.structural(s);  // asserts the declaration covers the sets
  if (ctx.commands().size() == 0) return;
  const auto [created, deleted] = ctx.apply_commands();
  ctx.report("particles_created", static_cast<double>(created));
  ctx.report("particles_deleted", static_cast<double>(deleted));
}

}  // namespace swsph::systems
