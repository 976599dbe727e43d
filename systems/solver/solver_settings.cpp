/// \file solver_settings.cpp
/// Stabiliser names.

#include "systems/solver/solver_settings.hpp"

#include <stdexcept>
#include <string>

namespace swsph::systems {

stabiliser_kind stabiliser_from_name(std::string_view name) {
  if (name == "artificial_viscosity") return stabiliser_kind::artificial_viscosity;
  if (name == "lax_friedrichs") return stabiliser_kind::lax_friedrichs;
  if (name == "riemann") return stabiliser_kind::riemann;
  if (name == "none") return stabiliser_kind::none;
  throw std::invalid_argument("unknown stabiliser '" + std::string(name) +
                              "' (expected artificial_viscosity, lax_friedrichs, riemann or none)");
}

std::string_view stabiliser_name(stabiliser_kind k) {
  switch (k) {
    case stabiliser_kind::artificial_viscosity: return "artificial_viscosity";
    case stabiliser_kind::lax_friedrichs: return "lax_friedrichs";
    case stabiliser_kind::riemann: return "riemann";
    case stabiliser_kind::none: return "none";
  }
  return "?";
}

}  // namespace swsph::systems
