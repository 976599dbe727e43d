/// \file initial_depth_fit.cpp
/// Water at rest on real terrain: the initial particle masses fitted so that the SPH depth reproduces the depth
/// (or surface) the case asks for at every particle of a fit_depth region.
///
/// The initialisation sets m_i = ρ_w d_i A_i with d_i the target depth (η − b_i for a surface, b_i the bed as the
/// fluid sees it: the Shepard interpolation of the bed particles), but the density summation then returns
/// d_i^SPH = Σ_j m_j W(r_ij, h_i)/ρ_w, which differs from d_i where the depth is not linear across a kernel
/// (steep banks) and at the shoreline (the kernel reaches past the last particle). The surface b_i + d_i^SPH of a
/// reservoir is then not flat and the water does not start at rest. Each pass scales every fitted particle's
/// mass by d_i/d_i^SPH (and its reference mass alike, its reference smoothing length by the same factor to the
/// power 1/d_m, so that h = h0 (ρ_ref/ρ)^{1/d_m} keeps h = c_h √(m/ρ) with ρ_ref = ρ_w d_i) and runs the
/// initialisation pass again (neighbours, bed, depth Newton, gradients). The passes stop when the largest
/// |d_i^SPH − d_i| over the fitted particles is below `numerics.fit_tolerance` (default 2 mm plus 1e-5 of the
/// deepest target; still water on a sloping shore needs about 1e-6 m, issue 14), or after 100 passes
/// (the lattice-scale modes of this fixed point converge slowly: on the steep test valley the error falls from
/// 2.2 m to 1 cm in about 25 passes, to 2 mm in about 60); the set-up log states the result (a warning when the
/// tolerance was not reached). The factor of one pass is kept within [1/2, 2]; a particle whose mass reaches 4 or
/// 1/16 of its first value (a free face, where no mass can make up for the water missing beyond it: a dam removed
/// at t = 0) is held there and left out of the test; the log counts them and their largest error.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <spdlog/spdlog.h>

#include "components/particle.hpp"
#include "components/shallow_water.hpp"
#include "systems/solver/simulation.hpp"

namespace swsph::systems {

using namespace components;

void simulation::fit_initial_depth(const std::vector<initial_water>& init) {
  auto& fluid = world_.set("fluid");
  if (!std::any_of(init.begin(), init.end(), [](const initial_water& w) { return w.fit; })) return;
  const auto& st = world_.get<solver_settings>(settings_resource);
  const double inv_dm = 1.0 / st.dim;
  constexpr int max_passes = 100;
  // Each particle's mass stays within [1/16, 4] of its first value. At a free face (a dam removed at t = 0) the
  // kernel reaches past the water and no mass on the face makes up for it: a particle whose mass reaches the
  // upper limit (or the lower one) is held there and left out of the convergence test.
  constexpr double max_gain = 4, min_gain = 1.0 / 16;
  std::vector<double> m_first(init.size());
  std::vector<std::uint8_t> held(init.size(), 0);
  {
    auto ids = fluid.ids();
    auto m = fluid.get<mass>();
    for (std::size_t i = 0; i < fluid.size(); ++i) m_first[ids[i]] = static_cast<double>(m[i]);
  }
  auto target_of = [&](std::size_t i, std::span<real> b) {
    const auto& w = init[fluid.ids()[i]];
    return w.is_surface ? w.value - static_cast<double>(b[i]) : w.value;
  };
  // The largest |d − target| over the fitted particles (held ones left out when `skip_held`) and the deepest target.
  auto worst = [&](double& deepest, bool skip_held) {
    auto ids = fluid.ids();
    auto b = fluid.get<bed_elevation>();
    auto d = fluid.get<depth>();
    double e = 0;
    deepest = 0;
    for (std::size_t i = 0; i < fluid.size(); ++i) {
      if (!init[ids[i]].fit || (skip_held && held[ids[i]])) continue;
      const double target = target_of(i, b);
      deepest = std::max(deepest, target);
      e = std::max(e, std::abs(static_cast<double>(d[i]) - target));
    }
    if (distributed()) {  // every rank must take the same number of passes
      deepest = comm_->max(deepest);
      e = comm_->max(e);
    }
    return e;
  };
  auto held_error = [&](double& deepest) {
    auto ids = fluid.ids();
    auto b = fluid.get<bed_elevation>();
    auto d = fluid.get<depth>();
    double e = 0;
    for (std::size_t i = 0; i < fluid.size(); ++i)
      if (held[ids[i]]) e = std::max(e, std::abs(static_cast<double>(d[i]) - target_of(i, b)));
    (void)deepest;
    return e;
  };
  double deepest = 0;
  const double first = worst(deepest, false);
  const double mass_before = total_mass();
  double err = first;
  int pass = 0;
  auto tolerance = [&] { return case_.fit_tolerance > 0 ? case_.fit_tolerance : 2e-3 + 1e-5 * deepest; };
  for (; pass < max_passes && err > tolerance(); ++pass) {
    auto ids = fluid.ids();
    auto b = fluid.get<bed_elevation>();
    auto d = fluid.get<depth>();
    auto m = fluid.get<mass>(), mref = fluid.get<reference_mass>();
    auto h0 = fluid.get<reference_smoothing_length>();
    for (std::size_t i = 0; i < fluid.size(); ++i) {
      const auto id = ids[i];
      if (!init[id].fit || held[id]) continue;
      const double target = target_of(i, b);
      const double mi = static_cast<double>(m[i]), m0 = m_first[id];
      double f = std::clamp(target / static_cast<double>(d[i]), 0.5, 2.0);
      if (mi * f >= max_gain * m0) f = max_gain * m0 / mi, held[id] = 1;
      if (mi * f <= min_gain * m0) f = min_gain * m0 / mi, held[id] = 1;
      m[i] = static_cast<real>(mi * f);
      mref[i] = static_cast<real>(mref[i] * f);
      h0[i] = static_cast<real>(h0[i] * std::pow(f, inv_dm));
    }
    init_scheduler_->run_step(world_);
    check_interrupt("initial depth fit");
    err = worst(deepest, true);
  }
  const std::size_t n_held = static_cast<std::size_t>(std::count(held.begin(), held.end(), 1));
  const auto log = err > tolerance() ? spdlog::level::warn : spdlog::level::info;
  spdlog::log(log, "fit_depth: SPH depth within {:.3g} m of the target depth after {} pass(es) at the fitted particles "
              "(before: {:.3g} m; deepest {:.4g} m); {} particle(s) at a free face reached the mass limit, the "
              "largest error there {:.3g} m; the fluid mass changed by {:+.3g} %",
              err, pass, first, deepest, n_held, held_error(deepest), 100 * (total_mass() / mass_before - 1));
}

}  // namespace swsph::systems
