#pragma once
/// \file simulation.hpp
/// A case assembled into a running simulation: particle sets generated, settings resolved, the
/// initialisation pass and the step pipeline built from registered systems, a scheduler and the profiler.
///
/// Step pipeline (phase order, edges derived): internal_forces → bed_sources → cfl_timestep → leapfrog →
/// apply_commands ‖ cell_sort → neighbour_search → bed_interpolation → depth_newton → gradients.
/// Initialisation (scheme.md §5): bed at the particles, depth from the surface (particles with d ≤ 0 are
/// removed: dry start), m = ρ_w d A, then one pass of cell_sort..gradients with D = 0 and Δt = 0, which
/// replaces ρ_w d by the SPH sum and sets h, α, L and the gradients.

#include <memory>
#include <string>

#include "engine/pipeline.hpp"
#include "engine/profiler.hpp"
#include "engine/scheduler.hpp"
#include "engine/system_registry.hpp"
#include "engine/world.hpp"
#include "systems/setup/case_file.hpp"
#include "systems/solver/solver_settings.hpp"

namespace swsph::systems {

/// Registers the built-in systems (solver and bookkeeping) in `r`.
void register_solver_systems(engine::system_registry& r);

/// The solver settings a case asks for (ε and the bed length are set at initialisation).
solver_settings settings_from_case(const case_config& c);

/// A running simulation of one case.
class simulation {
 public:
  /// Sets up the world for `c` (no stepping yet); systems come from `registry`.
  simulation(case_config c, engine::backend_kind backend, int threads, const engine::system_registry& registry);
  /// Generates particles and runs the initialisation pass. Throws input_error for an impossible case.
  void initialise();
  /// Runs steps until the clock reaches `t` (steps land on it exactly).
  void advance_to(double t);
  /// Runs one step, landing no later than `stop`.
  void step(double stop);

  /// The world.
  engine::world& world() { return world_; }
  /// The case.
  const case_config& config() const { return case_; }
  /// Resolved settings.
  const solver_settings& settings() { return world_.get<solver_settings>(settings_resource); }
  /// The step pipeline.
  engine::pipeline& step_pipeline() { return step_; }
  /// The profiler (observing the step pipeline only).
  engine::profiler& profiler() { return profiler_; }
  /// The scheduler.
  engine::scheduler& scheduler() { return *scheduler_; }
  /// Total fluid mass (deterministic sum).
  double total_mass();
  /// Bytes held by every particle store and neighbour list (capacity), for memory reports.
  std::size_t memory_bytes();
  /// Fluid particles now.
  std::size_t fluid_count() { return world_.set("fluid").size(); }
  /// Whether the case has walls / bed particles.
  bool has_walls() const { return !case_.walls.empty(); }
  /// Whether the case has bed particles (a flat bed needs none: b and n are set directly, which is what the
  /// Shepard interpolation of a constant gives exactly, with zero gradient and curvature).
  bool has_bed() const { return case_.bed.has_value() && (case_.bed->profile != "flat" || case_.bed->particles); }
  /// Whether there is bed data at all (slope and friction terms are needed).
  bool has_bed_data() const { return case_.bed.has_value(); }

 private:
  void build_pipelines();
  engine::pipeline make_pipeline(bool initialisation);

  case_config case_;
  const engine::system_registry& registry_;
  engine::world world_;
  engine::pipeline init_;
  engine::pipeline step_;
  std::unique_ptr<engine::scheduler> scheduler_;
  std::unique_ptr<engine::scheduler> init_scheduler_;
  engine::profiler profiler_;
};

}  // namespace swsph::systems
