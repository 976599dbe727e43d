// Proves, under every backend at 1 and 2 threads, that `plugins = ["pollutant"]` in a case enables the
// pollutant (its system in the step pipeline after leapfrog, the column filled with the case's initial
// condition) and that its bad keys are rejected naming the file and key; that in a closed tank (walls all
// round) sloshing water with particle splitting, cell sorts and diffusion keeps the pollutant mass
// Σ (m/ρw) C to round-off over the run (over a hundred steps); and that without diffusion every particle
// keeps its concentration (it is only carried), daughters included.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "components/particle.hpp"
#include "engine/error.hpp"
#include "systems/plugins/plugin_list.hpp"
#include "systems/plugins/pollutant/pollutant_plugin.hpp"
#include "systems/solver/simulation.hpp"
#include "case_support.hpp"

using namespace swsph;
namespace pol = swsph::plugins::pollutant;

namespace {
/// A closed 1.0 × 0.5 m tank of water with a tilted surface (0.15 m deep on the left, 0.05 m on the right;
/// Δ = 0.025 m: 861 particles) sloshing to the right, a refinement zone in the middle; `pollutant` is the
/// [plugin.pollutant] table.
std::string tank(const std::string& pollutant) {
  return R"(plugins = ["pollutant"]
[case]
name = "pollutant_tank"
dimension = 2
[domain]
x = [0.0, 1.0]
y = [0.0, 0.5]
[time]
end = 2.0
[bed]
profile = "flat"
manning = 0.01
[[fluid]]
x = [0.0, 1.0]
y = [0.0, 0.5]
spacing = 0.025
surface = [0.15, 0.05, 0.15, 0.05]
[[wall]]
polyline = [[0.0, 0.0], [1.0, 0.0], [1.0, 0.5], [0.0, 0.5]]
closed = true
fluid_side = "left"
[splitting]
[[splitting.zone]]
x = [0.45, 0.55]
y = [0.2, 0.3]
[plugin.pollutant]
)" + pollutant;
}

engine::system_registry registry() {
  engine::system_registry r;
  systems::register_solver_systems(r);
  plugins::register_builtin_plugins(r);
  return r;
}

std::string error_of(const std::string& text, const engine::system_registry& reg) {
  return test::case_error(text, "mem/tank.toml", reg);
}

const std::string patch = "diffusivity = 2e-4\npatch_peak = 1.5\npatch_centre = [0.4, 0.25]\npatch_sigma = 0.05\n";
}  // namespace

TEST_CASE("plugins = [\"pollutant\"] enables it with the case's initial condition") {
  const auto reg = registry();
  const auto cfg = systems::load_case_text(tank(patch + "uniform = 0.1\nbox_value = 3.0\nbox_x = [0.0, 0.1]\n"),
                                           "mem/tank.toml");
  systems::simulation sim(cfg, engine::backend_kind::serial, 1, reg);
  sim.initialise();
  auto& pl = sim.step_pipeline();
  REQUIRE(pl.contains("pollutant_transport"));
  bool after_leapfrog = false;
  for (auto k : pl.predecessors()[pl.index_of("pollutant_transport")])
    after_leapfrog = after_leapfrog || pl.nodes()[k].sys->name() == "leapfrog";
  CHECK(after_leapfrog);
  auto& f = sim.world().set("fluid");
  auto c = f.column_data<real>(pol::concentration_column);
  auto x = f.get<components::position_x>(), y = f.get<components::position_y>();
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double r2 = (x[i] - 0.4) * (x[i] - 0.4) + (y[i] - 0.25) * (y[i] - 0.25);
    const double expect = 0.1 + 1.5 * std::exp(-r2 / (2 * 0.05 * 0.05)) + (x[i] <= 0.1 ? 3.0 : 0.0);
    CHECK(double(c[i]) == doctest::Approx(expect).epsilon(1e-12));
  }
}

TEST_CASE("bad [plugin.pollutant] keys are rejected naming the file and the key") {
  const auto reg = registry();
  CHECK(error_of(tank("diffusion = 1e-3\n"), reg).find("mem/tank.toml: unknown key 'plugin.pollutant.diffusion' "
                                                       "(plug-in 'pollutant' accepts diffusivity, ") == 0);
  CHECK(error_of(tank("diffusivity = \"fast\"\n"), reg) ==
        "mem/tank.toml: key 'plugin.pollutant.diffusivity': expected a number, got a string");
  CHECK(error_of(tank("diffusivity = -1.0\n"), reg) ==
        "mem/tank.toml: key 'plugin.pollutant.diffusivity': expected a value >= 0 in m2/s");
  CHECK(error_of(tank("patch_peak = 1.0\npatch_sigma = 0.1\n"), reg) ==
        "mem/tank.toml: key 'plugin.pollutant.patch_centre': expected patch_peak, patch_centre and patch_sigma "
        "together");
  CHECK(error_of(tank("patch_peak = 1.0\npatch_sigma = 0.1\npatch_centre = [0.3]\n"), reg) ==
        "mem/tank.toml: key 'plugin.pollutant.patch_centre': expected an array [x, y] in m (y = 0 in a 1-D case)");
  CHECK(error_of(tank("box_value = 1.0\nbox_x = [0.5, 0.2]\n"), reg) ==
        "mem/tank.toml: key 'plugin.pollutant.box_x': expected an array [min, max] of two numbers with min <= max, "
        "in m");
  CHECK(error_of(tank("max_substeps = 2.5\n"), reg) ==
        "mem/tank.toml: key 'plugin.pollutant.max_substeps': expected an integer, got a number");
  CHECK(error_of(tank("max_substeps = 0\n"), reg) ==
        "mem/tank.toml: key 'plugin.pollutant.max_substeps': expected an integer >= 1");
  // --set reaches the table like any other key.
  const auto cfg = systems::load_case_text(tank(patch), "mem/tank.toml", {"plugin.pollutant.diffusivity=5e-4"});
  systems::simulation sim(cfg, engine::backend_kind::serial, 1, reg);
  sim.initialise();
  const auto& node = sim.step_pipeline().nodes()[sim.step_pipeline().index_of("pollutant_transport")];
  CHECK(static_cast<const pol::pollutant_transport&>(*node.sys).settings().diffusivity == 5e-4);
}

