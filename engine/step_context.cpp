/// \file step_context.cpp
/// Access checks of the step context.

#include "engine/step_context.hpp"

namespace swsph::engine {

void step_context::check_read(const std::string& key) const {
  if (!access_.may_read(key))
    throw access_error("system '" + system_.name() + "' read '" + key + "' without declaring it");
}

void step_context::check_write(const std::string& key) const {
  if (!access_.may_write(key))
    throw access_error("system '" + system_.name() + "' wrote '" + key + "' without declaring it as a write");
}

particle_store& step_context::structural(std::string_view set) {
  for (const auto& s : access_.structural_sets())
    if (s == set) return world_.set(set);
  throw access_error("system '" + system_.name() + "' changed set '" + std::string(set) +
                     "' structurally without declaring it");
}

std::pair<std::size_t, std::size_t> step_context::apply_commands() {
  if (!access_.is_structural())
    throw access_error("system '" + system_.name() + "' applied the command buffer without being structural");
  return world_.commands().apply(world_);
}

}  // namespace swsph::engine
