/// \file main.cpp
/// `custom_pipeline`: the example for people composing their own pipeline. It loads a case (default the box
/// obstacle), edits the step pipeline's recipe by hand before the simulation builds it — drops the
/// stabiliser (internal_forces with the bare pressure term) and inserts the pollutant plug-in's system right
/// after the integration (leapfrog), enabled in code rather than in the case file — runs a short time, and
/// prints the resolved schedule and the profiler's R/C/A table and writes the DOT graph.
///   custom_pipeline [CASE] [--end T] [--out DIR] [--threads N] [--backend serial|openmp|tbb] [--diffusivity K]
/// Bad input -> message, exit 2; an invalid state during the run -> message, exit 3.

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "engine/error.hpp"
#include "engine/pipeline_recipe.hpp"
#include "systems/plugins/plugin_list.hpp"
#include "systems/plugins/pollutant/pollutant_transport.hpp"
#include "systems/solver/simulation.hpp"

namespace {

using namespace swsph;

struct options {
  std::string case_path = "cases/box_obstacle/case.toml";
  std::string out_dir = "out/custom_pipeline";
  std::string backend = "openmp";
  double end = 0.05;          // s of simulated time
  double diffusivity = 1e-3;  // m²/s
  int threads = 0;            // 0 = all hardware threads
};

/// The hand edits of the recipe (the case's systems, in order, with their parameters).
void compose(engine::pipeline_recipe& r, double diffusivity) {
  // 1. No stabiliser: internal_forces keeps only the SPH pressure term (the case's riemann is replaced).
  r.at("internal_forces").params.set("stabiliser", "none");
  // 2. The pollutant system right after the integration, with a Gaussian patch in the reservoir. Listed
  //    after leapfrog in the same (integrate) phase, it diffuses on the drifted positions; the pipeline
  //    derives its edges (after leapfrog: positions, clock) from its declared accesses.
  engine::parameters pollutant;
  pollutant.set("diffusivity", diffusivity);
  pollutant.set("patch_peak", 1.0);
  pollutant.set("patch_centre", std::vector<double>{2.6, 0.5});
  pollutant.set("patch_sigma", 0.1);
  r.insert_after("leapfrog", {"pollutant_transport", pollutant});
}

int run(const options& o) {
  if (o.threads < 0) throw engine::input_error("--threads must be at least 1, got " + std::to_string(o.threads));
  if (!(o.end > 0)) throw engine::input_error("--end must be > 0 s");
  const int threads = o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  auto cfg = systems::load_case(o.case_path);
  std::filesystem::create_directories(o.out_dir);

  engine::system_registry reg;
  systems::register_solver_systems(reg);
  plugins::register_builtin_plugins(reg);
  systems::simulation sim(cfg, engine::backend_from_name(o.backend), threads, reg);
  sim.set_step_recipe_editor([&](engine::pipeline_recipe& r) { compose(r, o.diffusivity); });
  sim.initialise();

  std::printf("step recipe:");
  for (const auto& name : sim.step_recipe().names()) std::printf(" %s", name.c_str());
  std::printf("\nresolved schedule:\n%s", sim.step_pipeline().describe().c_str());
  const std::string dot = o.out_dir + "/pipeline.dot";
  {
    std::ofstream f(dot);
    f << sim.step_pipeline().dump_dot();
    if (!f) throw engine::input_error("cannot write '" + dot + "'");
  }

  auto& fluid = sim.world().set("fluid");
  const double rho_w = sim.settings().water_density;
  const double m0 = plugins::pollutant::pollutant_mass(sim.scheduler().par(), fluid, rho_w);
  const auto t0 = std::chrono::steady_clock::now();
  sim.advance_to(o.end);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double m1 = plugins::pollutant::pollutant_mass(sim.scheduler().par(), sim.world().set("fluid"), rho_w);

  std::printf("%s", sim.profiler().table().c_str());
  std::printf("case '%s', %zu fluid particles, %llu steps to t = %g s in %.2f s wall (%s x %d)\n", cfg.name.c_str(),
              sim.fluid_count(), static_cast<unsigned long long>(sim.world().clock().step), sim.world().clock().time,
              wall, sim.scheduler().name().data(), sim.scheduler().threads());
  std::printf("pollutant mass %.17g kg -> %.17g kg (relative change %.3e)\n", m0, m1, m0 > 0 ? (m1 - m0) / m0 : 0.0);
  std::printf("pipeline graph: %s\n", dot.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"custom_pipeline: a hand-composed step pipeline (no stabiliser, pollutant after integration)"};
  options o;
  app.add_option("case", o.case_path, "case file")->capture_default_str();
  app.add_option("--end", o.end, "simulated time in s")->capture_default_str();
  app.add_option("--out", o.out_dir, "output directory (pipeline.dot)")->capture_default_str();
  app.add_option("--threads", o.threads, "worker threads (default: all hardware threads)");
  app.add_option("--backend", o.backend, "serial, openmp or tbb")->capture_default_str();
  app.add_option("--diffusivity", o.diffusivity, "pollutant diffusivity K in m2/s")->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    return run(o);
  } catch (const engine::input_error& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const engine::simulation_error& e) {
    spdlog::error("{}", e.what());
    return 3;
  } catch (const std::exception& e) {
    spdlog::error("internal error: {}", e.what());
    return 1;
  }
}
