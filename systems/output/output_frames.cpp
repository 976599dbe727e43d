/// \file output_frames.cpp
/// Frame numbers of the per-frame files and outputs.json.

#include "systems/output/output_frames.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "engine/error.hpp"
#include "systems/output/atomic_file.hpp"

namespace swsph::systems {

output_frames::output_frames(const case_config& c, std::string out_dir, double t_start)
    : case_name_(c.name), path_(std::move(out_dir) + "/outputs.json") {
  times_.push_back(0.0);
  for (double t : output_stops(c))
    if (t > 1e-9 * std::max(1.0, c.t_end)) times_.push_back(t);  // an output time of 0 is frame 0
  series_.emplace_back("mass_balance.csv", "one per frame (column time)");
  if (!c.gauges.empty()) series_.emplace_back("gauges.csv", "one per frame (column time)");
  for (const auto& p : c.probes)
    series_.emplace_back("probe_" + p.name + ".csv", "one per frame and probe point (column time)");
  if (c.splitting.enabled || c.merging.enabled)
    series_.emplace_back("particle_count.csv", "one per frame (column time), written at the end");
  if (t_start > 0) read_earlier(t_start);
}

double output_frames::tolerance() const { return 1e-9 * std::max(1.0, times_.back()); }

bool output_frames::is_output_time(double t) const {
  const auto it = std::lower_bound(times_.begin(), times_.end(), t - tolerance());
  return it != times_.end() && std::abs(*it - t) <= tolerance();
}

std::size_t output_frames::frame_at(double t) const {
  return static_cast<std::size_t>(std::lower_bound(times_.begin(), times_.end(), t - tolerance()) -
                                  times_.begin());
}

std::string output_frames::file_name(std::string_view stem, std::size_t k, std::string_view ext) {
  char number[32];
  std::snprintf(number, sizeof number, "_%04zu.", k);
  return std::string(stem) + number + std::string(ext);
}

void output_frames::add_file(double t, const std::string& file) {
  const std::size_t k = frame_at(t);
  if (frames_.empty() || frames_.back().index != k || std::abs(frames_.back().time - t) > tolerance())
    frames_.push_back({k, t, is_output_time(t), {}});
  auto& files = frames_.back().files;
  if (std::find(files.begin(), files.end(), file) == files.end()) files.push_back(file);
}

void output_frames::add_running_maximum(const std::string& file) {
  if (std::find(maxima_.begin(), maxima_.end(), file) == maxima_.end()) maxima_.push_back(file);
}

void output_frames::read_earlier(double t_start) {
  std::error_code ec;
  if (!std::filesystem::exists(path_, ec)) return;  // a restart into a new directory
  std::ifstream is(path_);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(is);
    for (const auto& f : j.at("frames")) {
      frame fr{f.at("frame").get<std::size_t>(), f.at("time").get<double>(), f.value("output_time", true),
               f.at("files").get<std::vector<std::string>>()};
      if (fr.time > t_start + tolerance() || !fr.output_time) continue;  // to be written again
      if (!is_output_time(fr.time) || fr.index != frame_at(fr.time))
        throw engine::input_error(
            "frame " + std::to_string(fr.index) + " at t = " + format_exact(fr.time) + " s is not frame " +
            std::to_string(fr.index) +
            " of this run's output times (were the output times up to the restart changed?)");
      frames_.push_back(std::move(fr));
    }
    for (const auto& m : j.value("running_maxima", nlohmann::json::array()))
      add_running_maximum(m.get<std::string>());
  } catch (const nlohmann::json::exception& e) {
    throw engine::input_error("'" + path_ + "' is not an outputs.json written by swsph: " + e.what());
  } catch (const engine::input_error& e) {
    throw engine::input_error("'" + path_ + "': " + e.what());
  }
}

void output_frames::write() const {
  nlohmann::ordered_json j;
  j["case"] = case_name_;
  j["numbering"] =
      "frame k is the k-th output time (output_times[k]); frame 0 is t = 0; every per-frame file of frame k "
      "carries the number k";
  j["output_times"] = times_;
  auto& frames = j["frames"] = nlohmann::ordered_json::array();
  for (const auto& f : frames_) {
    nlohmann::ordered_json e;
    e["frame"] = f.index;
    e["time"] = f.time;
    if (!f.output_time) e["output_time"] = false;
    e["files"] = f.files;
    frames.push_back(std::move(e));
  }
  auto& series = j["series"] = nlohmann::ordered_json::array();
  for (const auto& [file, rows] : series_) series.push_back({{"file", file}, {"rows", rows}});
  j["running_maxima"] = maxima_;
  write_file_atomically(path_, [&](std::ostream& os) { os << j.dump(1) << "\n"; });
}

bool keep_series_before(const std::string& csv_path, const std::string& header, double t) {
  std::ifstream in(csv_path);
  std::string line;
  if (!in || !std::getline(in, line) || line != header) return false;
  std::vector<std::string> kept{line};
  const double tol = 1e-9 * std::max(1.0, std::abs(t));
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (!(std::strtod(line.c_str(), nullptr) < t - tol)) break;
    kept.push_back(line);
  }
  in.close();
  write_file_atomically(csv_path, [&](std::ostream& os) {
    for (const auto& l : kept) os << l << '\n';
  });
  return true;
}

}  // namespace swsph::systems
