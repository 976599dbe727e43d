#pragma once
/// \file open_boundary.hpp
/// Columns of the open-boundary buffer set (scheme.md §2, §16), tags only. The buffer set also carries the
/// fluid tags it shares with the fluid (position, velocity, half velocity, mass, depth, density, smoothing
/// length, reference depth and smoothing length), so a particle crossing the boundary keeps its state.

#include <cstdint>
#include <string_view>

#include "engine/real.hpp"

namespace swsph::components {

/// Index of the open boundary (in the case's order) a buffer particle belongs to.
struct open_boundary_index {
  using type = std::uint32_t;
  static constexpr std::string_view label = "open_boundary_index";
};

/// Lateral spacing of the buffer particle's slot along the boundary [m] (its mass is ρw d Δ_k Δ_lateral).
struct open_boundary_lateral_spacing {
  using type = real;
  static constexpr std::string_view label = "open_boundary_lateral_spacing";
};

}  // namespace swsph::components
