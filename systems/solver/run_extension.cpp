/// \file run_extension.cpp
/// The case of an extended run and its checks.

#include "systems/solver/run_extension.hpp"

#include <algorithm>
#include <cmath>

#include "engine/error.hpp"
#include "systems/output/atomic_file.hpp"

namespace swsph::systems {

namespace {

/// The output stops of `c` up to `t` (inclusive, relative tolerance 1e-9).
std::vector<double> stops_until(const case_config& c, double t) {
  std::vector<double> r;
  for (double s : output_stops(c))
    if (s <= t + 1e-9 * std::max(1.0, std::abs(t))) r.push_back(s);
  return r;
}

bool same_times(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](double x, double y) {
           return std::abs(x - y) <= 1e-9 * std::max(1.0, std::abs(x));
         });
}

std::string list_text(const std::vector<double>& v) {
  std::string s = "[";
  for (double x : v) s += (s.size() > 1 ? ", " : "") + format_exact(x);
  return s + "]";
}

}  // namespace

const std::vector<std::string>& extendable_keys() {
  static const std::vector<std::string> keys{"time.end", "time.output_interval", "time.output_times",
                                             "output.vtu_times"};
  return keys;
}

case_config extended_case(const case_config& saved, const std::vector<std::string>& changes) {
  const auto& keys = extendable_keys();
  for (const auto& ch : changes) {
    const auto key = ch.substr(0, ch.find('='));
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
      std::string allowed;
      for (const auto& k : keys) allowed += (allowed.empty() ? "" : ", ") + k;
      throw engine::input_error("--set '" + ch +
                                "' cannot change a restarted run (the checkpoint carries the " +
                                "case); a restart may change only " + allowed + " (--end T sets time.end)");
    }
  }
  auto overrides = saved.overrides;
  overrides.insert(overrides.end(), changes.begin(), changes.end());
  auto c = load_case_text(saved.source, saved.path, overrides);
  // time.output_times adds to the checkpoint's (the frames written stay), and the old end stays an output
  // time when the run goes on past it: its frame is written, and the run stepped onto it.
  auto times = saved.output_times;
  times.insert(times.end(), c.output_times.begin(), c.output_times.end());
  if (c.t_end > saved.t_end) times.push_back(saved.t_end);
  std::sort(times.begin(), times.end());
  times.erase(
      std::unique(times.begin(), times.end(),
                  [](double x, double y) { return std::abs(x - y) <= 1e-9 * std::max(1.0, std::abs(x)); }),
      times.end());
  if (!same_times(times, c.output_times)) {
    overrides.push_back("time.output_times=" + list_text(times));
    c = load_case_text(saved.source, saved.path, overrides);
  }
  return c;
}

void check_extension(const case_config& saved, const case_config& extended, double t_restart) {
  if (!(extended.t_end > t_restart * (1 + 1e-12)))
    throw engine::input_error("--end " + format_exact(extended.t_end) + ": the checkpoint is at t = " +
                              format_exact(t_restart) + " s; the end of a continued run must be later");
  const auto before = stops_until(saved, t_restart), now = stops_until(extended, t_restart);
  if (!same_times(before, now))
    throw engine::input_error("a restart at t = " + format_exact(t_restart) +
                              " s cannot change the output times up to then (their frames are written): the "
                              "checkpoint's are " +
                              list_text(before) + ", these would be " + list_text(now) +
                              "; keep time.output_interval and add times with time.output_times");
}

}  // namespace swsph::systems
