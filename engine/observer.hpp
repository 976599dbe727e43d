#pragma once
/// \file observer.hpp
/// Scheduler observers (Taskflow-style on_entry/on_exit): profiling and tracing live here, not in systems.

#include <cstddef>
#include <string_view>

namespace swsph::engine {

class system;
class pipeline;

/// Receives scheduler events. on_entry/on_exit of one node never overlap; different nodes may (TBB).
class observer {
 public:
  virtual ~observer() = default;
  /// The scheduler prepared a plan for `p` (node indices refer to p.nodes()).
  virtual void on_prepare(const pipeline& p) { (void)p; }
  /// Before the first node of a step.
  virtual void on_step_begin() {}
  /// After the last node of a step.
  virtual void on_step_end() {}
  /// Node `node` (index in the pipeline) starts.
  virtual void on_entry(std::size_t node, const system& s) {
    (void)node;
    (void)s;
  }
  /// Node `node` finished.
  virtual void on_exit(std::size_t node, const system& s) {
    (void)node;
    (void)s;
  }
  /// A system reported a counter (e.g. Newton iterations).
  virtual void on_counter(std::size_t node, std::string_view name, double value) {
    (void)node;
    (void)name;
    (void)value;
  }
};

}  // namespace swsph::engine
