#pragma once
/// \file shallow_water.hpp
/// Shallow-water state of fluid particles (scheme.md §2), tags only. Vectors are stored as x/y columns
/// (SoA); the small per-particle matrices (correction matrix L, bed curvature K) as Eigen 2x2 columns.

#include <Eigen/Core>
#include <string_view>

#include "engine/real.hpp"

namespace swsph::components {

/// A 2x2 matrix per particle (correction matrix, curvature tensor). In 1-D only the xx entry is used.
using matrix2 = Eigen::Matrix<real, 2, 2>;

/// Staggered velocity û at half levels (moves the particles) [m/s].
struct half_velocity_x {
  using type = real;
  static constexpr std::string_view label = "half_velocity_x";
};
/// Staggered velocity û at half levels [m/s].
struct half_velocity_y {
  using type = real;
  static constexpr std::string_view label = "half_velocity_y";
};
/// Mass used for mirror-image masses (initial mass) [kg].
struct reference_mass {
  using type = real;
  static constexpr std::string_view label = "reference_mass";
};
/// Area density ρ = ρw·d [kg/m²] (kg/m in 1-D).
struct density {
  using type = real;
  static constexpr std::string_view label = "density";
};
/// Water depth d [m].
struct depth {
  using type = real;
  static constexpr std::string_view label = "depth";
};
/// Reference depth d0 of the smoothing-length law [m].
struct reference_depth {
  using type = real;
  static constexpr std::string_view label = "reference_depth";
};
/// Reference smoothing length h0 [m].
struct reference_smoothing_length {
  using type = real;
  static constexpr std::string_view label = "reference_smoothing_length";
};
/// H at the last neighbour search (list validity) [m].
struct search_smoothing_length {
  using type = real;
  static constexpr std::string_view label = "search_smoothing_length";
};
/// Variable-h factor α = −Σ m_j r W'(r, h_i) [kg/m²].
struct alpha {
  using type = real;
  static constexpr std::string_view label = "alpha";
};
/// D ≈ −∇·u, so dρ/dt = ρD [1/s].
struct continuity_rate {
  using type = real;
  static constexpr std::string_view label = "continuity_rate";
};
/// Acceleration [m/s²]: internal_forces writes the internal (pressure + stabilisation) part a_int, which
/// bed_sources turns in place into the total of the seed's eq. 4 (one column pair for both: a_int is read by
/// bed_sources alone, so a separate pair was 16 B per particle held for nothing).
struct accel_x {
  using type = real;
  static constexpr std::string_view label = "accel_x";
};
/// Total acceleration [m/s²].
struct accel_y {
  using type = real;
  static constexpr std::string_view label = "accel_y";
};
/// Bed elevation b at the particle [m].
struct bed_elevation {
  using type = real;
  static constexpr std::string_view label = "bed_elevation";
};
/// Corrected bed gradient ∂b/∂x.
struct bed_gradient_x {
  using type = real;
  static constexpr std::string_view label = "bed_gradient_x";
};
/// Corrected bed gradient ∂b/∂y.
struct bed_gradient_y {
  using type = real;
  static constexpr std::string_view label = "bed_gradient_y";
};
/// Manning coefficient n [s/m^(1/3)].
struct manning {
  using type = real;
  static constexpr std::string_view label = "manning";
};
/// Corrected ∂d/∂x.
struct grad_depth_x {
  using type = real;
  static constexpr std::string_view label = "grad_depth_x";
};
/// Corrected ∂d/∂y.
struct grad_depth_y {
  using type = real;
  static constexpr std::string_view label = "grad_depth_y";
};
/// Corrected ∂η/∂x of the surface η = d + b (only with numerics.pressure = "surface_gradient").
struct grad_surface_x {
  using type = real;
  static constexpr std::string_view label = "grad_surface_x";
};
/// Corrected ∂η/∂y of the surface η = d + b (only with numerics.pressure = "surface_gradient").
struct grad_surface_y {
  using type = real;
  static constexpr std::string_view label = "grad_surface_y";
};
/// Corrected ∂u/∂x.
struct grad_u_x {
  using type = real;
  static constexpr std::string_view label = "grad_u_x";
};
/// Corrected ∂u/∂y.
struct grad_u_y {
  using type = real;
  static constexpr std::string_view label = "grad_u_y";
};
/// Corrected ∂v/∂x.
struct grad_v_x {
  using type = real;
  static constexpr std::string_view label = "grad_v_x";
};
/// Corrected ∂v/∂y.
struct grad_v_y {
  using type = real;
  static constexpr std::string_view label = "grad_v_y";
};
/// Particle area V (bed particles: fixed lattice area) [m²].
struct area {
  using type = real;
  static constexpr std::string_view label = "area";
};
/// Virtual particle: unit wall normal pointing into the fluid.
struct normal_x {
  using type = real;
  static constexpr std::string_view label = "normal_x";
};
/// Virtual particle: unit wall normal pointing into the fluid.
struct normal_y {
  using type = real;
  static constexpr std::string_view label = "normal_y";
};
/// Virtual particle: spacing Δv of its wall segment [m].
struct wall_spacing {
  using type = real;
  static constexpr std::string_view label = "wall_spacing";
};

/// Virtual particle: the walls meeting its segment at convex joints, row 0 the joint (x, y), row 1 the other
/// segment's unit fluid-side normal (zero: no convex joint at that end); start and end of the segment.
struct wall_corner_start {
  using type = matrix2;
  static constexpr std::string_view label = "wall_corner_start";
};
/// Virtual particle: as wall_corner_start, at the end of its segment.
struct wall_corner_end {
  using type = matrix2;
  static constexpr std::string_view label = "wall_corner_end";
};

/// Fluid correction matrix L = M⁻¹ of the corrected gradients (scheme.md §10, seed eq. 13).
struct correction_matrix {
  using type = matrix2;
  static constexpr std::string_view label = "correction_matrix";
};
/// Bed curvature tensor K (scheme.md §8.4, seed eq. 4).
struct bed_curvature {
  using type = matrix2;
  static constexpr std::string_view label = "bed_curvature";
};

}  // namespace swsph::components
