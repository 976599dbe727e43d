#pragma once
/// \file initial_particles.hpp
/// Particle generators of the pre-processor (scheme.md §4):
///  - fluid rectangles without `lattice` on the fitted lattice N = floor(L/Δ) + 1 per axis, actual spacing L/N,
///    particles at cell centres, h = c_h·(Δx + Δy)/2 (c_h·Δx in 1-D), area Δx·Δy (Δx in 1-D); this reproduces
///    the seed's counts (DBDB: 54 × 81 = 4374 at 0.015 m); polygons, circles and rectangles with `lattice` on
///    the lattice rule of geometry/lattice.hpp from the domain's lower-left corner, area Δ² (square) or Δ²√3/2
///    (hexagonal), h = c_h·√area; in 2-D every region's points are clipped (geometry/clipping.hpp) against the
///    domain, the closed wall outlines and a quarter spacing around every wall, and the counts are logged;
///  - bed particles on their own lattice over the bed extent (nodes at cell centres), h_b = c_b·Δ_b,
///    V_b = Δx_b Δy_b, elevation from the profile, or read from a CSV file;
///  - walls: N = floor(ℓ/Δv) + 1 intervals, particles at both ends and between, plus one beyond each end with
///    a marker; particles closer than Δv_min/2 to a later one are merged into the later one with the
///    normalised mean normal (the bisector at a shared corner).

#include <cstdint>
#include <span>
#include <vector>

#include "engine/particle_store.hpp"
#include "systems/setup/case_file.hpp"

namespace swsph::systems {

/// Particles along one axis for length `length` and requested spacing `spacing` (scheme.md §4).
std::size_t lattice_count(double length, double spacing);

/// Registers the columns generate_fluid fills (position, velocity, half velocity, h, h0, area).
void add_fluid_columns(engine::particle_store& fluid);
/// Registers the columns generate_bed fills.
void add_bed_columns(engine::particle_store& bed);
/// Registers the columns generate_walls fills.
void add_wall_columns(engine::particle_store& virt);
/// How a generated fluid particle's depth is set at initialisation: from a surface elevation or a depth, and
/// whether its mass is fitted so that the SPH depth reproduces it (`[[fluid]] fit_depth`).
struct initial_water {
  bool is_surface = false;  ///< value is a surface elevation η (d = η − b_i), else a depth
  double value = 0;         ///< η or d [m]
  bool fit = false;         ///< fit the mass to the SPH depth (water at rest on real terrain)
  std::uint32_t region = 0; ///< the [[fluid]] table it comes from
};

/// Appends the fluid regions' particles to `fluid`: position, velocity (both u and û), h, h0, area. For each
/// particle, `water[k]` receives its initial_water in append order; with it, each region's lattice
/// and clipping counts are logged. Throws input_error for a region left without particles.
void generate_fluid(const case_config& c, engine::particle_store& fluid, std::vector<initial_water>* water = nullptr);

/// Bed elevation of an analytic profile at (x, y) (flat, plane, cosine_hump, paraboloid).
double bed_profile(const bed_config& b, double x, double y);

/// Appends bed particles: position, bed_elevation, manning, smoothing_length, area. Throws input_error for a
/// malformed bed file (naming file and line).
void generate_bed(const case_config& c, engine::particle_store& bed);

/// Appends the two layers of buffer particles of every open boundary (scheme.md §4, §16): lateral slots
/// N = lattice_count(ℓ, Δ_k) at ζ = (k + 1/2)ℓ/N, layers at ξ = −Δ_k/2 and −3Δ_k/2; columns position,
/// velocity, half velocity, depth, density, mass, smoothing_length (h = c_h(Δ_k + ℓ/N)/2), reference depth and
/// smoothing length, open_boundary_index and open_boundary_lateral_spacing. Depth, velocity and mass are
/// set from the boundary condition by the open_boundary_state system.
void generate_open_boundaries(const case_config& c, engine::particle_store& buffer);
/// Registers the buffer set's columns (also used when a checkpoint is restored).
void add_open_boundary_columns(engine::particle_store& buffer);

/// first_later_within's value for a point with no partner.
inline constexpr std::size_t no_partner = static_cast<std::size_t>(-1);
/// For each point a, the smallest index b > a with |p_a − p_b| < r (std::hypot), or no_partner: the partner
/// the wall merge folds a into. O(N log N) (a sort by cell), for any spread of the points.
std::vector<std::size_t> first_later_within(std::span<const double> x, std::span<const double> y, double r);
/// Appends virtual wall particles: position, normal, wall_spacing.
void generate_walls(const case_config& c, engine::particle_store& virt);

}  // namespace swsph::systems
