#pragma once
/// \file phase.hpp
/// Coarse phases of a step (flecs-style): a system says *where* it runs; edges inside and across phases
/// come from its declared accesses. The order follows the scheme's step (scheme.md §14): forces at x^n,
/// time step, leap-frog to x^{n+1}, topology changes, then everything that makes the state at t^{n+1}
/// consistent (sort, neighbours, bed, depth, gradients) and output of that consistent state:
/// prepare, fluxes, sources, timestep, integrate, topology, sort, neighbours, bed, depth, gradients, output.
/// The initialisation pass (scheme.md §5.6) runs the phases sort..gradients once before the first step.

#include <array>
#include <string_view>

namespace swsph::engine {

/// The phases, in execution order.
enum class phase : int {
  prepare,     ///< boundary tables, bookkeeping
  fluxes,      ///< internal forces, continuity rate (at x^n)
  sources,     ///< slope, curvature, friction, plug-in sources
  timestep,    ///< CFL reduction
  integrate,   ///< leap-frog kick and drift
  topology,    ///< splitting, open-boundary creation/deletion (structural)
  sort,        ///< cell sort of the stores (structural)
  neighbours,  ///< neighbour lists
  bed,         ///< bed interpolation at fluid particles
  depth,       ///< depth / smoothing length (predictor + Newton-Raphson)
  gradients,   ///< alpha, correction matrix, corrected gradients
  output,      ///< probes, files
};

/// Number of phases.
inline constexpr int phase_count = 12;

/// Snake-case name of a phase.
constexpr std::string_view phase_name(phase p) {
  constexpr std::array<std::string_view, phase_count> names = {
      "prepare", "fluxes", "sources", "timestep", "integrate", "topology",
      "sort",    "neighbours", "bed", "depth", "gradients", "output"};
  return names[static_cast<int>(p)];
}

/// The seed paper's timing columns: R(t) search, C(t) depth, A(t) acceleration/velocity/position.
enum class timing_group { search, depth, acceleration, other };

/// Column label of a timing group ("R", "C", "A", "other").
constexpr std::string_view timing_group_name(timing_group g) {
  switch (g) {
    case timing_group::search: return "R";
    case timing_group::depth: return "C";
    case timing_group::acceleration: return "A";
    default: return "other";
  }
}

}  // namespace swsph::engine
