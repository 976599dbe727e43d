/// \file simulation.cpp
/// Case set-up, initialisation pass and stepping.

#include "systems/solver/simulation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <spdlog/spdlog.h>
#include <sstream>

#include "components/neighbours.hpp"
#include "engine/neighbour_list.hpp"
#include "engine/scratch.hpp"
#include "components/particle.hpp"
#include "components/shallow_water.hpp"
#include "engine/error.hpp"
#include "engine/halo_exchange.hpp"
#include "systems/bed_interpolation/bed_interpolation.hpp"
#include "systems/cell_sort/cell_sort.hpp"
#include "systems/commands/apply_commands.hpp"
#include "systems/depth_newton/depth_newton.hpp"
#include "systems/fluxes/internal_forces.hpp"
#include "systems/gradients/gradients.hpp"
#include "systems/integration/leapfrog.hpp"
#include "systems/merging/particle_merging.hpp"
#include "systems/neighbour_search/neighbour_search.hpp"
#include "systems/setup/initial_particles.hpp"
#include "systems/sources/bed_sources.hpp"
#include "systems/splitting/particle_splitting.hpp"
#include "systems/boundaries/open_boundary_exchange.hpp"
#include "systems/boundaries/open_boundary_motion.hpp"
#include "systems/boundaries/open_boundary_state.hpp"
#include "systems/boundaries/wall_crossing_check.hpp"
#include "systems/boundaries/wall_grid.hpp"
#include "systems/solver/zone_text.hpp"
#include "systems/timestep/cfl_timestep.hpp"

