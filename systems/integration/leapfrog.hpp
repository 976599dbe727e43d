#pragma once
/// \file leapfrog.hpp
/// System `leapfrog` — variable-step leap-frog of the seed's eq. 9 (scheme.md §14):
///   û^{n+1/2} = û^{n-1/2} + ½(Δt^n + Δt^{n-1}) a^n,   u^{n+1} = û^{n+1/2} + ½Δt^n a^n,
///   x^{n+1} = x^n + Δt^n û^{n+1/2};   then t += Δt^n, Δt^{n-1} ← Δt^n, step += 1.
/// Depth and h are advanced by the depth system (predictor + Newton) at x^{n+1}.
///
/// Reads:  fluid/accel_x, accel_y, particle_id.
/// Writes: fluid/position_x, position_y, velocity_x, velocity_y, half_velocity_x, half_velocity_y; clock.
/// Phase:  integrate.   Timing group: A(t).
/// Choice (scheme.md §14, §21.7): the first kick is a half kick, û^{1/2} = u^0 + ½Δt^0 a^0 (Δt^{-1} = 0), in
/// both variable and fixed mode — the standard leap-frog start; the code uses a full kick in variable mode.
/// A non-finite position or velocity stops the run with the particle id, step and time.

#include "engine/system.hpp"

namespace swsph::systems {

/// The leap-frog system.
class leapfrog final : public engine::system {
 public:
  std::string name() const override { return "leapfrog"; }
  engine::phase phase() const override { return engine::phase::integrate; }
  engine::timing_group group() const override { return engine::timing_group::acceleration; }
  void declare(engine::access& a) const override;
  void run(engine::step_context& ctx) override;
};

}  // namespace swsph::systems
