#pragma once
/// \file system.hpp
/// A system: one stage of the step. It declares its accesses once, states its phase and timing group, and
/// runs on the step context (never calling OpenMP/TBB directly).

#include <istream>
#include <ostream>
#include <string>

#include "engine/access.hpp"
#include "engine/phase.hpp"

namespace swsph::engine {

class step_context;
class world;

/// Base of every system.
class system {
 public:
  virtual ~system() = default;
  /// Unique name in a pipeline (snake_case).
  virtual std::string name() const = 0;
  /// Where in the step it runs.
  virtual engine::phase phase() const = 0;
  /// R/C/A column of the profiler table.
  virtual timing_group group() const { return timing_group::other; }
  /// One line of configuration shown under the name in the DOT graph and the schedule (e.g. the stabiliser
  /// of internal_forces); empty for most systems.
  virtual std::string detail() const { return {}; }
  /// Declares reads, writes and structural changes.
  virtual void declare(access& a) const = 0;
  /// Creates the resources and columns it owns in `w` (called once before the first step).
  virtual void attach(world& w) { (void)w; }
  /// Does the work of one step.
  virtual void run(step_context& ctx) = 0;
  /// Writes state kept between steps outside the stores (checkpoints); most systems keep none.
  virtual void save_state(std::ostream& os) const { (void)os; }
  /// Restores what save_state wrote.
  virtual void load_state(std::istream& is) { (void)is; }
};

}  // namespace swsph::engine
