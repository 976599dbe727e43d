/// \file open_boundary_exchange.cpp
/// Fluid ↔ buffer conversion, creation and deletion at open boundaries (scheme.md §16.4).

#include "systems/boundaries/open_boundary_exchange.hpp"

#include <algorithm>
#include <cmath>

#include "components/neighbours.hpp"
#include "components/open_boundary.hpp"
#include "components/particle.hpp"
#include "components/shallow_water.hpp"
#include "engine/binary_io.hpp"
#include "engine/cell_grid.hpp"
#include "engine/halo_exchange.hpp"
#include "engine/step_context.hpp"
#include "engine/world.hpp"
#include "systems/boundaries/open_boundary_records.hpp"
#include "systems/commands/lost_fluid.hpp"
#include "systems/setup/initial_particles.hpp"
#include "systems/solver/solver_settings.hpp"

namespace swsph::systems {

using namespace components;

namespace {
const std::string ob_set(sets::open_boundary);

using carried = carried_state;

/// Writes the carried state into row r of a fluid or buffer store (ρ = ρw d).
void put_carried(engine::particle_store& s, std::size_t r, const carried& c, real rho_w) {
  s.get<position_x>()[r] = c.x;
  s.get<position_y>()[r] = c.y;
  s.get<velocity_x>()[r] = c.u;
  s.get<velocity_y>()[r] = c.v;
  s.get<half_velocity_x>()[r] = c.hu;
  s.get<half_velocity_y>()[r] = c.hv;
  s.get<mass>()[r] = c.m;
  s.get<depth>()[r] = c.d;
  s.get<density>()[r] = rho_w * c.d;
  s.get<smoothing_length>()[r] = c.h;
  s.get<reference_depth>()[r] = c.d0;
  s.get<reference_smoothing_length>()[r] = c.h0;
}
}  // namespace

void open_boundary_exchange::declare(engine::access& a) const {
  for (const std::string& s : {std::string("fluid"), ob_set}) {
    a.read<position_x>(s).read<position_y>(s).read<velocity_x>(s).read<velocity_y>(s);
    a.read<half_velocity_x>(s).read<half_velocity_y>(s).read<mass>(s).read<depth>(s).read<smoothing_length>(s);
    a.read<reference_depth>(s).read<reference_smoothing_length>(s).read<engine::particle_id>(s);
  }
  a.read<open_boundary_index>(ob_set);
  a.read_resource(open_boundaries_resource).read_resource(settings_resource);
  a.write_resource(open_boundary_flux_resource).write_resource(lost_fluid_resource);
  if (distributed_) a.read_resource(engine::distributed_resource);
}

void open_boundary_exchange::attach(engine::world& w) {
  if (!w.has(open_boundary_flux_resource)) w.emplace<open_boundary_flux>(open_boundary_flux_resource);
  flux_ = &w.get<open_boundary_flux>(open_boundary_flux_resource);
  if (!w.has(lost_fluid_resource)) w.emplace<lost_fluid>(lost_fluid_resource);
}

void open_boundary_exchange::save_state(std::ostream& os) const {
  engine::put_binary(os, *flux_);
}

void open_boundary_exchange::load_state(std::istream& is) { *flux_ = engine::take_binary<open_boundary_flux>(is); }

void open_boundary_exchange::run(engine::step_context& ctx) {
  const auto& obs = ctx.read_resource<std::vector<open_boundary_config>>(open_boundaries_resource);
  const auto& st = ctx.read_resource<solver_settings>(settings_resource);
  auto& flux = ctx.write_resource<open_boundary_flux>(open_boundary_flux_resource);
  struct columns {
    std::span<const real> x, y, u, v, hu, hv, m, d, h, d0, h0;
    std::span<const engine::particle_id_t> id;
    carried at(std::size_t i) const { return {x[i], y[i], u[i], v[i], hu[i], hv[i], m[i], d[i], h[i], d0[i], h0[i]}; }
  };
  auto read_set = [&](const std::string& s) {
    return columns{ctx.read<position_x>(s),       ctx.read<position_y>(s),       ctx.read<velocity_x>(s),
                   ctx.read<velocity_y>(s),       ctx.read<half_velocity_x>(s),  ctx.read<half_velocity_y>(s),
                   ctx.read<mass>(s),             ctx.read<depth>(s),            ctx.read<smoothing_length>(s),
                   ctx.read<reference_depth>(s),  ctx.read<reference_smoothing_length>(s),
                   ctx.read<engine::particle_id>(s)};
  };
  const columns f = read_set("fluid"), o = read_set(ob_set);
  auto ok = ctx.read<open_boundary_index>(ob_set);
  std::vector<boundary_frame> frames;
  for (const auto& b : obs) frames.emplace_back(b);
  const std::size_t nb = obs.size();
  // Owned rows only (a distributed run has no halo rows here; its plug-ins' halo copy comes later).
  const std::size_t nf = ctx.owned("fluid");
  engine::communicator* comm =
      distributed_ ? ctx.read_resource<engine::distributed_run>(engine::distributed_resource).comm : nullptr;
  const int me = comm ? comm->rank() : 0;

  // Fluid: 0 stays, 1 + b leaves through boundary b, `outside` leaves the domain box.
  constexpr std::uint32_t outside = UINT32_MAX;
  flag_.assign(nf, 0);
  // A particle past a boundary left through it even if the same step also took it out of the box.
  engine::parallel_for(ctx.par(), nf, [&](std::size_t i) {
    for (std::size_t b = 0; b < nb; ++b)
      if (frames[b].xi(f.x[i], f.y[i]) < 0 && frames[b].lateral(frames[b].zeta(f.x[i], f.y[i]))) {
        flag_[i] = static_cast<std::uint32_t>(1 + b);
        return;
      }
    if (f.x[i] < x_min_ || f.x[i] > x_max_ || f.y[i] < y_min_ || f.y[i] > y_max_) flag_[i] = outside;
  });

  // Buffer particles that survive this step (their positions are what δ_min checks see), plus those
  // created in it.
  std::vector<std::uint8_t> alive(o.x.size(), 1);
  std::vector<std::pair<real, real>> created;
  auto& cmd = ctx.commands();
  auto destroy_buffer = [&](std::size_t k) {
    if (!alive[k]) return;
    alive[k] = 0;
    cmd.destroy(ob_set, o.id[k]);
  };
  for (std::size_t k = 0; k < o.x.size(); ++k) {
    const auto& fr = frames[ok[k]];
    const double xi = fr.xi(o.x[k], o.y[k]), z = fr.zeta(o.x[k], o.y[k]);
    if (xi < -2 * obs[ok[k]].spacing || !fr.lateral(z) || o.x[k] < x_min_ - 4 * obs[ok[k]].spacing ||
        o.x[k] > x_max_ + 4 * obs[ok[k]].spacing || o.y[k] < y_min_ - 4 * obs[ok[k]].spacing ||
        o.y[k] > y_max_ + 4 * obs[ok[k]].spacing)
      destroy_buffer(k);
  }
  // Buffer particles binned by the largest δ_min, so distance checks look at neighbouring cells only.
  double dmin_max = 0;
  for (const auto& b : obs) dmin_max = std::max(dmin_max, b.min_distance);
  grid_.build(o.x, o.y, static_cast<real>(dmin_max), ctx.par(), "set 'open_boundary'");
  // The buffer particles in the order the decisions below take them: by row, or with the canonical order by id
  // (so the answer does not depend on the buffer store's order either).
  buffer_order_.resize(o.x.size());
  for (std::uint32_t k = 0; k < buffer_order_.size(); ++k) buffer_order_[k] = k;
  if (canonical_)
    std::sort(buffer_order_.begin(), buffer_order_.end(), [&](std::uint32_t a, std::uint32_t b) { return o.id[a] < o.id[b]; });
  buffer_rank_.resize(o.x.size());
  for (std::uint32_t q = 0; q < buffer_order_.size(); ++q) buffer_rank_[buffer_order_[q]] = q;
  // Close pairs: the later one in that order goes.
  for (const std::uint32_t k : buffer_order_) {
    if (!alive[k]) continue;
    const real dmin = static_cast<real>(obs[ok[k]].min_distance);
    grid_.for_each_candidate(o.x[k], o.y[k], [&](std::uint32_t l) {
      if (buffer_rank_[l] <= buffer_rank_[k] || !alive[l] || ok[l] != ok[k]) return;
      const real dx = o.x[k] - o.x[l], dy = o.y[k] - o.y[l];
      if (dx * dx + dy * dy < dmin * dmin) destroy_buffer(l);
    });
  }
  auto buffer_near = [&](real x, real y, real dmin, std::size_t skip) {
    bool found = false;
    grid_.for_each_candidate(x, y, [&](std::uint32_t l) {
      if (found || l == skip || !alive[l]) return;
      const real dx = x - o.x[l], dy = y - o.y[l];
      found = dx * dx + dy * dy < dmin * dmin;
    });
    if (found) return true;
    for (const auto& [cx, cy] : created) {
      const real dx = x - cx, dy = y - cy;
      if (dx * dx + dy * dy < dmin * dmin) return true;
    }
    return false;
  };
  const real rho_w = st.water_density, dm = static_cast<real>(st.dim);

  // Buffer → fluid, with a replacement buffer particle 2Δ_k upstream.
  // Fluid within 4Δ_k of a boundary, binned in cells of the largest 4Δ_k: a nearest neighbour found in the
  // 3x3 block within one cell is the nearest of all; otherwise every candidate is scanned.
  near_fluid_.clear();
  double reach = 0;
  for (const auto& b : obs) reach = std::max(reach, 4 * b.spacing);
  for (std::uint32_t i = 0; i < nf; ++i)
    if (flag_[i] == 0)
      for (std::size_t b = 0; b < nb; ++b) {
        const double xi = frames[b].xi(f.x[i], f.y[i]);
        if (xi < 4 * obs[b].spacing) {
          near_fluid_.push_back({f.id[i], f.x[i], f.y[i], me});
          break;
        }
      }
  order_records(near_fluid_, canonical_, comm);  // over MPI every rank's, in id order
  near_x_.clear();
  near_y_.clear();
  for (const auto& n : near_fluid_) {
    near_x_.push_back(n.x);
    near_y_.push_back(n.y);
  }
  fluid_grid_.build(near_x_, near_y_, static_cast<real>(reach), ctx.par(), "fluid near open boundaries");
  const real cell2 = fluid_grid_.cell_size() * fluid_grid_.cell_size();
  // Over MPI the j-th new fluid particle of the step (buffer order, the same on every rank) takes the id
  // base + j, base the next id before the step, as one rank issues them; the owner of its template creates it.
  engine::particle_id_t base = 0, issued = 0;
  if (comm) {
    std::uint64_t crossing = 0;
    for (std::size_t k = 0; k < o.x.size(); ++k) crossing += alive[k] && frames[ok[k]].xi(o.x[k], o.y[k]) > 0;
    if (crossing) base = comm->max(static_cast<std::uint64_t>(ctx.next_id("fluid")));
  }
  std::uint64_t created_here = 0;
  for (const std::uint32_t k : buffer_order_) {
    if (!alive[k]) continue;
    const auto& b = obs[ok[k]];
    const auto& fr = frames[ok[k]];
    if (!(fr.xi(o.x[k], o.y[k]) > 0)) continue;
    const carried c = o.at(k);
    // Nearest fluid particle: the template of the new one's other columns (ties: the earlier in the list, i.e.
    // the lower row, or with the canonical order the lower id).
    std::size_t best = near_fluid_.size();
    real best_r2 = 0;
    auto consider = [&](std::uint32_t k2) {
      const real dx = near_fluid_[k2].x - c.x, dy = near_fluid_[k2].y - c.y, r2 = dx * dx + dy * dy;
      if (best == near_fluid_.size() || r2 < best_r2 || (r2 == best_r2 && k2 < best)) {
        best = k2;
        best_r2 = r2;
      }
    };
    fluid_grid_.for_each_candidate(c.x, c.y, consider);
    if (best == near_fluid_.size() || best_r2 > cell2)
      for (std::uint32_t k2 = 0; k2 < near_fluid_.size(); ++k2) consider(k2);
    carried cf = o.at(k);
    cf.d0 = cf.d;  // the fluid's reference state is the one it enters with
    auto init_fluid = [cf, rho_w, dm, flat = flat_bed_, fb = flat_elevation_, fn = flat_manning_](
                          engine::particle_store& s, std::size_t r) {
      put_carried(s, r, cf, rho_w);
      if (flat) {
        s.get<bed_elevation>()[r] = fb;
        s.get<manning>()[r] = fn;
      }
      const carried& c = cf;
      s.get<reference_mass>()[r] = c.m;
      s.get<search_smoothing_length>()[r] = c.h;
      s.get<alpha>()[r] = dm * rho_w * c.d;
      s.get<continuity_rate>()[r] = 0;
      s.get<step_start_x>()[r] = c.x;  // it starts its life here: no path to check
      s.get<step_start_y>()[r] = c.y;
    };
    const bool templated = best < near_fluid_.size();
    const engine::particle_id_t tid = templated ? near_fluid_[best].id : 0;
    if (!comm) {
      cmd.spawn("fluid", init_fluid, templated ? &tid : nullptr);
      ++created_here;
    } else if ((templated ? near_fluid_[best].rank : 0) == me) {
      cmd.spawn_with_id("fluid", init_fluid, templated ? &tid : nullptr, base + issued);
      ++created_here;
    }
    ++issued;
    flux.inflow_mass += static_cast<double>(c.m);
    ++flux.entered;
    destroy_buffer(k);
    const real px = c.x - static_cast<real>(2 * b.spacing * b.nx), py = c.y - static_cast<real>(2 * b.spacing * b.ny);
    if (!buffer_near(px, py, static_cast<real>(b.min_distance), k)) {
      const engine::particle_id_t tid = o.id[k];
      cmd.spawn(ob_set, [px, py](engine::particle_store& s, std::size_t r) {
        s.get<position_x>()[r] = px;
        s.get<position_y>()[r] = py;
      }, &tid);
      created.emplace_back(px, py);
    }
  }

  if (comm && issued) cmd.reserve_ids("fluid", base + issued);

  // Fluid → buffer (or removed): the owner removes its particles; those that leave through a boundary are then
  // listed (over MPI every rank's, in id order) and every rank adds the same buffer particles and tallies.
  leaving_.clear();
  std::uint64_t removed_here = 0;
  for (std::size_t i = 0; i < nf; ++i) {
    if (flag_[i] == 0) continue;
    cmd.destroy("fluid", f.id[i]);
    if (flag_[i] == outside) {  // out of the box away from every open boundary: water lost
      auto& gone = ctx.write_resource<lost_fluid>(lost_fluid_resource);
      gone.mass += static_cast<double>(f.m[i]);
      ++gone.particles;
      continue;
    }
    leaving_.push_back({f.id[i], static_cast<std::uint32_t>(flag_[i] - 1u), f.at(i)});
    ++removed_here;
  }
  order_records(leaving_, canonical_, comm);
  for (const auto& l : leaving_) {
    flux.outflow_mass += static_cast<double>(l.c.m);
    ++flux.left;
    const std::uint32_t bi = l.boundary;
    const auto& b = obs[bi];
    carried c = l.c;
    c.d0 = c.d;  // the buffer's fallback depth is the last one it had
    if (frames[bi].xi(c.x, c.y) < -2 * b.spacing || buffer_near(c.x, c.y, static_cast<real>(b.min_distance), o.x.size()))
      continue;
    const real lat = static_cast<real>(b.length() / static_cast<double>(lattice_count(b.length(), b.spacing)));
    cmd.spawn(ob_set, [c, bi, lat, rho_w](engine::particle_store& s, std::size_t r) {
      put_carried(s, r, c, rho_w);
      s.get<open_boundary_index>()[r] = bi;
      s.get<open_boundary_lateral_spacing>()[r] = lat;
    });
    created.emplace_back(c.x, c.y);
  }
  // This rank's share (the profiler's totals are summed over the ranks; the tally is every rank's).
  ctx.report("open_boundary_entered", static_cast<double>(created_here));
  ctx.report("open_boundary_left", static_cast<double>(removed_here));
}

}  // namespace swsph::systems
