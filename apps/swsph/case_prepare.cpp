/// \file case_prepare.cpp
/// The set-up of a case, reported without running it.

#include "apps/swsph/case_prepare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "components/particle.hpp"
#include "components/shallow_water.hpp"
#include "engine/error.hpp"
#include "systems/output/geotiff.hpp"
#include "systems/output/setup_map.hpp"
#include "systems/output/vtu_writer.hpp"
#include "systems/plugins/plugin_list.hpp"
#include "systems/solver/simulation.hpp"

namespace swsph::apps {

using namespace components;

namespace {

/// Copies a real column into doubles.
template <class C>
std::vector<double> doubles(const engine::particle_store& s) {
  auto v = s.get<C>();
  return {v.begin(), v.end()};
}

/// prepare_map.png: the bed, water, walls and gauges over the domain (systems/output/setup_map.hpp).
void write_map(systems::simulation& sim, const systems::case_config& cfg, const std::string& file) {
  auto& w = sim.world();
  systems::setup_map_layers L;
  const auto& f = w.set("fluid");
  L.fluid_x = doubles<position_x>(f), L.fluid_y = doubles<position_y>(f);
  L.fluid_depth = doubles<depth>(f), L.fluid_area = doubles<area>(f);
  if (w.has_set("bed")) {
    const auto& b = w.set("bed");
    L.bed_x = doubles<position_x>(b), L.bed_y = doubles<position_y>(b);
    L.bed_z = doubles<bed_elevation>(b), L.bed_area = doubles<area>(b);
  }
  if (w.has_set("virtual")) {
    const auto& v = w.set("virtual");
    L.wall_x = doubles<position_x>(v), L.wall_y = doubles<position_y>(v);
  }
  for (const auto& g : cfg.gauges) L.gauge_x.push_back(g.x), L.gauge_y.push_back(g.y);
  const auto img = systems::render_setup_map(L, cfg.x_min, cfg.x_max, cfg.y_min, cfg.y_max);
  systems::write_rgb_png(file, img.nx, img.ny, img.transform, img.rgb);
}

}  // namespace

int run_case_prepare(const case_prepare_options& o) {
  const auto cfg = systems::load_case(o.case_path, o.overrides);
  const std::string dir = o.out_dir.empty() ? "out/" + cfg.name + "/prepare" : o.out_dir;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw engine::input_error("cannot create output directory '" + dir + "': " + ec.message());
  engine::system_registry reg;
  systems::register_solver_systems(reg);
  plugins::register_builtin_plugins(reg);
  systems::simulation sim(cfg, engine::backend_kind::openmp, o.threads, reg);
  sim.initialise();
  auto& w = sim.world();
  auto& f = w.set("fluid");
  nlohmann::json j;
  j["case"] = cfg.name;
  std::printf("set-up of '%s' (%s)\n", cfg.name.c_str(), cfg.path.c_str());
  const auto& rc = sim.region_counts();
  for (std::size_t k = 0; k < rc.size(); ++k) {
    std::printf("  %s (%s): %zu particles generated after clipping, %zu dry (removed), %zu wet\n",
                cfg.fluid[k].name(k).c_str(), cfg.fluid[k].shape.c_str(), rc[k].first, rc[k].second,
                rc[k].first - rc[k].second);
    j["regions"].push_back({{"region", cfg.fluid[k].name(k)}, {"shape", cfg.fluid[k].shape},
                            {"generated", rc[k].first}, {"dry", rc[k].second}});
  }
  const std::size_t nv = w.has_set("virtual") ? w.set("virtual").size() : 0;
  const std::size_t nb = w.has_set("bed") ? w.set("bed").size() : 0;
  std::size_t closure = 0;
  for (const auto& s : cfg.walls) closure += s.table == systems::closure_wall;
  std::printf("  fluid particles %zu (mass %.6g kg), wall segments %zu (%zu closing the raster's valid area), wall "
              "particles %zu, bed particles %zu\n",
              f.size(), sim.total_mass(), cfg.walls.size(), closure, nv, nb);
  j["fluid_particles"] = f.size();
  j["fluid_mass"] = sim.total_mass();
  j["wall_segments"] = cfg.walls.size();
  j["closure_segments"] = closure;
  j["wall_particles"] = nv;
  j["bed_particles"] = nb;
  std::printf("  domain x [%g, %g], y [%g, %g] (%g x %g m)\n", cfg.x_min, cfg.x_max, cfg.y_min, cfg.y_max,
              cfg.x_max - cfg.x_min, cfg.y_max - cfg.y_min);
  j["domain"] = {cfg.x_min, cfg.x_max, cfg.y_min, cfg.y_max};
  if (nb > 0) {
    auto e = w.set("bed").get<bed_elevation>();
    const auto [lo, hi] = std::minmax_element(e.begin(), e.end());
    std::printf("  bed elevation [%g, %g] m\n", static_cast<double>(*lo), static_cast<double>(*hi));
    j["bed_range"] = {*lo, *hi};
  }
  if (cfg.bed && cfg.bed->grid) {
    // The bed as the fluid sees it against the raster cell under each fluid particle.
    auto x = f.get<position_x>(), y = f.get<position_y>();
    auto b = f.get<bed_elevation>();
    double worst = 0, wx = 0, wy = 0;
    for (std::size_t i = 0; i < f.size(); ++i)
      if (auto r = cfg.bed->grid->cell_value(x[i], y[i]); r && std::abs(b[i] - *r) > worst)
        worst = std::abs(b[i] - *r), wx = x[i], wy = y[i];
    std::printf("  largest |interpolated bed - raster| at the fluid particles: %.3g m, at (%.1f, %.1f)\n", worst, wx, wy);
    j["bed_interpolation_max_difference_m"] = worst;
    j["bed_interpolation_max_difference_at"] = {wx, wy};
  }
  std::vector<real> eta(f.size());  // b + d, the derived column surface_elevation of the field output
  {
    auto b = f.get<bed_elevation>();
    auto d = f.get<depth>();
    for (std::size_t i = 0; i < f.size(); ++i) eta[i] = b[i] + d[i];
  }
  const std::vector<systems::derived_column> derived{{"surface_elevation", eta}};
  systems::write_vtu(dir + "/fluid_0000.vtu", f, {}, 0.0, derived);  // every column
  if (nv > 0) systems::write_vtu(dir + "/virtual.vtu", w.set("virtual"), {}, 0.0);
  for (const auto& g : cfg.gauges) j["gauges"].push_back({{"name", g.name}, {"x", g.x}, {"y", g.y}});
  std::string map;
  if (cfg.dimension == 2) {
    map = dir + "/prepare_map.png";
    write_map(sim, cfg, map);
    j["map"] = "prepare_map.png";
  }
  std::ofstream(dir + "/prepare.json") << j.dump(2) << "\n";
  std::printf("  wrote %s/prepare.json, %s/fluid_0000.vtu%s\n", dir.c_str(), dir.c_str(),
              nv > 0 ? (", " + dir + "/virtual.vtu").c_str() : "");
  if (!map.empty())
    std::printf("  wrote %s (+ .wld): bed grey (dark low, light high), water blue (light shallow, dark deep), walls "
                "red, gauges magenta crosses, north up\n",
                map.c_str());
  return 0;
}

}  // namespace swsph::apps
