#pragma once
/// \file profiler.hpp
/// Per-system timing as a scheduler observer: calls, total, min, max and share of the step time for each
/// system, grouped into the seed paper's columns R(t) search, C(t) depth, A(t) acceleration/velocity/
/// position, plus "other"; counters reported by systems (Newton iterations) beside them; an optional
/// Chrome-trace JSON (chrome://tracing, Perfetto) of every node execution.

#include <chrono>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "engine/observer.hpp"
#include "engine/phase.hpp"

namespace swsph::engine {

/// Timing of one system.
struct system_timing {
  std::string name;       ///< system name
  timing_group group;     ///< R/C/A/other
  std::uint64_t calls = 0;
  double total_s = 0.0;   ///< summed wall time
  double min_s = 0.0;     ///< fastest call
  double max_s = 0.0;     ///< slowest call
};

/// A counter reported by systems, accumulated over steps.
struct counter_stat {
  double total = 0.0;       ///< sum of reported values
  std::uint64_t reports = 0;  ///< number of reports
  double max = 0.0;         ///< largest single report
};

/// The profiler observer.
class profiler final : public observer {
 public:
  /// Enables recording of Chrome-trace events (kept in memory until write_chrome_trace).
  void enable_trace(bool on) { trace_ = on; }
  /// Forgets everything measured so far (e.g. after warm-up steps).
  void reset();

  void on_prepare(const pipeline& p) override;
  void on_step_begin() override;
  void on_step_end() override;
  void on_entry(std::size_t node, const system& s) override;
  void on_exit(std::size_t node, const system& s) override;
  void on_counter(std::size_t node, std::string_view name, double value) override;

  /// Per-system timings, in node order.
  const std::vector<system_timing>& systems() const { return systems_; }
  /// Steps measured.
  std::uint64_t steps() const { return steps_; }
  /// Wall time of all measured steps (first node entry to last node exit, scheduler overhead included).
  double step_total_s() const { return step_total_s_; }
  /// Summed system time of a group.
  double group_total_s(timing_group g) const;
  /// Counters by name.
  const std::map<std::string, counter_stat>& counters() const { return counters_; }
  /// The table: one row per system, then the R/C/A/other grouping and counters.
  std::string table() const;
  /// Writes the Chrome-trace JSON to `path`; throws input_error if it cannot be written.
  void write_chrome_trace(const std::string& path) const;

 private:
  using clock = std::chrono::steady_clock;
  struct trace_event {
    std::size_t node;
    std::uint32_t thread;
    double begin_us, dur_us;
  };
  std::uint32_t thread_slot();
  std::vector<system_timing> systems_;
  std::vector<clock::time_point> started_;
  std::map<std::string, counter_stat> counters_;
  std::uint64_t steps_ = 0;
  double step_total_s_ = 0.0;
  clock::time_point step_begin_;
  clock::time_point origin_ = clock::now();
  bool trace_ = false;
  std::vector<trace_event> events_;
  std::vector<std::size_t> thread_ids_;
  std::mutex mutex_;
};

}  // namespace swsph::engine
