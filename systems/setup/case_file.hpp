#pragma once
/// \file case_file.hpp
/// Case files (`cases/<name>/case.toml`, toml++), read strictly: every key is known, typed and range
/// checked, and every error names the file, the key and the expected form. Nothing the user wrote wrongly
/// is silently defaulted; keys the user did not write take the documented defaults.
///
/// Tables and keys (this version):
///   [case]      name (string), description (string, optional), dimension (1 or 2)
///   [domain]    x = [min, max], y = [min, max] (2-D only)
///   [time]      end (s, > 0), output_interval (s, > 0, default end)
///   [numerics]  kernel (cubic_spline | quadratic | quartic_spline | quintic_spline | gaussian |
///               super_gaussian | bell; default cubic_spline), h_over_dx (> 0, default 1.2),
///               sort_every (steps, >= 0, default 20), sort_displacement (fraction of a cell, >= 0, default 0.5)
///   [[fluid]]   x = [min, max], y = [min, max] (2-D), spacing (> 0), depth (>= 0) or surface (m),
///               velocity = [u, v] (default [0, 0])
/// Command-line overrides `--set table.key=value` are applied before validation (value parsed as TOML,
/// or taken as a string when it is not valid TOML).

#include <optional>
#include <string>
#include <vector>

namespace swsph::systems {

/// A rectangular block of fluid on the generator lattice (scheme.md §4).
struct fluid_block {
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;  ///< extent [m]
  double spacing = 0;                                 ///< requested spacing Δ [m]
  std::optional<double> depth;                        ///< depth [m], or
  std::optional<double> surface;                      ///< free-surface elevation η [m]
  double u = 0, v = 0;                                ///< initial velocity [m/s]
};

/// A parsed, validated case.
struct case_config {
  std::string path;         ///< file it came from
  std::string name;         ///< [case].name
  std::string description;  ///< [case].description
  int dimension = 2;        ///< 1 or 2
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;  ///< domain
  double t_end = 0;             ///< end time [s]
  double output_interval = 0;   ///< output interval [s]
  std::string kernel = "cubic_spline";  ///< kernel name
  double h_over_dx = 1.2;       ///< smoothing-length coefficient c_h
  int sort_every = 20;          ///< cell re-sort every N steps
  double sort_displacement = 0.5;  ///< or when a particle moved this fraction of a cell
  std::vector<fluid_block> fluid;  ///< fluid blocks
};

/// Reads and validates `path` with `overrides` ("table.key=value"); throws engine::input_error.
case_config load_case(const std::string& path, const std::vector<std::string>& overrides = {});

}  // namespace swsph::systems
