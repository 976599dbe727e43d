/// \file run_progress.cpp
/// Terminal line, heartbeat log lines and progress.json of a run.

#include "systems/output/run_progress.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <nlohmann/json.hpp>

#include "engine/error.hpp"
#include "systems/output/atomic_file.hpp"

namespace swsph::systems {

namespace {

/// Terminal redraw period [s of wall time].
constexpr double redraw_period = 0.25;

double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// Now in UTC as 2026-12-17T05:24:56Z.
std::string utc_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

/// A rate, 0 over no time.
double per_second(double amount, double seconds) { return seconds > 0 ? amount / seconds : 0.0; }

}  // namespace

std::string_view run_state_for_exit(int status) {
  if (status == 0) return "completed";
  if (status == 130 || status == 143) return "interrupted";
  return "failed";
}

run_progress::run_progress(options o, std::uint64_t step0, std::size_t particles)
    : o_(std::move(o)), path_(o_.out_dir + "/progress.json"), step0_(step0), beat_step_(step0) {
  if (!(o_.every_s > 0) || !std::isfinite(o_.every_s))
    throw engine::input_error("--progress-every must be a number of seconds > 0, got " +
                              format_exact(o_.every_s));
  if (!o_.log) o_.log = [](const std::string& line) { spdlog::info("{}", line); };
  if (!o_.wall_clock) o_.wall_clock = steady_seconds;
  t0_ = last_beat_ = last_draw_ = o_.wall_clock();
  last_ = {o_.t_start, 0.0, step0, particles};
  write_json(last_, t0_, "running", std::nullopt, 0.0, 0.0);
}

run_progress::~run_progress() { end(std::nullopt, last_); }

double run_progress::eta(double time, double now) const {
  const double done = time - o_.t_start, left = o_.t_end - time;
  if (left <= 0) return 0.0;
  if (done <= 0) return std::numeric_limits<double>::quiet_NaN();  // written as null
  return (now - t0_) * left / done;
}

void run_progress::after_step(double time, double dt, std::uint64_t step, std::size_t particles) {
  particle_steps_ += static_cast<double>(particles);
  const sample s{time, dt, step, particles};
  last_ = s;
  const double now = o_.wall_clock();
  if (o_.console && o_.terminal && now - last_draw_ >= redraw_period) {
    last_draw_ = now;
    const double el = now - t0_, e = eta(time, now);
    std::fprintf(stderr, "\r  t = %.4g / %.4g s  dt %.3g s  %zu particles  %.3g steps/s  ETA %.0f s   ", time,
                 o_.t_end, dt, particles, per_second(static_cast<double>(step - step0_), el),
                 std::isfinite(e) ? e : 0.0);
    drawn_ = true;
  }
  if (now - last_beat_ >= o_.every_s) heartbeat(s, now);
}

void run_progress::heartbeat(const sample& s, double now) {
  const double span = now - last_beat_;
  const double steps_rate = per_second(static_cast<double>(s.step - beat_step_), span);
  const double particle_rate = per_second(particle_steps_ - beat_particle_steps_, span);
  const double e = eta(s.time, now);
  ++heartbeats_;
  last_beat_ = now;
  beat_step_ = s.step;
  beat_particle_steps_ = particle_steps_;
  if (o_.console && !o_.terminal) {
    char line[320];
    std::snprintf(line, sizeof line,
                  "progress: t = %.6g / %.6g s, step %llu, dt %.3g s, %zu particles, %.3g steps/s, "
                  "%.3g particle-steps/s, ETA %s",
                  s.time, o_.t_end, static_cast<unsigned long long>(s.step), s.dt, s.particles, steps_rate,
                  particle_rate,
                  std::isfinite(e) ? (std::to_string(std::llround(e)) + " s").c_str() : "unknown");
    o_.log(line);
  }
  try {
    write_json(s, now, "running", std::nullopt, steps_rate, particle_rate);
  } catch (const engine::input_error& err) {
    spdlog::warn("{}", err.what());  // progress is a report: a full disk must not stop the run here
  }
}

void run_progress::frame_written(std::size_t frame, double t) {
  frame_ = frame;
  frame_time_ = t;
}

void run_progress::clear_line() {
  if (!drawn_) return;
  std::fprintf(stderr, "\r%100s\r", "");
  drawn_ = false;
}

void run_progress::finish(int exit_status, double time, double dt, std::uint64_t step,
                          std::size_t particles) {
  end(exit_status, {time, dt, step, particles});
}

void run_progress::end(std::optional<int> exit_status, const sample& s) {
  if (finished_) return;
  finished_ = true;
  clear_line();
  const double now = o_.wall_clock(), el = now - t0_;
  try {
    write_json(s, now, exit_status ? run_state_for_exit(*exit_status) : "failed", exit_status,
               per_second(static_cast<double>(s.step - step0_), el), per_second(particle_steps_, el));
  } catch (const std::exception& err) {
    spdlog::error("{}", err.what());
  }
}

void run_progress::write_json(const sample& s, double now, std::string_view state,
                              std::optional<int> exit_status, double steps_rate, double particle_rate) const {
  nlohmann::ordered_json j;
  j["case"] = o_.case_name;
  j["state"] = state;
  j["exit_status"] = exit_status ? nlohmann::ordered_json(*exit_status) : nlohmann::ordered_json(nullptr);
  j["time"] = s.time;
  j["end_time"] = o_.t_end;
  j["dt"] = s.dt;
  j["step"] = s.step;
  j["particles"] = s.particles;
  j["steps_per_second"] = steps_rate;
  j["particle_steps_per_second"] = particle_rate;
  // NaN is written as null: unknown before any progress, and for a run that ended early.
  const bool on_track = state == "running" || state == "completed";
  j["eta_seconds"] = on_track ? eta(s.time, now) : std::numeric_limits<double>::quiet_NaN();
  j["wall_seconds"] = now - t0_;
  j["frame"] = frame_ ? nlohmann::ordered_json(*frame_) : nlohmann::ordered_json(nullptr);
  j["frame_time"] = frame_ ? nlohmann::ordered_json(frame_time_) : nlohmann::ordered_json(nullptr);
  j["updated"] = utc_now();
  write_file_atomically(path_, [&](std::ostream& os) { os << j.dump(2) << "\n"; });
}

}  // namespace swsph::systems
