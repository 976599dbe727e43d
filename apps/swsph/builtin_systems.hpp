#pragma once
/// \file builtin_systems.hpp
/// Registration of the built-in systems in a system_registry, and the default pipeline for a case.

#include "engine/pipeline.hpp"
#include "engine/system_registry.hpp"
#include "systems/setup/case_file.hpp"

namespace swsph::apps {

/// Registers every built-in system.
void register_builtin_systems(engine::system_registry& r);

/// Builds the pipeline for a case from registered systems. At this stage of the project that is the
/// cell sort and the neighbour search only (the solver systems come with the solver).
engine::pipeline make_case_pipeline(const systems::case_config& c, const engine::system_registry& r);

}  // namespace swsph::apps
