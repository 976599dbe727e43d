/// \file profiler.cpp
/// The profiler observer, its table and Chrome-trace output.

#include "engine/profiler.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <functional>
#include <thread>

#include "engine/error.hpp"
#include "engine/pipeline.hpp"
#include "engine/system.hpp"

namespace swsph::engine {

void profiler::reset() {
  std::lock_guard lock(mutex_);
  for (auto& s : systems_) s = system_timing{s.name, s.group};
  counters_.clear();
  steps_ = 0;
  step_total_s_ = 0.0;
  events_.clear();
}

void profiler::on_prepare(const pipeline& p) {
  std::lock_guard lock(mutex_);
  systems_.clear();
  for (const auto& n : p.nodes()) systems_.push_back(system_timing{n.sys->name(), n.sys->group()});
  started_.assign(systems_.size(), clock::now());
}

void profiler::on_step_begin() { step_begin_ = clock::now(); }

void profiler::on_step_end() {
  step_total_s_ += std::chrono::duration<double>(clock::now() - step_begin_).count();
  ++steps_;
}

void profiler::on_entry(std::size_t node, const system&) { started_[node] = clock::now(); }

void profiler::on_exit(std::size_t node, const system&) {
  const auto end = clock::now();
  const double dt = std::chrono::duration<double>(end - started_[node]).count();
  auto& t = systems_[node];  // only this node's thread touches its slot
  t.min_s = t.calls ? std::min(t.min_s, dt) : dt;
  t.max_s = std::max(t.max_s, dt);
  t.total_s += dt;
  ++t.calls;
  if (trace_) {
    const double b = std::chrono::duration<double, std::micro>(started_[node] - origin_).count();
    const auto slot = thread_slot();
    std::lock_guard lock(mutex_);
    events_.push_back({node, slot, b, dt * 1e6});
  }
}

void profiler::on_counter(std::size_t, std::string_view name, double value) {
  std::lock_guard lock(mutex_);
  auto& c = counters_[std::string(name)];
  c.total += value;
  c.max = c.reports ? std::max(c.max, value) : value;
  ++c.reports;
}

std::uint32_t profiler::thread_slot() {
  const auto h = std::hash<std::thread::id>{}(std::this_thread::get_id());
  std::lock_guard lock(mutex_);
  for (std::size_t i = 0; i < thread_ids_.size(); ++i)
    if (thread_ids_[i] == h) return static_cast<std::uint32_t>(i);
  thread_ids_.push_back(h);
  return static_cast<std::uint32_t>(thread_ids_.size() - 1);
}

double profiler::group_total_s(timing_group g) const {
  double s = 0.0;
  for (const auto& t : systems_)
    if (t.group == g && !t.name.empty()) s += t.total_s;
  return s;
}

std::string profiler::table() const {
  std::string out;
  char line[256];
  const double step = step_total_s_ > 0 ? step_total_s_ : 1.0;
  std::snprintf(line, sizeof line, "%-28s %5s %8s %11s %10s %10s %10s %7s\n", "system", "group", "calls",
                "total [s]", "mean [ms]", "min [ms]", "max [ms]", "share");
  out += line;
  for (const auto& t : systems_) {
    if (t.name.empty()) continue;
    std::snprintf(line, sizeof line, "%-28s %5s %8llu %11.4f %10.4f %10.4f %10.4f %6.1f%%\n", t.name.c_str(),
                  std::string(timing_group_name(t.group)).c_str(), static_cast<unsigned long long>(t.calls),
                  t.total_s, t.calls ? 1e3 * t.total_s / static_cast<double>(t.calls) : 0.0, 1e3 * t.min_s,
                  1e3 * t.max_s, 100.0 * t.total_s / step);
    out += line;
  }
  std::snprintf(line, sizeof line, "steps %llu, step time %.4f s (%.4f ms/step)\n",
                static_cast<unsigned long long>(steps_), step_total_s_,
                steps_ ? 1e3 * step_total_s_ / static_cast<double>(steps_) : 0.0);
  out += line;
  for (auto g : {timing_group::search, timing_group::depth, timing_group::acceleration, timing_group::other}) {
    const double s = group_total_s(g);
    std::snprintf(line, sizeof line, "  %-6s %11.4f s %6.1f%%\n",
                  (std::string(timing_group_name(g)) + "(t)").c_str(), s, 100.0 * s / step);
    out += line;
  }
  for (const auto& [name, c] : counters_) {
    std::snprintf(line, sizeof line, "  counter %-24s total %.0f, mean %.3f per report, max %.0f\n", name.c_str(),
                  c.total, c.reports ? c.total / static_cast<double>(c.reports) : 0.0, c.max);
    out += line;
  }
  return out;
}

void profiler::write_chrome_trace(const std::string& path) const {
  std::ofstream f(path);
  if (!f) throw input_error("cannot write Chrome trace '" + path + "'");
  f << "{\"traceEvents\":[\n";
  for (std::size_t i = 0; i < events_.size(); ++i) {
    const auto& e = events_[i];
    f << (i ? ",\n" : "") << "{\"name\":\"" << systems_[e.node].name << "\",\"cat\":\""
      << timing_group_name(systems_[e.node].group) << "\",\"ph\":\"X\",\"pid\":1,\"tid\":" << e.thread
      << ",\"ts\":" << e.begin_us << ",\"dur\":" << e.dur_us << "}";
  }
  f << "\n],\"displayTimeUnit\":\"ms\"}\n";
  if (!f) throw input_error("error while writing Chrome trace '" + path + "'");
}

}  // namespace swsph::engine
