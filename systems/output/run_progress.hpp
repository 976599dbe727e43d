#pragma once
/// \file run_progress.hpp
/// How far a run has got, for a person at a terminal and for a batch job nobody watches:
///  - on a terminal, one line updated in place a few times a second;
///  - otherwise a heartbeat log line at least every `every_s` seconds of wall time (the first after
///    `every_s`), with the simulated time, dt, particles, steps/s, particle-steps/s and the ETA;
///  - always (also with the console silenced) `progress.json` in the output directory, replaced atomically
///    (tmp + rename, so a reader sees the previous or the next file, never half of one) at the start, at
///    every heartbeat and at the end, with the same fields plus the state and, at the end, the exit status.
///
/// progress.json (keys in this order): case, state (running | completed | interrupted | failed), exit_status
/// (null while running), time, end_time, dt [s], step, particles (fluid), steps_per_second and
/// particle_steps_per_second (over the wall time since the previous heartbeat; at the end, over the whole
/// run), eta_seconds (wall time since the start × simulated time left / simulated time done; null before
/// any progress, 0 at the end), wall_seconds (since the start of this process's run), frame and frame_time
/// (the last output frame written, null before the first), updated (UTC, ISO 8601).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

namespace swsph::systems {

/// The state progress.json reports for a run that ended with exit status `status`: 0 completed, 130
/// (SIGINT) and 143 (SIGTERM) interrupted, anything else failed.
std::string_view run_state_for_exit(int status);

/// Progress reporting of one run (console and progress.json).
class run_progress {
 public:
  /// What to report and where.
  struct options {
    std::string out_dir;    ///< progress.json goes here
    std::string case_name;  ///< reported as "case"
    double t_start = 0;     ///< simulated time at the start (a restart's time)
    double t_end = 0;       ///< simulated end time
    double every_s = 30;    ///< heartbeat period [s of wall time], > 0
    bool console = true;    ///< false (--quiet): nothing on the console, progress.json still written
    bool terminal = false;  ///< the console is a terminal: an in-place line instead of heartbeat lines
    /// Where heartbeat lines go (default spdlog::info).
    std::function<void(const std::string&)> log;
    /// Wall seconds since an arbitrary origin (default std::chrono::steady_clock), for tests.
    std::function<double()> wall_clock;
  };

  /// Starts reporting at step `step0` with `particles` fluid particles: writes progress.json (state
  /// running). Throws engine::input_error for a non-positive every_s or if progress.json cannot be written.
  run_progress(options o, std::uint64_t step0, std::size_t particles);
  /// A report never finished (an exception escaped the run) ends as failed, with an unknown exit status.
  ~run_progress();
  run_progress(const run_progress&) = delete;
  run_progress& operator=(const run_progress&) = delete;

  /// After every step (cheap unless a redraw or heartbeat is due): the clock and the fluid count now.
  void after_step(double time, double dt, std::uint64_t step, std::size_t particles);
  /// Records that output frame `frame` (at simulated time `t`) has been written.
  void frame_written(std::size_t frame, double t);
  /// Erases the in-place terminal line, if drawn, before other console output.
  void clear_line();
  /// Ends the report: progress.json gets the state of `exit_status` and the status itself. Idempotent
  /// (the first call counts). Never throws (a failure to write is logged).
  void finish(int exit_status, double time, double dt, std::uint64_t step, std::size_t particles);
  /// Heartbeats so far (log lines on a non-terminal console, or progress.json rewrites).
  std::size_t heartbeats() const { return heartbeats_; }
  /// Path of progress.json.
  const std::string& path() const { return path_; }

 private:
  struct sample {
    double time = 0, dt = 0;
    std::uint64_t step = 0;
    std::size_t particles = 0;
  };
  void heartbeat(const sample& s, double now);
  void end(std::optional<int> exit_status, const sample& s);
  void write_json(const sample& s, double now, std::string_view state, std::optional<int> exit_status,
                  double steps_rate, double particle_rate) const;
  double eta(double time, double now) const;

  options o_;
  std::string path_;
  double t0_ = 0;                   // wall clock at the start
  double last_beat_ = 0;            // wall clock at the last heartbeat
  double last_draw_ = 0;            // wall clock at the last terminal redraw
  std::uint64_t step0_ = 0;         // step at the start
  std::uint64_t beat_step_ = 0;     // step at the last heartbeat
  double particle_steps_ = 0;       // Σ particles over the steps since the start
  double beat_particle_steps_ = 0;  // the same at the last heartbeat
  std::size_t heartbeats_ = 0;
  bool drawn_ = false, finished_ = false;
  std::optional<std::size_t> frame_;
  double frame_time_ = 0;
  sample last_{};  // the last step seen, for the destructor
};

}  // namespace swsph::systems
