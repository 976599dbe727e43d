#pragma once
/// \file wall_crossing_check.hpp
/// System `wall_crossing_check` — asserts the walls hold: after the drift, every fluid particle's step
/// x^n → x^{n+1} (x^n = x^{n+1} − Δt û^{n+1/2}) is tested against every wall segment of the case (in 1-D
/// against the wall points); crossings are counted and reported as the counter `wall_crossings`, which the
/// case metrics turn into the metric of that name (the validation tests require 0).
///
/// Reads:  fluid/position_x, position_y, half_velocity_x, half_velocity_y; resource walls/segments; the clock.
/// Writes: nothing (a check). Phase: integrate (after leapfrog). Timing group: other.

#include <vector>

#include "engine/system.hpp"

namespace swsph::systems {

/// A wall segment for the crossing test (x0 == x1, y0 == y1 for a 1-D wall point).
struct wall_line {
  double x0, y0, x1, y1;  ///< end points
};

/// Whether the segment p → q crosses (or touches) any wall segment; a 1-D wall point is crossed when p and q
/// lie on different sides of it (or on it). Used by splitting and merging to never act across a wall.
bool segment_crosses_walls(const std::vector<wall_line>& walls, double px, double py, double qx, double qy);

/// Resource name of the segments.
inline constexpr const char* wall_segments_resource = "walls/segments";

/// The crossing check.
class wall_crossing_check final : public engine::system {
 public:
  std::string name() const override { return "wall_crossing_check"; }
  engine::phase phase() const override { return engine::phase::integrate; }
  void declare(engine::access& a) const override;
  void run(engine::step_context& ctx) override;
};

}  // namespace swsph::systems
