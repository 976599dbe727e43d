#pragma once
/// \file neighbours.hpp
/// Names of the neighbour-list resources written by the neighbour search (tags only, no logic).

#include <string_view>

namespace swsph::components {

/// Standard particle-set names.
namespace sets {
inline constexpr std::string_view fluid = "fluid";
inline constexpr std::string_view virtual_boundary = "virtual";
inline constexpr std::string_view open_boundary = "open_boundary";
inline constexpr std::string_view bed = "bed";
}  // namespace sets

/// Neighbour-list resource names.
namespace neighbours {
/// fluid -> fluid, symmetric criterion r < κ·max(h_i, h_j).
inline constexpr std::string_view fluid_fluid = "neighbours/fluid_fluid";
/// fluid -> virtual boundary particles, r < κ·h_i (images of farther ones lie outside the support).
inline constexpr std::string_view fluid_virtual = "neighbours/fluid_virtual";
/// fluid -> open-boundary buffer particles, r < κ·h_i.
inline constexpr std::string_view fluid_open_boundary = "neighbours/fluid_open_boundary";
/// fluid -> bed particles, r < κ·h_b (the bed particle's own smoothing length).
inline constexpr std::string_view fluid_bed = "neighbours/fluid_bed";
}  // namespace neighbours

}  // namespace swsph::components
