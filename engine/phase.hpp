#pragma once
/// \file phase.hpp
/// Coarse phases of a step (flecs-style): a system says *where* it runs; edges inside and across phases
/// come from its declared accesses. One step goes: prepare, sort, neighbours, bed, depth, gradients,
/// fluxes, sources, timestep, integrate, topology, output.

#include <array>
#include <string_view>

namespace swsph::engine {

/// The phases, in execution order.
enum class phase : int {
  prepare,     ///< boundary tables, bookkeeping
  sort,        ///< cell sort of the stores (structural)
  neighbours,  ///< neighbour lists
  bed,         ///< bed interpolation at fluid particles
  depth,       ///< depth / smoothing length (Newton-Raphson)
  gradients,   ///< corrected gradients, alpha
  fluxes,      ///< internal forces, continuity rate
  sources,     ///< slope, curvature, friction, plug-in sources
  timestep,    ///< CFL reduction
  integrate,   ///< leap-frog
  topology,    ///< splitting, open-boundary creation/deletion (structural)
  output,      ///< probes, files
};

/// Number of phases.
inline constexpr int phase_count = 12;

/// Snake-case name of a phase.
constexpr std::string_view phase_name(phase p) {
  constexpr std::array<std::string_view, phase_count> names = {
      "prepare", "sort", "neighbours", "bed", "depth", "gradients", "fluxes",
      "sources", "timestep", "integrate", "topology", "output"};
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
