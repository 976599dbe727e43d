#pragma once
/// \file buffer_view.hpp
/// Read access to the open-boundary buffer particles for the passes in which they act on the fluid
/// (scheme.md §7, §11.5, §11.6): the density sum and α (kernel h_i of the fluid particle), the momentum and
/// the continuity rate. Buffer particles are sources only: they receive no force; their state is set by
/// open_boundary_state. Ω of a buffer particle is 1 (α_o = d_m ρ_o).

#include <span>

#include "engine/access.hpp"
#include "engine/neighbour_list.hpp"
#include "engine/real.hpp"
#include "engine/step_context.hpp"

namespace swsph::systems {

/// The buffer columns the fluid passes read.
struct buffer_view {
  std::span<const real> x, y;  ///< positions
  std::span<const real> u, v;  ///< synchronised velocity
  std::span<const real> m;     ///< mass
  std::span<const real> d;     ///< depth
  std::span<const real> h;     ///< smoothing length (fluid scale c_h·Δ)
  const engine::neighbour_list* list = nullptr;  ///< fluid -> buffer, r < κ h_i
};

/// Declares the reads of the buffer columns and of the fluid -> buffer list.
void declare_buffer_reads(engine::access& a);
/// The buffer columns and list, read through the context (which checks the declaration).
buffer_view read_buffer(engine::step_context& ctx);

}  // namespace swsph::systems
