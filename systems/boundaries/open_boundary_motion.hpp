#pragma once
/// \file open_boundary_motion.hpp
/// System `open_boundary_motion` — buffer particles move only along their boundary's normal (scheme.md
/// §16.3): x_o ← x_o + Δt (û_o·n_k) n_k, with the step Δt^n just taken by the leap-frog.
///
/// Reads:  open_boundary/half_velocity_x, half_velocity_y, open_boundary_index; open_boundaries/config; the
///         clock (after leapfrog, which declares it written).
/// Writes: open_boundary/position_x, position_y.
/// Phase:  integrate.   Timing group: A(t).

#include "engine/system.hpp"

namespace swsph::systems {

/// The buffer-motion system.
class open_boundary_motion final : public engine::system {
 public:
  std::string name() const override { return "open_boundary_motion"; }
  engine::phase phase() const override { return engine::phase::integrate; }
  engine::timing_group group() const override { return engine::timing_group::acceleration; }
  void declare(engine::access& a) const override;
  void run(engine::step_context& ctx) override;
};

}  // namespace swsph::systems
