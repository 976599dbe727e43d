#pragma once
/// \file tables.hpp
/// The per-table readers of the case file (systems/setup/case_file.cpp calls them in file order). Each reads
/// one table (or every table of one [[array]]) strictly into the case_config and throws input_error naming
/// the file and the key; `path` is the case file (messages, and the folder data files are resolved against).
/// Internal to the case reader.

#include <string>
#include <toml++/toml.h>

#include "systems/setup/case_file.hpp"
#include "systems/setup/case_reader/table_reader.hpp"

namespace swsph::systems::case_reader {

/// [case]: name, description, dimension.
void read_case_table(const std::string& path, const toml::table& tab, case_config& c);
/// [domain]: x, y.
void read_domain_table(const std::string& path, const toml::table& tab, case_config& c);
/// [time]: end, output_interval, output_times.
void read_time_table(const std::string& path, const toml::table& tab, case_config& c);
/// [physics]: gravity, water_density.
void read_physics_table(const std::string& path, const toml::table& tab, case_config& c);
/// [numerics]: kernel, stabiliser and the solver's numerical parameters.
void read_numerics_table(const std::string& path, const toml::table& tab, case_config& c);
/// [[fluid]] blocks (inside the domain).
void read_fluid_tables(const std::string& path, const toml::array& arr, case_config& c);
/// [[wall]] tables: straight segments (1-D: points) and polylines.
void read_wall_tables(const std::string& path, const toml::array& arr, case_config& c);
/// [bed] and its [[bed.block]] tables.
void read_bed_table(const std::string& path, const toml::table& tab, case_config& c);
/// [reference]: the analytical or measured reference of the metrics.
void read_reference_table(const std::string& path, const toml::table& tab, case_config& c);
/// [output]: VTU, rasters, gauge columns.
void read_output_table(const std::string& path, const toml::table& tab, case_config& c);
/// [splitting] with its [[splitting.zone]] tables.
void read_splitting_table(const std::string& path, const toml::table& tab, case_config& c);
/// [merging] with its [[merging.zone]] tables (after [splitting]: zones may not overlap).
void read_merging_table(const std::string& path, const toml::table& tab, case_config& c);
/// [[gauge]] tables.
void read_gauge_tables(const std::string& path, const toml::array& arr, case_config& c);
/// [[probe]] tables.
void read_probe_tables(const std::string& path, const toml::array& arr, case_config& c);
/// [[open_boundary]] tables (2-D), with their series files.
void read_open_boundary_tables(const std::string& path, const toml::array& arr, case_config& c);
/// `plugins = [...]` (top level) and the [plugin.<name>] tables.
void read_plugins(table_reader& top, const toml::table& root, const std::string& path, case_config& c);
/// Checks across tables once all are read (positions inside the domain, unique names, sizes that would
/// exhaust memory, measured columns present).
void check_consistency(const std::string& path, const case_config& c);
/// Duplicates and overlaps: a wall segment that repeats another (either direction), an open boundary that
/// repeats another, fluid regions (rectangles, polygons, circles) that overlap (touching is fine). Each is an
/// input_error naming both tables by the file's own index ([[wall]] 2, open_boundary[1], fluid[3]).
void check_duplicates(const std::string& path, const case_config& c);
/// How a wall segment is named in messages: "[[wall]] T" or "[[wall]] T (polyline segment P)".
std::string wall_name(const wall_segment& s);

}  // namespace swsph::systems::case_reader