namespace swsph::systems {

using namespace components;
namespace neighbours = components::neighbours;

namespace {
bool flag(const engine::parameters& p, const std::string& k) { return p.number(k, 0) != 0; }

}  // namespace

void register_solver_systems(engine::system_registry& r) {
  r.add({"cell_sort", "keeps particle sets cell-sorted (every N steps or on displacement)", "builtin",
         [](const engine::parameters& p) {
           std::vector<std::string> sets{"fluid"};
           if (flag(p, "walls")) sets.push_back("virtual");
           if (flag(p, "open")) sets.emplace_back(sets::open_boundary);
           if (flag(p, "bed")) sets.push_back("bed");
           return std::make_unique<cell_sort>(sets, static_cast<real>(p.number("support", 2)),
                                              cell_sort_policy{static_cast<int>(p.number("every_steps", 20)),
                                                               p.number("displacement_fraction", 0.5),
                                                               p.number("new_fraction", 0.01)});
         }});
  r.add({"neighbour_search", "cell-linked CSR lists fluid->fluid/virtual/bed (seed Algorithm 3)", "builtin",
         [](const engine::parameters& p) {
           return std::make_unique<neighbour_search>(
               "fluid", neighbour_search::standard_targets(flag(p, "walls"), flag(p, "open"), flag(p, "bed")),
               static_cast<real>(p.number("support", 2)), static_cast<real>(p.number("skin", 1)),
               static_cast<int>(p.integer("predict_dim", 0)), flag(p, "canonical_order"));
         }});
  r.add({"apply_commands", "applies deferred particle creation/deletion at a barrier", "builtin",
         [](const engine::parameters& p) {
           std::vector<std::string> sets{"fluid"};
           if (flag(p, "open")) sets.emplace_back(sets::open_boundary);
           return std::make_unique<apply_commands>(sets);
         }});
  r.add({"bed_interpolation", "Shepard bed, corrected gradient, curvature, Manning (seed eq. 5-6, 11-12)",
         "builtin", [](const engine::parameters&) { return std::make_unique<bed_interpolation>(); }});
  r.add({"depth_newton", "predictor + Newton-Raphson depth with variable h (seed eq. 2-3, Alg. 4)", "builtin",
         [](const engine::parameters& p) {
           return std::make_unique<depth_newton>(flag(p, "walls"), flag(p, "open"), flag(p, "canonical_order"),
                                                 flag(p, "distributed"), flag(p, "bed"));
         }});
  r.add({"gradients", "alpha, correction matrix, corrected gradients of u, v, d (seed eq. 13)", "builtin",
         [](const engine::parameters& p) {
           return std::make_unique<gradients>(flag(p, "walls"), flag(p, "open"), flag(p, "bed"),
                                              flag(p, "surface_gradient"));
         }});
  r.add({"internal_forces", "momentum and continuity with AV / LF / two-shocks Riemann + MUSCL (eq. 7-8)",
         "builtin", [](const engine::parameters& p) {
           // Without "stabiliser" the system follows solver/settings; with it, its own choice (custom pipelines).
           std::optional<flux_choice> choice;
           if (p.has("stabiliser")) {
             choice = flux_choice{};
             try {
               choice->stabiliser = stabiliser_from_name(p.text("stabiliser", ""));
             } catch (const std::invalid_argument& e) {
               p.fail("stabiliser", std::string("a stabiliser name: ") + e.what());
             }
             choice->muscl = p.flag("muscl", true);
           }
           return std::make_unique<internal_forces>(flag(p, "walls"), choice, flag(p, "open"), flag(p, "bed"),
                                                    flag(p, "surface_gradient"));
         }});
  r.add({"bed_sources", "slope, curvature and Manning friction (seed eq. 4)", "builtin",
         [](const engine::parameters& p) { return std::make_unique<bed_sources>(flag(p, "bed_data")); }});
  r.add({"cfl_timestep", "CFL time step with wall limit, landing on output times (seed eq. 10)", "builtin",
         [](const engine::parameters& p) { return std::make_unique<cfl_timestep>(flag(p, "walls")); }});
  r.add({"leapfrog", "variable-step leap-frog kick and drift (seed eq. 9), point-implicit Manning friction",
         "builtin",
         [](const engine::parameters& p) { return std::make_unique<leapfrog>(flag(p, "walls"), flag(p, "bed_data")); }});
  r.add({"particle_splitting", "7-daughter hexagonal splitting in refinement zones (Vacondio et al. 2012)",
         "builtin", [](const engine::parameters& p) {
           splitting_settings s;
           s.eta = p.number("eta", 0.4);
           s.alpha = p.number("alpha", 0.9);
           s.min_depth = p.number("min_depth", 1e-4);
           s.zones = parse_zones(p.text("zones", ""), "particle_splitting");
           return std::make_unique<particle_splitting>(s, flag(p, "walls"), flag(p, "distributed"));
         }});
  r.add({"particle_merging", "pairwise merging of small particles in merge zones (Vacondio et al. 2013)",
         "builtin", [](const engine::parameters& p) {
           merging_settings s;
           s.zones = parse_zones(p.text("merge_zones", ""), "particle_merging");
           return std::make_unique<particle_merging>(s, flag(p, "walls"), flag(p, "splitting"),
                                                     flag(p, "distributed"));
         }});
  r.add({"wall_crossing_check", "counts fluid particles whose step crossed a wall (must stay 0)", "builtin",
         [](const engine::parameters&) { return std::make_unique<wall_crossing_check>(); }});
  r.add({"open_boundary_state", "buffer states from the interior and the inflow/outflow conditions (§16.2)",
         "builtin", [](const engine::parameters& p) {
           return std::make_unique<open_boundary_state>(flag(p, "canonical_order"), flag(p, "distributed"));
         }});
  r.add({"open_boundary_motion", "buffer particles drift along the boundary normal (§16.3)", "builtin",
         [](const engine::parameters&) { return std::make_unique<open_boundary_motion>(); }});
  r.add({"open_boundary_exchange", "fluid <-> buffer conversion, creation, deletion, mass tally (§16.4)",
         "builtin", [](const engine::parameters& p) {
           auto e = std::make_unique<open_boundary_exchange>(p.number("x_min", 0), p.number("x_max", 0),
                                                             p.number("y_min", 0), p.number("y_max", 0),
                                                             flag(p, "canonical_order"), flag(p, "distributed"));
           if (p.integer("flat_bed", 0))
             e->set_flat_bed(p.number("flat_bed_elevation", 0), p.number("flat_bed_manning", 0));
           return e;
         }});
  register_distributed_systems(r);
  r.add({"split_velocity", "per-family velocity rescale after a split (momentum exact)", "builtin",
         [](const engine::parameters& p) { return std::make_unique<split_velocity>(p.number("velocity_ratio", 1.0)); }});
}

solver_settings settings_from_case(const case_config& c) {
  solver_settings s;
  s.dim = c.dimension;
  s.kernel = kernel_from_name(c.kernel);
  s.support = kernel_support(s.kernel);
  s.gravity = static_cast<real>(c.gravity);
  s.water_density = static_cast<real>(c.water_density);
  s.stabiliser = stabiliser_from_name(c.stabiliser);
  s.muscl = c.muscl;
  s.riemann_pair_weight = c.riemann_weight == "pair";
  s.viscosity_alpha = static_cast<real>(c.viscosity_alpha);
  s.newton_tolerance = static_cast<real>(c.newton_tolerance);
  s.newton_max_iterations = c.newton_max_iterations;
  s.newton_every = c.newton_every;
  s.friction_min_depth = static_cast<real>(c.friction_min_depth);
  s.implicit_friction = c.friction == "implicit";
  s.surface_gradient = c.pressure == "surface_gradient";
  s.surface_gradient_slope = static_cast<real>(c.surface_gradient_slope);
  s.cfl = static_cast<real>(c.cfl);
  s.dt_max = static_cast<real>(c.dt_max);
  s.fixed_step = c.fixed_step;
  s.h_over_dx = static_cast<real>(c.h_over_dx);
  s.search_skin = static_cast<real>(c.search_skin);
  s.min_depth = static_cast<real>(c.min_depth);
  s.h_cap_factor = static_cast<real>(c.h_cap_factor);
  s.h_growth_limit = static_cast<real>(c.h_growth_limit);
  return s;
}

simulation::simulation(case_config c, engine::backend_kind backend, int threads,
                       const engine::system_registry& registry)
    : case_(std::move(c)), registry_(registry) {
  scheduler_ = engine::make_scheduler(backend, threads);
  init_scheduler_ = engine::make_scheduler(backend, threads);
  world_.emplace<solver_settings>(std::string(settings_resource), settings_from_case(case_));
  validate_plugins(case_, registry_);
}

void validate_plugins(const case_config& c, const engine::system_registry& registry) {
  for (const auto& name : c.plugins) {
    const engine::plugin_entry* entry = nullptr;
    try {
      entry = &registry.find_plugin(name);
    } catch (const engine::input_error& e) {
      throw engine::input_error(c.path + ": key 'plugins': " + e.what());
    }
    entry->check(c.plugin_parameters.at(name));
  }
}

engine::pipeline_recipe simulation::make_recipe(bool initialisation) {
  const auto& st = settings();
  engine::parameters p;
  p.set("walls", static_cast<std::int64_t>(has_walls()));
  p.set("bed", static_cast<std::int64_t>(has_bed()));
  p.set("bed_data", static_cast<std::int64_t>(has_bed_data()));
  p.set("open", static_cast<std::int64_t>(has_open_boundaries()));
  p.set("surface_gradient", static_cast<std::int64_t>(st.surface_gradient));
  // A flat bed applied without bed particles: new fluid at an inflow with no fluid near it takes its
  // elevation and Manning coefficient from here (there is no bed interpolation to set them).
  p.set("flat_bed", static_cast<std::int64_t>(has_bed_data() && !has_bed()));
  if (has_bed_data() && !has_bed()) {
    p.set("flat_bed_elevation", case_.bed->elevation);
    p.set("flat_bed_manning", case_.bed->manning);
  }
  p.set("x_min", case_.x_min);
  p.set("x_max", case_.x_max);
  p.set("y_min", case_.y_min);
  p.set("y_max", case_.y_max);
  p.set("support", static_cast<double>(st.support));
  p.set("skin", static_cast<double>(st.search_skin));
  if (st.search_skin != 1) p.set("predict_dim", static_cast<std::int64_t>(st.dim));  // lists around the predicted h
  p.set("dim", static_cast<std::int64_t>(st.dim));
  p.set("canonical_order", static_cast<std::int64_t>(case_.canonical_order || distributed()));
  p.set("h_growth_limit", static_cast<double>(st.h_growth_limit));
  p.set("distributed", static_cast<std::int64_t>(distributed()));
  p.set("h_cap_factor", static_cast<double>(st.h_cap_factor));
  p.set("rebalance_threshold", case_.mpi.rebalance_threshold);
  p.set("rebalance_every", static_cast<std::int64_t>(case_.mpi.rebalance_every));
  p.set("balance_by", case_.mpi.balance_by);
  p.set("halo_margin", case_.mpi.halo_margin);
  p.set("every_steps", static_cast<std::int64_t>(case_.sort_every));
  p.set("displacement_fraction", case_.sort_displacement);
  p.set("new_fraction", case_.sort_new_fraction);
  const auto& sp = case_.splitting;
  const bool split = sp.enabled && !initialisation;
  if (split) {
    p.set("eta", sp.eta);
    p.set("alpha", sp.alpha);
    p.set("min_depth", sp.min_depth);
    p.set("velocity_ratio", sp.velocity_ratio);
    p.set("zones", format_zones(sp.zones));
  }
  const auto& mg = case_.merging;
  const bool merge = mg.enabled && !initialisation;
  if (merge) {
    p.set("merge_zones", format_zones(mg.zones));
    p.set("splitting", static_cast<std::int64_t>(split));
  }
  std::vector<std::string> names;
  if (has_open_boundaries()) names.emplace_back("open_boundary_state");
  if (!initialisation)
    for (const char* n : {"internal_forces", "bed_sources", "cfl_timestep", "leapfrog", "apply_commands"})
      names.emplace_back(n);
  if (!initialisation && has_open_boundaries())
    for (const char* n : {"open_boundary_motion", "open_boundary_exchange"}) names.emplace_back(n);
  if (split) names.emplace_back("particle_splitting");
  if (merge) names.emplace_back("particle_merging");
  if (!initialisation && has_walls()) names.emplace_back("wall_crossing_check");  // after the topology changes
  for (const char* n : {"cell_sort", "neighbour_search"}) names.emplace_back(n);
  if (has_bed()) names.emplace_back("bed_interpolation");
  names.emplace_back("depth_newton");
  if (split) names.emplace_back("split_velocity");
  names.emplace_back("gradients");
  if (distributed()) {
    // The halo (engine/halo_exchange.hpp): built before the search, refreshed after the depth solve and the
    // gradients, kept through the forces of the next step, dropped before the time step; Δt over the ranks.
    auto after = [&](const char* name, const char* what) {
      names.insert(std::find(names.begin(), names.end(), name) + 1, what);
    };
    names.insert(std::find(names.begin(), names.end(), "neighbour_search"), "halo_build");
    names.insert(std::find(names.begin(), names.end(), "halo_build"), "halo_migrate");
    // Every mpi.rebalance_every steps the imbalance is measured, and above the threshold the fluid repartitioned
    // (engine/load_balance.hpp), before the migration, the halo and the search of the step.
    if (!initialisation && case_.mpi.rebalance_every > 0)
      names.insert(std::find(names.begin(), names.end(), "halo_migrate"), "load_balance");
    after("depth_newton", "halo_refresh_depth");
    after("halo_refresh_depth", "halo_pair_completion");
    after("gradients", "halo_refresh_gradients");
    // (The initialisation pass drops the halo of a previous pass first: the initial depth fit repeats it.)
    names.insert(initialisation ? names.begin() : std::find(names.begin(), names.end(), "bed_sources"), "halo_drop");
    if (!initialisation) after("cfl_timestep", "global_timestep");
  }
  engine::pipeline_recipe recipe;
  for (const auto& n : names) recipe.add({n, p});
  if (recipe.contains("internal_forces")) {
    auto& forces = recipe.at("internal_forces").params;
    forces.set("stabiliser", case_.stabiliser);
    forces.set("muscl", case_.muscl);
  }
  if (!initialisation && !case_.plugins.empty()) {
    // Over MPI the plug-ins' systems in phase integrate (or earlier) read the halo of the last search, copied
    // again for them; those of a later phase (pointwise, as the example's in phase output) run after
    // halo_drop_plugins on the owned rows only, so without such systems the copy is left out.
    std::vector<engine::recipe_entry> systems;
    bool halo = false;
    for (const auto& name : case_.plugins)
      for (const auto& s : registry_.find_plugin(name).systems) {
        auto q = case_.plugin_parameters.at(name);
        if (distributed()) {
          q.set("distributed", std::int64_t{1});
          halo = halo || registry_.find(s).make(q)->phase() <= engine::phase::integrate;
        }
        systems.push_back({s, q});
      }
    if (halo) recipe.add({"halo_copy", p});
    for (auto& e : systems) recipe.add(std::move(e));
    if (halo) recipe.add({"halo_drop_plugins", p});
  }
  return recipe;
}

engine::pipeline simulation::make_pipeline(bool initialisation) {
  auto recipe = make_recipe(initialisation);
  if (!initialisation) {
    if (edit_recipe_) edit_recipe_(recipe);
    step_recipe_ = recipe;
  }
  auto p = recipe.build(registry_);
  // Over MPI the halo refreshes send only the columns written since the halo's last exchange, and the step's
  // halo build only the columns read before the next step drops it (the initialisation pass's halo, read by
  // the first step's forces, sends every column).
  if (distributed()) {
    engine::limit_halo_refreshes(p, "fluid");
    if (!initialisation) engine::limit_halo_build(p, "fluid");
  }
  return p;
}

bool stores_correction_matrix(const output_config& out) {
  return out.columns.empty() ||
         std::find(out.columns.begin(), out.columns.end(), components::correction_matrix::label) != out.columns.end();
}

void add_solver_fluid_columns(engine::particle_store& fluid, bool correction_matrix, bool surface_gradient) {
  fluid.add<mass>();
  fluid.add<step_start_x>();
  fluid.add<step_start_y>();
  fluid.add<reference_mass>();
  fluid.add<density>();
  fluid.add<depth>();
  fluid.add<reference_depth>();
  fluid.add<search_smoothing_length>();
  fluid.add<alpha>();
  fluid.add<continuity_rate>();
  fluid.add<accel_x>();
  fluid.add<accel_y>();
  fluid.add<bed_elevation>();
  fluid.add<bed_gradient_x>();
  fluid.add<bed_gradient_y>();
  fluid.add<bed_curvature>();
  fluid.add<manning>();
  if (correction_matrix) fluid.add<components::correction_matrix>();
  fluid.add<grad_depth_x>();
  fluid.add<grad_depth_y>();
  fluid.add<grad_u_x>();
  fluid.add<grad_u_y>();
  fluid.add<grad_v_x>();
  fluid.add<grad_v_y>();
  if (surface_gradient) {
    fluid.add<grad_surface_x>();
    fluid.add<grad_surface_y>();
  }
}

void simulation::check_interrupt(const char* stage) const {
  if (interrupt_ && *interrupt_) throw engine::interrupted_error(std::string("interrupted during set-up (") + stage + ")");
}

void simulation::create_sets(std::vector<initial_water>* init) {
  auto& fluid = world_.add_set("fluid");
  check_interrupt("fluid particles");
  generate_fluid(case_, fluid, init);
  check_interrupt("fluid particles");
  add_solver_fluid_columns(fluid, stores_correction_matrix(case_.output), case_.pressure == "surface_gradient");
  {
    auto hs = fluid.get<search_smoothing_length>();
    auto h = fluid.get<smoothing_length>();
    std::copy(h.begin(), h.end(), hs.begin());
  }
  if (has_walls()) {
    generate_walls(case_, world_.add_set("virtual"));
    check_interrupt("wall particles");
    std::vector<wall_line> lines;
    for (const auto& w : case_.walls) lines.push_back({w.x0, w.y0, w.x1, w.y1, w.spacing});
    world_.emplace<wall_grid>(wall_grid_resource, std::move(lines));
  }
  if (has_open_boundaries()) {
    auto& buffer = world_.add_set(std::string(sets::open_boundary));
    if (init) generate_open_boundaries(case_, buffer);
    else add_open_boundary_columns(buffer);
    world_.emplace<std::vector<open_boundary_config>>(open_boundaries_resource, case_.open_boundaries);
  }
  if (has_bed()) {
    try {
      generate_bed(case_, world_.add_set("bed"));
    } catch (const engine::input_error& e) {
      throw engine::input_error(case_.path + ": key 'bed.file': " + e.what());
    }
    check_interrupt("bed particles");
  }
}

void simulation::initialise() {
  std::vector<initial_water> init;
  create_sets(&init);
  auto& fluid = world_.set("fluid");
  auto& st = world_.get<solver_settings>(settings_resource);
  if (has_bed()) {
    auto& bed = world_.set("bed");
    // Bed at the fluid particles before the depth is known (scheme.md §5.2).
    engine::pipeline pre;
    engine::parameters p;
    p.set("bed", std::int64_t(1));
    p.set("support", static_cast<double>(st.support));
    pre.add(registry_.find("neighbour_search").make(p));
    pre.add(registry_.find("bed_interpolation").make(p));
    pre.build();
    for (auto& n : pre.nodes()) n.sys->attach(world_);
    auto s = engine::make_scheduler(engine::backend_kind::serial, 1);
    s->prepare(pre);
    s->run_step(world_);
    world_.commands().apply(world_);  // particles without bed are gone
    check_interrupt("bed interpolation");
    auto V = bed.get<area>();
    const real vmin = *std::min_element(V.begin(), V.end());
    st.bed_dt_length = st.h_over_dx * (st.dim == 2 ? std::sqrt(vmin) : vmin);
  }
  if (has_bed_data() && !has_bed()) {
    // Flat bed without particles: the exact constant elevation and Manning coefficient.
    auto b = fluid.get<bed_elevation>();
    auto n = fluid.get<manning>();
    std::fill(b.begin(), b.end(), static_cast<real>(case_.bed->elevation));
    std::fill(n.begin(), n.end(), static_cast<real>(case_.bed->manning));
  }
  // Depth from surface or given depth; dry particles removed; masses (scheme.md §5.3).
  {
    auto ids = fluid.ids();
    auto b = fluid.get<bed_elevation>();
    auto A = fluid.get<area>();
    auto d = fluid.get<depth>(), d0 = fluid.get<reference_depth>(), rho = fluid.get<density>();
    auto m = fluid.get<mass>(), mref = fluid.get<reference_mass>();
    std::vector<std::uint8_t> keep(fluid.size(), 1);
    std::size_t dry = 0;
    region_counts_.assign(case_.fluid.size(), {0, 0});
    for (const auto& w : init) ++region_counts_[w.region].first;
    for (std::size_t i = 0; i < fluid.size(); ++i) {
      const auto& w = init[ids[i]];
      const double di = w.is_surface ? w.value - static_cast<double>(b[i]) : w.value;
      if (!(di > case_.fluid[w.region].min_depth)) {  // min_depth >= 0 (the reader checks): d <= 0 and NaN too
        keep[i] = 0;
        ++dry;
        ++region_counts_[w.region].second;
        continue;
      }
      d[i] = d0[i] = static_cast<real>(di);
      rho[i] = st.water_density * d[i];
      m[i] = mref[i] = rho[i] * A[i];
    }
    if (dry) fluid.erase(keep);
    for (std::size_t r = 0; r < region_counts_.size(); ++r)
      if (region_counts_[r].second > 0)
        spdlog::info("{}: {} of {} lattice points start dry (depth <= {} m over the bed) and are left out",
                     case_.fluid[r].name(r), region_counts_[r].second, region_counts_[r].first,
                     case_.fluid[r].min_depth);
    if (fluid.size() == 0)
      throw engine::input_error(case_.path + ": no wet fluid particle (every [[fluid]] block is dry over the bed)");
    // Only the depth fit reads the initial water again: without a fitted block it is freed before the
    // initialisation pass (24 B per particle that would otherwise add to the pass's peak).
    if (std::none_of(init.begin(), init.end(), [](const initial_water& w) { return w.fit; }))
      std::vector<initial_water>().swap(init);
  }
  {
    auto h0 = fluid.get<reference_smoothing_length>();
    st.epsilon = real(0.1) * *std::max_element(h0.begin(), h0.end());
  }
  if (distributed()) partition_fluid();
  finish_setup();
  check_interrupt("pipelines");
  init_scheduler_->prepare(init_);
  init_scheduler_->run_step(world_);
  fit_initial_depth(init);  // re-runs the initialisation pass while it fits the masses
  // The initialisation pass is done: free its systems (their search buffers and grids, several bytes per
  // particle each, would otherwise stay resident for the whole run).
  init_scheduler_.reset();
  init_ = engine::pipeline{};
  initial_particles_ = global_fluid_count();
  initial_mass_ = global_mass();
  check_interrupt("initial depth");
  if (case_.splitting.enabled || case_.merging.enabled) {
    // Split and merge triggers: ratio × the largest particle area after the initial density solve (§4), over
    // every rank's own particles.
    auto m = fluid.get<mass>();
    auto rho = fluid.get<density>();
    auto lattice = fluid.get<area>();
    double amax = 0;
    // Each block's own reference: the largest initial area among the particles of its lattice area.
    std::vector<std::pair<double, double>> blocks;
    for (std::size_t i = 0; i < fluid.owned(); ++i) {
      const double a = lattice[i], ai = static_cast<double>(m[i] / rho[i]);
      amax = std::max(amax, ai);
      auto it = std::find_if(blocks.begin(), blocks.end(), [&](const auto& e) { return e.first == a; });
      if (it == blocks.end()) blocks.emplace_back(a, ai);
      else it->second = std::max(it->second, ai);
    }
    if (distributed()) amax = comm_->max(amax);
    blocks = global_block_maxima(std::move(blocks));
    if (case_.splitting.enabled && step_.contains("particle_splitting")) {
      auto& node = step_.nodes()[step_.index_of("particle_splitting")];
      auto& ss = static_cast<particle_splitting&>(*node.sys).settings();
      ss.area_max0 = amax;
      ss.block_area_max = blocks;
      // splitting.reference = "lattice": each block's own lattice cell instead of its largest initial area.
      if (case_.splitting.reference == "lattice")
        for (auto& [lattice_area, reference] : ss.block_area_max) reference = lattice_area;
    }
    if (case_.merging.enabled && step_.contains("particle_merging")) {
      auto& node = step_.nodes()[step_.index_of("particle_merging")];
      static_cast<particle_merging&>(*node.sys).settings().area_max0 = amax;
    }
  }
}

void simulation::finish_setup() {
  init_ = make_pipeline(true);
  step_ = make_pipeline(false);
  for (auto* pl : {&init_, &step_})
    for (auto& n : pl->nodes()) n.sys->attach(world_);
  scheduler_->prepare(step_);
  scheduler_->add_observer(&profiler_);
}

void simulation::step(double stop) {
  world_.clock().next_stop = stop;
  scheduler_->run_step(world_);
}

void simulation::advance_to(double t) {
  auto& clock = world_.clock();
  const double tol = 1e-9 * std::max(1.0, std::abs(t));
  interrupted_ = false;
  while (clock.time < t - tol) {
    if (interrupt_ && *interrupt_) {
      interrupted_ = true;
      return;
    }
    step(t);
    if (on_step_) on_step_();
  }
  clock.time = std::max(clock.time, t);  // remove round-off so output times read exactly
}

std::size_t simulation::memory_bytes() {
  std::size_t b = 0;
  for (const auto& name : world_.set_names()) b += world_.set(name).bytes();
  for (auto nl : {components::neighbours::fluid_fluid, components::neighbours::fluid_virtual,
                  components::neighbours::fluid_bed, components::neighbours::fluid_open_boundary})
    if (world_.has(nl)) {
      const auto& l = world_.get<engine::neighbour_list>(nl);
      b += (l.offset.capacity() + l.index.capacity()) * sizeof(std::uint32_t);
    }
  // The work arrays the systems share between their runs (engine/scratch.hpp).
  if (world_.has(engine::scratch_resource)) b += world_.get<engine::scratch>(engine::scratch_resource).bytes();
  return b;
}

double simulation::total_mass() {
  // In id order (the store's order changes with the cell sort and, over MPI, with the ranks' shares).
  auto& f = world_.set("fluid");
  auto m = f.get<mass>();
  auto ids = f.ids();
  const std::size_t n = f.owned();
  engine::particle_id_t top = 0;
  for (std::size_t i = 0; i < n; ++i) top = std::max(top, ids[i] + 1);
  mass_by_id_.assign(top, 0.0);
  for (std::size_t i = 0; i < n; ++i) mass_by_id_[ids[i]] = static_cast<double>(m[i]);
  return engine::parallel_reduce(
      scheduler_->par(), mass_by_id_.size(), 0.0, [&](std::size_t i) { return mass_by_id_[i]; },
      [](double a, double b) { return a + b; });
}

lost_fluid simulation::lost() const {
  if (gathered_) return gathered_lost_;
  if (!world_.has(lost_fluid_resource)) return {};
  return const_cast<engine::world&>(world_).get<lost_fluid>(lost_fluid_resource);
}

double simulation::counter_total(const std::string& name) const {
  double v = 0;
  if (auto it = carried_counters_.find(name); it != carried_counters_.end()) v += it->second;
  if (gathered_) {
    if (auto it = gathered_counters_.find(name); it != gathered_counters_.end()) v += it->second;
    return v;
  }
  if (auto it = profiler_.counters().find(name); it != profiler_.counters().end()) v += it->second.total;
  return v;
}

std::pair<double, double> simulation::open_boundary_mass() const {
  if (!world_.has(open_boundary_flux_resource)) return {0.0, 0.0};
  const auto& f = const_cast<engine::world&>(world_).get<open_boundary_flux>(open_boundary_flux_resource);
  return {f.inflow_mass, f.outflow_mass};
}

}  // namespace swsph::systems
