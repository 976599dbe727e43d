/// \file initial_particles.cpp
/// Lattice generator for fluid blocks (scheme.md §4).

#include "systems/setup/initial_particles.hpp"

#include <cmath>

#include "components/particle.hpp"

namespace swsph::systems {

std::size_t lattice_count(double length, double spacing) {
  // The relative nudge keeps exact ratios such as 0.8 / 0.005 = 160 from flooring to 159 in binary.
  return static_cast<std::size_t>(std::floor(length / spacing * (1 + 1e-12))) + 1;
}

void generate_fluid(const case_config& c, engine::particle_store& fluid) {
  using namespace components;
  fluid.add<position_x>();
  fluid.add<position_y>();
  fluid.add<velocity_x>();
  fluid.add<velocity_y>();
  fluid.add<smoothing_length>();
  for (const auto& b : c.fluid) {
    const std::size_t nx = lattice_count(b.x_max - b.x_min, b.spacing);
    const std::size_t ny = c.dimension == 2 ? lattice_count(b.y_max - b.y_min, b.spacing) : 1;
    const double dx = (b.x_max - b.x_min) / static_cast<double>(nx);
    const double dy = c.dimension == 2 ? (b.y_max - b.y_min) / static_cast<double>(ny) : 0.0;
    const double h = c.dimension == 2 ? c.h_over_dx * 0.5 * (dx + dy) : c.h_over_dx * dx;
    const std::size_t first = fluid.append(nx * ny);
    auto x = fluid.get<position_x>(), y = fluid.get<position_y>();
    auto u = fluid.get<velocity_x>(), v = fluid.get<velocity_y>();
    auto hh = fluid.get<smoothing_length>();
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        const std::size_t k = first + j * nx + i;
        x[k] = static_cast<real>(b.x_min + (static_cast<double>(i) + 0.5) * dx);
        y[k] = c.dimension == 2 ? static_cast<real>(b.y_min + (static_cast<double>(j) + 0.5) * dy) : real(0);
        u[k] = static_cast<real>(b.u);
        v[k] = static_cast<real>(b.v);
        hh[k] = static_cast<real>(h);
      }
  }
}

}  // namespace swsph::systems
