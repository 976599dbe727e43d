#pragma once
/// \file wall_crossing_check.hpp
/// System `wall_crossing_check` — asserts the walls hold: after the step's drift and its topology changes
/// (splitting, merging, open-boundary exchange), every fluid particle's path x^n → x^{n+1} (x^n: the
/// step_start columns the leap-frog writes; a daughter or merged particle starts from its parent's x^n) is
/// tested against the wall segments near it (the wall grid, systems/boundaries/wall_grid.hpp; 1-D: the
/// wall points). Paths that cross or touch a wall are counted and reported as the counter `wall_crossings`,
/// which the case metrics turn into the metric of that name; the leap-frog's wall guard keeps it at 0, and
/// a run with a crossing ends with the lost-water exit status (apps/swsph).
///
/// Reads:  fluid/position_x, position_y, step_start_x, step_start_y, particle_id; resource walls/grid; the clock.
/// Writes: nothing (a check). Phase: topology (after the structural systems). Timing group: other.

#include "engine/system.hpp"
#include "systems/boundaries/wall_grid.hpp"

namespace swsph::systems {

/// The crossing check.
class wall_crossing_check final : public engine::system {
 public:
  std::string name() const override { return "wall_crossing_check"; }
  engine::phase phase() const override { return engine::phase::topology; }
  void declare(engine::access& a) const override;
  void run(engine::step_context& ctx) override;
};

}  // namespace swsph::systems
