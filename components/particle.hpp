#pragma once
/// \file particle.hpp
/// Kinematic component tags shared by every particle set (tags only, no logic).

#include <string_view>

#include "engine/particle_store.hpp"
#include "engine/real.hpp"

namespace swsph::components {

using engine::particle_id;

/// x coordinate [m].
struct position_x {
  using type = real;
  static constexpr std::string_view label = "position_x";
};
/// y coordinate [m] (0 in 1-D runs).
struct position_y {
  using type = real;
  static constexpr std::string_view label = "position_y";
};
/// Synchronised velocity u at integer time levels [m/s].
struct velocity_x {
  using type = real;
  static constexpr std::string_view label = "velocity_x";
};
/// Synchronised velocity v at integer time levels [m/s].
struct velocity_y {
  using type = real;
  static constexpr std::string_view label = "velocity_y";
};
/// x at the start of the last step, x^n [m] (written by the leap-frog; the wall-crossing check tests the
/// path x^n → x^{n+1}, and a particle created in a step starts from its parent's x^n).
struct step_start_x {
  using type = real;
  static constexpr std::string_view label = "step_start_x";
};
/// y at the start of the last step [m].
struct step_start_y {
  using type = real;
  static constexpr std::string_view label = "step_start_y";
};
/// Particle mass [kg].
struct mass {
  using type = real;
  static constexpr std::string_view label = "mass";
};
/// Smoothing length h [m]; the kernel support radius is κ·h with the kernel's support factor κ.
struct smoothing_length {
  using type = real;
  static constexpr std::string_view label = "smoothing_length";
};

}  // namespace swsph::components
