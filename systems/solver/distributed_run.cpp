/// \file distributed_run.cpp
/// A simulation over several MPI ranks (issue 16): the halo systems of its pipeline, the partition of the set-up,
/// the gathering of every rank's particles for output and the global sums. MPI itself stays behind
/// engine/comm.hpp and engine/decomposition.hpp.

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>

#include "components/neighbours.hpp"
#include "components/particle.hpp"
#include "components/shallow_water.hpp"
#include "engine/error.hpp"
#include "engine/halo_exchange.hpp"
#include "engine/load_balance.hpp"
#include "engine/neighbour_list.hpp"
#include "engine/row_exchange.hpp"
#include "engine/step_context.hpp"
#include "systems/depth_newton/depth_predictor.hpp"
#include "systems/neighbour_search/halo_pair_completion.hpp"
#include "systems/solver/simulation.hpp"

namespace swsph::systems {

using namespace components;

namespace {
/// The systems register_distributed_systems adds (keep the two in step).
constexpr std::string_view distributed_system_names[] = {
    "load_balance", "halo_migrate",      "halo_build",        "halo_refresh_depth", "halo_pair_completion",
    "halo_refresh_gradients", "halo_drop", "halo_copy",        "halo_drop_plugins",  "global_timestep"};
}  // namespace

bool distributed_only_system(std::string_view name) {
  return std::find(std::begin(distributed_system_names), std::end(distributed_system_names), name) !=
         std::end(distributed_system_names);
}

void register_distributed_systems(engine::system_registry& r) {
  // A distributed run's halo (engine/halo_exchange.hpp) and the pair completion that goes with the depth solve.
  r.add({"load_balance", "every few steps, repartitions the fluid when the ranks' loads differ too much", "builtin",
         [](const engine::parameters& p) {
           engine::rebalance_policy policy;
           policy.threshold = p.number("rebalance_threshold", policy.threshold);
           policy.every = static_cast<std::uint64_t>(p.integer("rebalance_every", static_cast<std::int64_t>(policy.every)));
           return std::make_unique<engine::load_balance>(
               "fluid", std::string(position_x::label), std::string(position_y::label), policy,
               engine::balance_weight_from_name(p.text("balance_by", "particles")),
               std::string(neighbours::fluid_fluid));
         }});
  r.add({"halo_migrate", "moves fluid rows to the owners of their positions", "builtin", [](const engine::parameters&) {
           return std::make_unique<engine::halo_migrate>("fluid", std::string(position_x::label),
                                                         std::string(position_y::label));
         }});
  r.add({"halo_build", "copies the halo other ranks' pair passes read",
         "builtin", [](const engine::parameters& p) {
           // Reach: κ·s·h over the owned rows, h the one the search lists with (the larger of the current and
           // the predicted h: neighbour_search's search_smoothing_length). The depth solve may grow an h past it
           // (up to the bound of depth_newton/smoothing_length_cap.hpp); depth_newton then extends the halo
           // (engine::extend_halo) in the round that grows it, instead of every step's halo covering that bound
           // (box_obstacle at 0.005 m: 956 rather than 2583 rows a rank).
           const real support = static_cast<real>(p.number("support", 2));
           const real skin = static_cast<real>(p.number("skin", 1));
           const real inv_dm = real(1) / static_cast<real>(p.integer("dim", 2));
           auto reach = [support, skin, inv_dm](engine::step_context& ctx, std::vector<double>& out) {
             const auto h = ctx.read<smoothing_length>("fluid");
             const auto D = ctx.read<continuity_rate>("fluid");
             const real dt = static_cast<real>(ctx.clock().dt);
             out.resize(ctx.owned("fluid"));
             for (std::size_t i = 0; i < out.size(); ++i)
               out[i] = static_cast<double>(support * skin *
                                            std::max(h[i], predicted_smoothing_length(h[i], dt, D[i], inv_dm)));
           };
           auto build = std::make_unique<engine::halo_build>(
               "fluid", std::string(position_x::label), std::string(position_y::label),
               std::vector<std::string>{std::string(smoothing_length::label), std::string(continuity_rate::label)},
               reach);
           // The halo kept between steps (mpi.halo_margin): chosen (1 + m) times wider, sent again while it covers.
           build->keep_with(p.number("halo_margin", 0));
           return build;
         }});
  r.add({"halo_refresh_depth", "halo rows take their owners' depth solve (watching the search h)", "builtin",
         [](const engine::parameters&) {
           return std::make_unique<engine::halo_refresh>("halo_refresh_depth", "fluid", engine::phase::depth,
                                                         std::string(search_smoothing_length::label));
         }});
  r.add({"halo_pair_completion", "pairs of halo rows whose h outgrew the lists on their owner", "builtin",
         [](const engine::parameters&) { return std::make_unique<halo_pair_completion>(); }});
  r.add({"halo_refresh_gradients", "halo rows take their owners' gradients", "builtin", [](const engine::parameters&) {
           return std::make_unique<engine::halo_refresh>("halo_refresh_gradients", "fluid", engine::phase::gradients);
         }});
  r.add({"halo_drop", "drops the halo rows before the time step", "builtin", [](const engine::parameters&) {
           return std::make_unique<engine::halo_drop>("fluid", engine::phase::sources);
         }});
  r.add({"halo_copy", "copies the halo rows of the last build again, for plug-ins after the integration", "builtin",
         [](const engine::parameters&) { return std::make_unique<engine::halo_copy>("fluid", engine::phase::integrate); }});
  r.add({"halo_drop_plugins", "drops the halo rows again after the plug-ins", "builtin", [](const engine::parameters&) {
           return std::make_unique<engine::halo_drop>("fluid", engine::phase::integrate, "halo_drop_plugins");
         }});
  r.add({"global_timestep", "the smallest time step over the ranks", "builtin",
         [](const engine::parameters&) { return std::make_unique<engine::global_timestep>(); }});
}

double simulation::global_mass() {
  if (!distributed()) return total_mass();
  gather_begin();
  double m = comm_->rank() == 0 ? total_mass() : 0.0;
  gather_end();
  return comm_->sum(m);  // rank 0's value (the others add 0)
}

std::size_t simulation::global_fluid_count() {
  const auto n = static_cast<std::uint64_t>(world_.set("fluid").owned());
  return static_cast<std::size_t>(distributed() ? comm_->sum(n) : n);
}

std::vector<std::pair<double, double>> simulation::global_block_maxima(std::vector<std::pair<double, double>> local) {
  if (!distributed()) return local;
  // Every rank's (lattice area, largest area) pairs, combined by key and listed by lattice area.
  std::string mine(local.size() * sizeof(local[0]), '\0');
  if (!local.empty()) std::memcpy(mine.data(), local.data(), mine.size());
  std::vector<std::pair<double, double>> all;
  for (const auto& bytes : comm_->all_gather_bytes(mine)) {
    std::vector<std::pair<double, double>> theirs(bytes.size() / sizeof(local[0]));
    if (!theirs.empty()) std::memcpy(theirs.data(), bytes.data(), bytes.size());
    for (const auto& [a, amax] : theirs) {
      auto it = std::find_if(all.begin(), all.end(), [&](const auto& e) { return e.first == a; });
      if (it == all.end()) all.emplace_back(a, amax);
      else it->second = std::max(it->second, amax);
    }
  }
  std::sort(all.begin(), all.end());
  return all;
}

const engine::distributed_run* simulation::distributed_state() {
  if (!distributed() || !world_.has(engine::distributed_resource)) return nullptr;
  return &world_.get<engine::distributed_run>(std::string(engine::distributed_resource));
}

std::string simulation::distributed_timing_table() {
  if (!distributed()) return {};
  // Each rank's rows as text (name, then the value), gathered; rank 0 lays them out by rank.
  static const char* const counters[] = {"load_balance_bytes", "migration_bytes", "halo_bytes"};
  std::vector<std::string> names;
  std::string text;
  auto add = [&](const std::string& name, double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    text += name + '\n' + buf + '\n';
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  };
  for (const auto& t : profiler_.systems())
    if (!t.name.empty()) add(t.name, t.total_s);
  add("step (all systems)", profiler_.step_total_s());
  for (const char* c : counters) {
    const auto it = profiler_.counters().find(c);
    add(std::string(c) + " [B]", it == profiler_.counters().end() ? 0.0 : it->second.total);
  }
  const auto all = comm_->all_gather_bytes(text);
  if (comm_->rank() != 0) return {};
  std::vector<std::map<std::string, double>> by_rank(all.size());
  for (std::size_t r = 0; r < all.size(); ++r) {
    std::istringstream in(all[r]);
    std::string name, value;
    while (std::getline(in, name) && std::getline(in, value)) by_rank[r][name] += std::stod(value);
  }
  std::string out = "per rank (total wall time [s] of each system, bytes received over the run):\n";
  char cell[64];
  std::snprintf(cell, sizeof cell, "%-28s", "system / counter");
  out += cell;
  for (std::size_t r = 0; r < all.size(); ++r) {
    std::snprintf(cell, sizeof cell, " %12s", ("rank " + std::to_string(r)).c_str());
    out += cell;
  }
  out += "          max\n";
  for (const auto& name : names) {
    const bool bytes = name.find("[B]") != std::string::npos;
    std::snprintf(cell, sizeof cell, "%-28s", name.c_str());
    out += cell;
    double top = 0;
    for (const auto& m : by_rank) {
      const auto it = m.find(name);
      const double v = it == m.end() ? 0.0 : it->second;
      top = std::max(top, v);
      std::snprintf(cell, sizeof cell, bytes ? " %12.0f" : " %12.4f", v);
      out += cell;
    }
    std::snprintf(cell, sizeof cell, bytes ? " %12.0f\n" : " %12.4f\n", top);
    out += cell;
  }
  return out;
}

void simulation::check_distributable() const {
  if (!distributed()) return;
  const std::string why = " is not supported on more than one MPI rank yet (run it on one rank)";
  for (const auto& name : case_.plugins)
    if (!registry_.find_plugin(name).distributed)
      throw engine::input_error(case_.path + ": plug-in '" + name + "' (plugins = [...])" + why);
}

void simulation::partition_fluid() {
  // Every rank holds the whole set (the set-up is deterministic): each hands every size()-th particle to the
  // partition (recursive bisection or Zoltan's Hilbert curve, mpi.decomposition, cut by particle count), which
  // sends each to its owner. Rebalances (load_balance) cut again with the same method.
  auto& f = world_.set("fluid");
  const auto rank = static_cast<std::size_t>(comm_->rank()), ranks = static_cast<std::size_t>(comm_->size());
  std::vector<std::uint8_t> keep(f.size(), 0);
  for (std::size_t i = rank; i < keep.size(); i += ranks) keep[i] = 1;
  f.erase(keep);
  auto& dist = world_.emplace<engine::distributed_run>(std::string(engine::distributed_resource));
  dist.comm = comm_;
  dist.parts = engine::make_decomposition(*comm_, case_.dimension,
                                          engine::decomposition_method_from_name(case_.mpi.decomposition));
  auto px = f.get<position_x>(), py = f.get<position_y>();
  const std::vector<double> x(px.begin(), px.end()), y(py.begin(), py.end()), w(f.size(), 1.0);
  const std::vector<engine::particle_id_t> id(f.ids().begin(), f.ids().end());
  dist.migration = engine::migrate_rows(*comm_, f, dist.parts->partition(x, y, w, id));
  if (comm_->any(f.size() == 0))
    throw engine::input_error(case_.path + ": " + std::to_string(comm_->size()) +
                              " ranks for this case leave a rank without fluid particles; use fewer ranks");
}

void simulation::gather_begin() {
  if (!distributed()) return;
  auto& f = world_.set("fluid");
  const int rank = comm_->rank(), ranks = comm_->size();
  std::vector<std::uint32_t> rows(f.owned());
  for (std::size_t i = 0; i < rows.size(); ++i) rows[i] = static_cast<std::uint32_t>(i);
  std::string mine = f.pack_rows(rows);
  std::vector<std::string> send(static_cast<std::size_t>(ranks));
  if (rank != 0) send[0] = std::move(mine);
  const auto got = comm_->exchange(send);
  // Counter totals (each rank knows only those it reported), summed in rank order.
  std::string text;
  for (const auto& [name, c] : profiler_.counters()) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", c.total);
    text += name + '\n' + buf + '\n';
  }
  const auto all = comm_->all_gather_bytes(text);
  const auto gone = lost();
  gathered_lost_ = {comm_->sum(gone.mass), comm_->sum(gone.particles)};
  gathered_ = true;
  if (rank != 0) return;
  gathered_counters_.clear();
  for (const auto& t : all) {
    std::istringstream in(t);
    std::string name, value;
    while (std::getline(in, name) && std::getline(in, value)) gathered_counters_[name] += std::stod(value);
  }
  auto whole = std::make_unique<engine::particle_store>(f.empty_copy());
  whole->unpack_rows(mine);
  for (int r = 1; r < ranks; ++r) whole->unpack_rows(got[static_cast<std::size_t>(r)]);
  const auto ids = whole->ids();
  // The rows in id order: each row placed at its id (ids are unique and below the store's next id), then the
  // places read in order (a comparison sort of 50k rows took 5-10 ms here).
  constexpr std::uint32_t none = ~std::uint32_t(0);
  std::vector<std::uint32_t> at_id(whole->next_id(), none), order;
  for (std::size_t i = 0; i < ids.size(); ++i) at_id[ids[i]] = static_cast<std::uint32_t>(i);
  order.reserve(ids.size());
  for (const auto row : at_id)
    if (row != none) order.push_back(row);
  std::vector<real> buffer;
  whole->reorder(order, buffer, scheduler().par());  // (streaming copies, not the cycles of the in-place permute)
  own_fluid_ = std::make_unique<engine::particle_store>(std::move(f));
  f = std::move(*whole);
}

void simulation::gather_end() {
  if (!gathered_) return;
  gathered_ = false;
  if (own_fluid_) {
    world_.set("fluid") = std::move(*own_fluid_);
    own_fluid_.reset();
  }
}

}  // namespace swsph::systems
