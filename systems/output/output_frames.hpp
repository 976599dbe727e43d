#pragma once
/// \file output_frames.hpp
/// The one numbering of a run's per-frame files. Frame k is the k-th output time of the case (its
/// output_stops), frame 0 the initial state at t = 0; every per-frame file (fluid_NNNN.vtu,
/// particles_NNNN.csv, depth_NNNN.asc, speed_NNNN.asc, and any other map written per output) takes its
/// number from frame_at(t) and its name from file_name(), so files of one frame share one number whichever
/// of them a case writes, and a restart continues the numbering.
///
/// outputs.json, rewritten atomically after every frame, is the statement of what each frame is:
///   {"case": name, "numbering": text, "output_times": [t0 = 0, t1, ...] (every frame of the case, index =
///    frame), "frames": [{"frame": k, "time": t, "files": [...]}, ...] (the frames written so far, in order;
///    a snapshot at a time that is no output time, written when a run fails, has "output_time": false and
///    the number of the next output time), "series": [{"file": f, "rows": text}, ...] (the files that grow by
///    rows at the output times: gauges.csv, mass_balance.csv, probe_<name>.csv, particle_count.csv),
///    "running_maxima": [...] (files that hold maxima over every frame so far)}.
/// A restart into the same directory keeps the frames of its outputs.json up to the restart time.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "systems/setup/case_file.hpp"

namespace swsph::systems {

/// The frames of a run and their files.
class output_frames {
 public:
  /// One frame written.
  struct frame {
    std::size_t index = 0;           ///< frame number
    double time = 0;                 ///< simulated time [s]
    bool output_time = true;         ///< false for a snapshot at a failure
    std::vector<std::string> files;  ///< file names, relative to the output directory
  };

  /// The frames of case `c` writing into `out_dir`, starting at simulated time `t_start` (0, or a restart's
  /// time: the frames of `out_dir`/outputs.json up to t_start are kept; a file that cannot be read as one
  /// written by swsph is an input_error naming it).
  output_frames(const case_config& c, std::string out_dir, double t_start);

  /// Every output time of the case, frame 0 (t = 0) first.
  const std::vector<double>& output_times() const { return times_; }
  /// Whether `t` is one of the output times (relative tolerance 1e-9).
  bool is_output_time(double t) const;
  /// The frame of time `t`: its index among the output times, or for a time that is none (a failure
  /// snapshot) the index of the next output time.
  std::size_t frame_at(double t) const;
  /// The file name of frame `k`: "<stem>_NNNN.<ext>" (at least 4 digits), e.g. ("fluid", 3, "vtu") →
  /// fluid_0003.vtu.
  static std::string file_name(std::string_view stem, std::size_t k, std::string_view ext);

  /// Records `file` as part of the frame at time `t` (opening the frame if it is new; frames are opened
  /// in time order). Nothing is written until write().
  void add_file(double t, const std::string& file);
  /// Records a file holding maxima over every frame so far (listed once).
  void add_running_maximum(const std::string& file);
  /// Writes outputs.json (tmp + rename); throws engine::input_error naming the file if it cannot.
  void write() const;
  /// The frames written so far.
  const std::vector<frame>& frames() const { return frames_; }
  /// The files of running maxima (kept from outputs.json by a restart, then those recorded).
  const std::vector<std::string>& running_maxima() const { return maxima_; }
  /// Path of outputs.json.
  const std::string& path() const { return path_; }

 private:
  void read_earlier(double t_start);
  double tolerance() const;

  std::string case_name_;
  std::string path_;
  std::vector<double> times_;
  std::vector<std::pair<std::string, std::string>> series_;  // file, what its rows are
  std::vector<std::string> maxima_;
  std::vector<frame> frames_;
};

/// A restart at time `t` into a directory that holds the series file `csv_path` (a header, then rows whose
/// first cell is the time) from an earlier run: if the file's first line is `header`, keeps it and the rows
/// before `t` (relative tolerance 1e-9), drops the rest (the restarted run writes them again) and returns
/// true, so the run appends; otherwise (no such file, or another header) returns false and leaves it.
/// Throws engine::input_error naming the file if it cannot be rewritten.
bool keep_series_before(const std::string& csv_path, const std::string& header, double t);

}  // namespace swsph::systems
