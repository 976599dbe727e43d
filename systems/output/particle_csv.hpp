#pragma once
/// \file particle_csv.hpp
/// Particle output as a table (particles_NNNN.csv): one header line naming the columns, then one row per
/// particle in store order: x (position_x), y (position_y, if the set has it), then the requested columns;
/// a 2x2-matrix column is four columns <name>_xx, <name>_xy, <name>_yx, <name>_yy. Numbers are written as
/// the shortest text that reads back as exactly the stored value, so a CSV and the VTU of the same frame
/// hold the same numbers. Written atomically (tmp + rename).

#include <span>
#include <string>
#include <vector>

#include "engine/particle_store.hpp"
#include "systems/output/column_access.hpp"

namespace swsph::systems {

/// Writes `store` as CSV at `path` with `columns` (empty = every writable column, then the derived ones;
/// names are looked up among `derived` first, then in the store, as for write_vtu). Throws
/// engine::input_error naming the column for an unknown or unwritable column, or naming the file if it
/// cannot be written.
void write_particles_csv(const std::string& path, const engine::particle_store& store,
                         const std::vector<std::string>& columns,
                         std::span<const derived_column> derived = {});

}  // namespace swsph::systems