TEST_CASE("closed tank with splitting: the pollutant mass is conserved to round-off") {
  const auto reg = registry();
  const auto cfg = systems::load_case_text(tank(patch), "mem/tank.toml");
  for (auto b : test::all_backends()) {
    CAPTURE(engine::backend_name(b));
    systems::simulation sim(cfg, b, test::test_threads(), reg);
    sim.initialise();
    auto& f = sim.world().set("fluid");
    const double rho_w = sim.settings().water_density;
    const double m0 = pol::pollutant_mass(sim.scheduler().par(), f, rho_w);
    const std::size_t n0 = f.size();
    double worst = 0;
    for (double t : {0.3, 0.6, 0.9}) {
      sim.advance_to(t);
      const double m = pol::pollutant_mass(sim.scheduler().par(), sim.world().set("fluid"), rho_w);
      worst = std::max(worst, std::abs(m - m0) / m0);
    }
    const auto& counters = sim.profiler().counters();
    REQUIRE(counters.count("splits"));
    CHECK(counters.at("splits").total > 0);
    CHECK(sim.fluid_count() > n0);
    CHECK(sim.world().clock().step > 100);
    CHECK(worst < 1e-13);
    MESSAGE(engine::backend_name(b) << ": " << sim.world().clock().step << " steps, "
                                    << counters.at("splits").total << " splits, pollutant mass drift " << worst);
  }
}

TEST_CASE("without diffusion every particle keeps its concentration, daughters their parent's") {
  const auto reg = registry();
  const auto cfg = systems::load_case_text(tank("patch_peak = 1.5\npatch_centre = [0.4, 0.25]\npatch_sigma = 0.05\n"),
                                           "mem/tank.toml");
  for (auto b : test::all_backends()) {
    CAPTURE(engine::backend_name(b));
    systems::simulation sim(cfg, b, test::test_threads(), reg);
    sim.initialise();
    std::map<engine::particle_id_t, real> start;
    {
      auto& f = sim.world().set("fluid");
      auto c = f.column_data<real>(pol::concentration_column);
      for (std::size_t i = 0; i < f.size(); ++i) start[f.ids()[i]] = c[i];
    }
    std::set<real> initial_values;
    for (const auto& [id, v] : start) initial_values.insert(v);
    sim.advance_to(0.3);
    auto& f = sim.world().set("fluid");
    auto c = f.column_data<real>(pol::concentration_column);
    std::size_t kept = 0, daughters = 0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      auto it = start.find(f.ids()[i]);
      if (it == start.end()) {
        ++daughters;
        CHECK(initial_values.count(c[i]) == 1);  // a daughter holds its parent's initial value
        continue;
      }
      CHECK(c[i] == it->second);
      ++kept;
    }
    CHECK(kept == start.size());
    CHECK(daughters > 0);
  }
}

TEST_CASE("a restart from a checkpoint continues the pollutant bit-identically") {
  const auto reg = registry();
  const auto cfg = systems::load_case_text(tank(patch), "mem/tank.toml");  // the patch diffuses (K in `patch`)
  const auto b = engine::backend_kind::openmp;
  const std::string path = "test_pollutant_restart_t" + std::to_string(test::test_threads()) + ".bin";
  systems::simulation a(cfg, b, test::test_threads(), reg);
  a.initialise();
  a.advance_to(0.2);
  a.save_checkpoint(path, 0);
  a.advance_to(0.4);
  systems::simulation r(systems::simulation::checkpoint_case(path), b, test::test_threads(), reg);
  r.restore(path);
  r.advance_to(0.4);
  auto& fa = a.world().set("fluid");
  auto& fr = r.world().set("fluid");
  REQUIRE(fa.size() == fr.size());
  auto ca = fa.column_data<real>(pol::concentration_column), cr = fr.column_data<real>(pol::concentration_column);
  auto ia = fa.ids(), ir = fr.ids();
  std::size_t differ = 0;
  for (std::size_t i = 0; i < fa.size(); ++i) differ += ia[i] != ir[i] || ca[i] != cr[i];
  CHECK(differ == 0);
  CHECK(pol::pollutant_mass(a.scheduler().par(), fa, 1000.0) == pol::pollutant_mass(r.scheduler().par(), fr, 1000.0));
  std::remove(path.c_str());
}
