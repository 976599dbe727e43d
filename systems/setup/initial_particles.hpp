#pragma once
/// \file initial_particles.hpp
/// Fluid particles from a case's [[fluid]] blocks on the generator lattice of scheme.md §4: for a block of
/// length L and requested spacing Δ, N = floor(L/Δ) + 1 particles, actual spacing L/N, placed at cell centres;
/// h = c_h·(Δx + Δy)/2 (c_h·Δx in 1-D). This reproduces the seed's counts (DBDB: 54 × 81 = 4374 at 0.015 m).

#include "engine/particle_store.hpp"
#include "systems/setup/case_file.hpp"

namespace swsph::systems {

/// Particles along one axis for length `length` and requested spacing `spacing` (scheme.md §4).
std::size_t lattice_count(double length, double spacing);

/// Appends the fluid blocks' particles to `fluid` (registering position, velocity and h columns).
void generate_fluid(const case_config& c, engine::particle_store& fluid);

}  // namespace swsph::systems
