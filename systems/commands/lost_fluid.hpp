#pragma once
/// \file lost_fluid.hpp
/// The tally of fluid that left the simulation other than through an open boundary (resource `fluid/lost`):
/// particles removed because no bed lies under them (bed_interpolation) or because they left the [domain] box
/// away from every open boundary (open_boundary_exchange). Any mass here is water the run lost: the run ends
/// with the lost-water exit status and "mass_conserved": false (apps/swsph, README). The simulation creates
/// it and carries it in checkpoints, so a restarted run still reports what was lost before the restart.

#include <cstdint>

namespace swsph::systems {

/// Lost fluid so far.
struct lost_fluid {
  double mass = 0;             ///< mass of the removed particles [kg]
  std::uint64_t particles = 0; ///< how many were removed
};

/// Resource name of the tally.
inline constexpr const char* lost_fluid_resource = "fluid/lost";

}  // namespace swsph::systems
