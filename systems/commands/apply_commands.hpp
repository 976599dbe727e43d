#pragma once
/// \file apply_commands.hpp
/// System `apply_commands` — the barrier at which deferred particle creations and deletions (pushed to the
/// command buffer by non-structural systems) take effect.
///
/// Reads/writes: every column of the listed sets (structural: a barrier).
/// Phase: topology.   Timing group: other.   Equation: none (bookkeeping).

#include <string>
#include <vector>

#include "engine/system.hpp"

namespace swsph::systems {

/// Applies the command buffer.
class apply_commands final : public engine::system {
 public:
  /// Applies commands that touch any of `sets`.
  explicit apply_commands(std::vector<std::string> sets) : sets_(std::move(sets)) {}
  std::string name() const override { return "apply_commands"; }
  engine::phase phase() const override { return engine::phase::topology; }
  void declare(engine::access& a) const override {
    for (const auto& s : sets_) a.structural(s);
  }
  void run(engine::step_context& ctx) override;

 private:
  std::vector<std::string> sets_;
};

}  // namespace swsph::systems
