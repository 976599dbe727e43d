/// \file depth_newton.cpp
/// Predictor and gather Newton-Raphson for the area density (scheme.md §9).

#include "systems/depth_newton/depth_newton.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "components/neighbours.hpp"
#include "components/particle.hpp"
#include "components/shallow_water.hpp"
#include "engine/neighbour_list.hpp"
#include "engine/neighbour_list_insert.hpp"
#include "engine/simd.hpp"
#include "engine/step_context.hpp"
#include "systems/boundaries/buffer_view.hpp"
#include "systems/boundaries/virtual_images.hpp"
#include "systems/depth_newton/depth_predictor.hpp"
#include "systems/depth_newton/smoothing_length_cap.hpp"
#include "systems/neighbour_search/halo_pair_completion.hpp"
#include "systems/solver/solver_settings.hpp"

namespace swsph::systems {

using namespace components;
namespace stdx = engine::stdx;

namespace {
/// Up to this many outgrown particles test every particle for the pairs they gained; more use a cell grid.
constexpr std::size_t patch_limit = 32;
}  // namespace

void depth_newton::declare(engine::access& a) const {
  a.read<position_x>("fluid").read<position_y>("fluid").read<mass>("fluid").read<reference_mass>("fluid");
  a.read<reference_depth>("fluid").read<reference_smoothing_length>("fluid").read<continuity_rate>("fluid");
  a.read<velocity_x>("fluid").read<velocity_y>("fluid");
  if (canonical_) a.read<engine::particle_id>("fluid");
  if (canonical_ && open_) a.read<engine::particle_id>(components::sets::open_boundary);
  // Over MPI a round that grows a support past the halo radius extends the halo (appends halo rows).
  if (distributed_) a.write_resource(engine::distributed_resource).appends_halo("fluid");
  a.write<density>("fluid").write<depth>("fluid").write<smoothing_length>("fluid");
  a.write<search_smoothing_length>("fluid");
  a.write_resource(neighbours::fluid_fluid).read_resource(settings_resource);
  if (walls_) {
    declare_virtual_reads(a);
    a.write_resource(neighbours::fluid_virtual);
    // On a bed the images follow the bed along the wall (systems/boundaries/virtual_images.hpp).
    if (bed_) a.read<bed_gradient_x>("fluid").read<bed_gradient_y>("fluid");
  }
  if (open_) {
    declare_buffer_reads(a);
    a.write_resource(neighbours::fluid_open_boundary);
  }
  a.write_resource(engine::scratch_resource);
}

void depth_newton::attach(engine::world& w) {
  if (!w.has(engine::scratch_resource)) w.emplace<engine::scratch>(engine::scratch_resource);
}

namespace {
/// Grows the lists of the particles in `grown` to their current h (see the header).
void grow_lists(std::span<const std::uint32_t> grown, std::span<const real> x, std::span<const real> y,
                std::span<const real> h, std::span<real> hs, std::span<const engine::particle_id_t> ids,
                const solver_settings& st, engine::neighbour_list& ff,
                engine::neighbour_list* fv, const virtual_view& vv, engine::neighbour_list* fo,
                const buffer_view& bv, std::span<const engine::particle_id_t> buffer_ids, engine::cell_grid& grid,
                engine::parallel& par) {
  // The lists' h of the grown particles becomes their h; every pair the criteria then admit that the lists
  // lack is added (fluid pairs both ways: the fluid list is symmetric). The candidates are every particle
  // (a few grown particles: cheaper than any search structure), or for many the 3x3 cells around each in a
  // grid of cells as wide as the widest reach. Either way the lists end with the pairs the criterion admits
  // at the lists' new h, in the search's order (the neighbours' ids).
  for (auto i : grown) hs[i] = h[i];
  const real skin = st.search_skin, s2 = st.support * st.support;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> adds;
  const std::size_t n = x.size(), owned = ff.sources();  // candidates: every row; lists: the owned rows'
  auto test = [&](std::uint32_t i, real hi, std::uint32_t j) {
    if (j == i) return;
    const real dx = x[i] - x[j], dy = y[i] - y[j];
    const real r2 = dx * dx + dy * dy, hm = std::max(hi, skin * hs[j]);
    if (!(r2 < s2 * hm * hm)) return;
    if (!engine::listed(ff, i, j)) adds.emplace_back(i, j);
    if (j < owned && !engine::listed(ff, j, i)) adds.emplace_back(j, i);  // a halo row's owner adds its side
  };
  if (grown.size() <= patch_limit) {
    // Every row a candidate, a vector at a time: the vector test only lets through the rows that may pass
    // (a bound 64 ulps wider, so that no rounding or contraction of r² can drop a pair), which `test` decides.
    using engine::vreal;
    const real loose = s2 * (1 + 64 * std::numeric_limits<real>::epsilon());
    for (auto i : grown) {
      const real hi = skin * hs[i];
      const vreal xi = x[i], yi = y[i], vhi = hi;
      std::uint32_t j0 = 0;
      for (; j0 + engine::lanes <= n; j0 += static_cast<std::uint32_t>(engine::lanes)) {
        vreal xj, yj, hj;
        xj.copy_from(x.data() + j0, stdx::element_aligned);
        yj.copy_from(y.data() + j0, stdx::element_aligned);
        hj.copy_from(hs.data() + j0, stdx::element_aligned);
        const vreal dx = xi - xj, dy = yi - yj, hm = engine::vmax(vhi, skin * hj);
        for (std::uint32_t bits = engine::lane_bits(dx * dx + dy * dy < loose * hm * hm); bits; bits &= bits - 1)
          test(i, hi, j0 + static_cast<std::uint32_t>(std::countr_zero(bits)));
      }
      for (; j0 < n; ++j0) test(i, hi, j0);
    }
  } else {
    real widest = 0;
    for (std::size_t j = 0; j < n; ++j) widest = std::max(widest, hs[j]);
    grid.build(x, y, st.support * skin * widest, par, "set 'fluid'");
    for (auto i : grown) grid.for_each_candidate(x[i], y[i], [&](std::uint32_t j) { test(i, skin * hs[i], j); });
  }
  std::vector<std::uint32_t> touched;
  for (const auto& pair : adds) touched.push_back(pair.first);
  std::sort(touched.begin(), touched.end());
  touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
  engine::add_pairs(ff, adds, &par);
  if (!ids.empty()) engine::sort_by_key(ff, std::span<const std::uint32_t>(touched), ids);  // canonical order
  auto one_way = [&](engine::neighbour_list& nl, std::span<const real> tx, std::span<const real> ty) {
    adds.clear();
    for (auto i : grown) {
      const real hi = skin * hs[i];
      for (std::uint32_t j = 0; j < tx.size(); ++j) {
        const real dx = x[i] - tx[j], dy = y[i] - ty[j];
        if (dx * dx + dy * dy < s2 * hi * hi && !engine::listed(nl, i, j)) adds.emplace_back(i, j);
      }
    }
    engine::add_pairs(nl, adds, &par);
  };
  if (fv) one_way(*fv, vv.x, vv.y);
  if (fo) {
    one_way(*fo, bv.x, bv.y);
    // The canonical order of the lists against the (moving) buffer set: by buffer id (neighbour_search).
    if (!buffer_ids.empty()) engine::sort_by_key(*fo, grown, buffer_ids);
  }
}
}  // namespace

void depth_newton::run(engine::step_context& ctx) {
  const auto& st = ctx.read_resource<solver_settings>(settings_resource);
  std::span<const real> x, y, m, mref, d0, h0, D, u, v, gbx, gby;  // gb*: the bed gradient (walls on a bed)
  std::span<real> rho, d, h, hs;
  // The fluid's columns (again after a halo extension, which appends rows: engine::extend_halo).
  auto bind_fluid = [&] {
    x = ctx.read<position_x>("fluid");
    y = ctx.read<position_y>("fluid");
    m = ctx.read<mass>("fluid");
    mref = ctx.read<reference_mass>("fluid");
    d0 = ctx.read<reference_depth>("fluid");
    h0 = ctx.read<reference_smoothing_length>("fluid");
    D = ctx.read<continuity_rate>("fluid");
    u = ctx.read<velocity_x>("fluid");
    v = ctx.read<velocity_y>("fluid");
    rho = ctx.write<density>("fluid");
    d = ctx.write<depth>("fluid");
    h = ctx.write<smoothing_length>("fluid");
    hs = ctx.write<search_smoothing_length>("fluid");
    if (walls_ && bed_) {
      gbx = ctx.read<bed_gradient_x>("fluid");
      gby = ctx.read<bed_gradient_y>("fluid");
    }
  };
  bind_fluid();
  auto& ff = ctx.write_resource<engine::neighbour_list>(neighbours::fluid_fluid);
  engine::neighbour_list empty;
  engine::neighbour_list* fv = walls_ ? &ctx.write_resource<engine::neighbour_list>(neighbours::fluid_virtual)
                                      : &empty;
  virtual_view vv;
  if (walls_) vv = read_virtual(ctx);
  buffer_view bv;
  engine::neighbour_list* fo = nullptr;
  if (open_) {
    bv = read_buffer(ctx);
    fo = &ctx.write_resource<engine::neighbour_list>(neighbours::fluid_open_boundary);
  }
  auto* dist = distributed_ ? &ctx.write_resource<engine::distributed_run>(engine::distributed_resource) : nullptr;
  const std::size_t n = ctx.owned("fluid");  // the rows solved here; halo rows (a distributed run) are neighbours
  const int dim = st.dim;
  const real dm = static_cast<real>(dim);
  const real rho_w = st.water_density;
  const real dt = static_cast<real>(ctx.clock().dt);
  const real inv_dm = 1 / dm;
  const real image_factor = 2 * st.h_over_dx;
  // h = h0 (ρ_ref/ρ)^{1/d_m}; in 2-D the power is a square root (exact rounding, no pow call).
  auto law = [&](std::size_t i, real r) {
    return law_smoothing_length(dim, h0[i], rho_w * d0[i], r);
  };

  // Predictor (Algorithm 4 stage 1, depth_predictor.hpp); the larger of the step's starting and predicted h
  // is kept for the growth bound of every round (not the predicted h alone: after a violent compression the
  // predictor's h undershoots, and a bound on it kept the solve from recovering: h fell to 7e-8 m within 127
  // steps of the Malpasset 10 m run).
  // (A search again below takes the pool's slots too: it then finds slot 0 taken, uses a vector of its own,
  // and this bound, given back last, takes the slot back.)
  auto& pool = ctx.write_resource<engine::scratch>(engine::scratch_resource);
  engine::scratch_vector<real> h_start(&pool, 0);
  auto& h_pred = h_start.v;
  h_pred.resize(n);
  engine::parallel_for(ctx.par(), n, [&](std::size_t i) {
    rho[i] *= predictor_factor(1 + dt * D[i]);
    const real before = h[i];
    h[i] = predicted_smoothing_length(h[i], dt, D[i], inv_dm);
    h_pred[i] = std::max(before, h[i]);
  });
  const auto step = ctx.clock().step;
  const bool iterate = st.newton_every <= 1 || step % static_cast<std::uint64_t>(st.newton_every) == 0;

  struct tally {
    std::size_t iterations = 0, worst = 0, fallbacks = 0, outgrown = 0;
  };
  tally total;
  // Round 0 solves every particle; a later round only those whose h outgrew the lists in the round before
  // (every other particle's list covered its support, and its sum does not depend on the others' densities).
  auto& todo = todo_;
  todo.clear();
  for (int round = 0; iterate && round < 4; ++round) {
    const std::size_t count = round == 0 ? n : todo.size();
    const tally t = with_kernel(st.kernel, [&](auto kern) {
      const real kappa = decltype(kern)::support;
      const engine::vreal lane([](auto l) { return static_cast<real>(l); });
      auto solve = [&](std::size_t k) {
            const std::size_t i = round == 0 ? k : todo[k];
            tally out;
            using engine::vreal;
            const vreal xi = x[i], yi = y[i];
            const auto self = static_cast<std::uint32_t>(i);
            const std::uint32_t end = ff.offset[i + 1];
            const std::uint32_t* index = ff.index.data();
            // The bound of this step (smoothing_length_cap.hpp): the minimum-depth cap, and at most
            // h_growth_limit times the larger of the starting and predicted h.
            const real hcap = smoothing_length_bound(st, h0[i], d0[i], h_pred[i]);
            real r_i = rho[i], h_i = law(i, r_i);
            // At the cap h no longer follows ρ, so S does not depend on ρ and the exact Newton step for
            // ρ − S = 0 is ρ = S. The variable-h step would use α, which assumes dh/dρ ≠ 0: there its map has
            // slope 1 − d_m ρ/α at the root, so for Ω = α/(d_m ρ) < ½ (a thin particle with few neighbours)
            // it oscillates with growing amplitude and can end on a depth far below the particle's own kernel
            // term (seen at the dry front of box_obstacle at 0.002 m: d = 1e-5 m, 1/ρ² = 7e3, neighbours shot
            // off at 50 m/s).
            bool capped = h_i >= hcap;
            h_i = std::min(h_i, hcap);
            bool fixed_point = false;
            for (int k = 0; k <= st.newton_max_iterations; ++k) {
              const real reach2 = kappa * kappa * h_i * h_i;
              // Fluid neighbours in lane-width blocks (engine/simd.hpp); the padding lanes are masked by
              // their lane number (a coincident particle does count here, with W(0)).
              const vreal ih = real(1) / h_i;
              vreal vS = 0, valpha = 0;
              for (std::uint32_t e = ff.offset[i]; e < end; e += static_cast<std::uint32_t>(engine::lanes)) {
                const auto b = engine::block_at(index, e, end, self);
                const vreal dx = xi - engine::gather(x, b), dy = yi - engine::gather(y, b);
                const vreal r2 = dx * dx + dy * dy;
                const auto in = r2 < reach2 && lane < static_cast<real>(b.used);
                if (stdx::none_of(in)) continue;
                const vreal r = sqrt(r2);
                const auto kv = decltype(kern)::eval_inv(r, ih, dim);
                const vreal mj = engine::gather(m, b);
                stdx::where(in, vS) += mj * kv.f;
                stdx::where(in, valpha) -= mj * r * kv.df;
              }
              real S = m[i] * kern.w(0, h_i, dim) + stdx::reduce(vS), alpha = stdx::reduce(valpha);
              if (walls_) {
                // Images follow the bed along the wall, with the iterate's depth ρ/ρ_w.
                image_source src{x[i], y[i], u[i], v[i], h_i, h0[i], mref[i]};
                if (!gbx.empty() && r_i > 0) {
                  src.slope_x = gbx[i] * rho_w / r_i;
                  src.slope_y = gby[i] * rho_w / r_i;
                }
                for_each_image(vv, *fv, i, src, image_factor, [&](const mirror_image& im) {
                  const real dx = x[i] - im.x, dy = y[i] - im.y;
                  const real r2 = dx * dx + dy * dy;
                  if (r2 >= reach2 || r2 <= real(1e-18)) return;
                  const real r = std::sqrt(r2);
                  const auto kv = kern.eval(r, h_i, dim);
                  S += im.mass * kv.w;
                  alpha -= im.mass * r * kv.dw;
                });
              }
              if (fo)
                for (auto o : fo->of(i)) {
                  const real dx = x[i] - bv.x[o], dy = y[i] - bv.y[o];
                  const real r2 = dx * dx + dy * dy;
                  if (r2 >= reach2) continue;
                  const real r = std::sqrt(r2);
                  const auto kv = kern.eval(r, h_i, dim);
                  S += bv.m[o] * kv.w;
                  alpha -= bv.m[o] * r * kv.dw;
                }
              const real R = r_i - S;
              const real err = std::abs(R) / r_i;
              real next = fixed_point || capped ? S : r_i * (1 - dm * R / (dm * R + alpha));
              if (!fixed_point && !(next > 0 && std::isfinite(next))) {
                fixed_point = true;
                ++out.fallbacks;
                next = S;
              }
              // A kernel with negative lobes (super-Gaussian) can make the sum itself non-positive: keep the
              // last positive density rather than produce a negative depth.
              if (!(next > 0 && std::isfinite(next))) next = r_i;
              r_i = next;
              h_i = fixed_point ? std::max(h0[i], law(i, r_i)) : law(i, r_i);
              capped = h_i >= hcap;
              h_i = std::min(h_i, hcap);
              ++out.iterations;
              if (err <= st.newton_tolerance) break;
            }
            out.worst = out.iterations;
            rho[i] = r_i;
            h[i] = h_i;
            out.outgrown = h_i > st.search_skin * hs[i];
            return out;
          };
      auto combine = [](tally a, tally b) {
        return tally{a.iterations + b.iterations, std::max(a.worst, b.worst), a.fallbacks + b.fallbacks,
                     a.outgrown + b.outgrown};
      };
      // Every row (round 0) or the rows to solve again, shared out by their pairs (as the pair passes; a row's
      // Newton passes each read its list). The tallies are integers and maxima, so their sum over the runs is
      // exact in any order.
      std::vector<tally> part(engine::cost_runs_per_thread * static_cast<std::size_t>(ctx.par().threads()) + 1);
      std::span<const std::uint32_t> pairs_before(ff.offset.data(), count + 1);
      if (round > 0) {
        todo_pairs_.resize(count + 1);
        todo_pairs_[0] = 0;
        for (std::size_t k = 0; k < count; ++k)
          todo_pairs_[k + 1] = todo_pairs_[k] + (ff.offset[todo[k] + 1] - ff.offset[todo[k]]);
        pairs_before = todo_pairs_;
      }
      const std::size_t runs = engine::for_each_run_by_cost(
          ctx.par(), count, pairs_before, engine::lanes, [&](std::size_t r, std::size_t b, std::size_t e) {
            tally acc;
            for (std::size_t k = b; k < e; ++k) acc = combine(acc, solve(k));
            part[r] = acc;
          });
      tally all;
      for (std::size_t r = 0; r < runs; ++r) all = combine(all, part[r]);
      return all;
    });
    total.iterations += t.iterations;
    total.worst = std::max(total.worst, t.worst);
    total.fallbacks += t.fallbacks;
    // Over MPI every rank takes the same rounds (the lists of the halo rows' neighbours grow with them).
    if (!(dist ? dist->comm->any(t.outgrown != 0) : t.outgrown != 0)) break;
    // Some h outgrew the lists: grow those particles' lists in place and solve them again from their current
    // state (the others' sums do not change: they use their own h).
    std::vector<std::uint32_t> outgrown;
    for (std::size_t k = 0; k < count; ++k) {
      const std::size_t i = round == 0 ? k : todo[k];
      if (h[i] > st.search_skin * hs[i]) outgrown.push_back(static_cast<std::uint32_t>(i));
    }
    todo.swap(outgrown);
    // With the canonical order every outgrown particle is patched (through a cell grid when many): a search
    // again would use the halo rows' stale h in a distributed run; the pairs are those the criterion admits at
    // the grown h either way.
    if (canonical_ || todo.size() <= patch_limit) {
      std::vector<std::uint32_t> halo_grown, halo_added;
      if (dist) {
        for (auto i : todo) hs[i] = h[i];
        // A grown support that crosses into another part farther than the halo radius (the build's covers the
        // search h): every rank sends the rows the wider radius reaches, before any list grows (every rank
        // in the same rounds). Only the grown rows can widen it: the others' supports are the search's.
        std::vector<double> gx(todo.size()), gy(todo.size()), reach(todo.size());
        for (std::size_t k = 0; k < todo.size(); ++k) {
          gx[k] = x[todo[k]];
          gy[k] = y[todo[k]];
          reach[k] = static_cast<double>(st.support * st.search_skin * hs[todo[k]]);
        }
        const double before = dist->halo_radius;
        const double wider = engine::crossing_reach(*dist->parts, dist->comm->rank(), dist->comm->size(), gx, gy, reach);
        halo_added = engine::extend_halo(*dist, ctx.structural("fluid"), position_x::label, position_y::label, wider);
        if (dist->halo_radius != before) {
          bind_fluid();
          ctx.report("halo_extensions", 1);
        }
        halo_grown = share_grown_search_h(ctx, *dist, todo, hs);
      }
      const auto ids = canonical_ ? ctx.read<engine::particle_id>("fluid") : std::span<const engine::particle_id_t>{};
      const auto buffer_ids = canonical_ && fo ? ctx.read<engine::particle_id>(components::sets::open_boundary)
                                               : std::span<const engine::particle_id_t>{};
      grow_lists(todo, x, y, h, hs, ids, st, ff, walls_ ? fv : nullptr, vv, fo, bv, buffer_ids, grow_grid_,
                 ctx.par());
      if (dist) {
        // The pairs of the owned rows with the halo rows whose search h grew and with the rows just added.
        halo_grown.insert(halo_grown.end(), halo_added.begin(), halo_added.end());
        std::sort(halo_grown.begin(), halo_grown.end());
        halo_grown.erase(std::unique(halo_grown.begin(), halo_grown.end()), halo_grown.end());
        add_halo_pairs(ctx, halo_grown, x, y, hs, ids, st, ff, n);
      }
      ctx.report("newton_list_patches", 1);
      continue;
    }
    // Many outgrew: search every list again with the current h (the builders write search_smoothing_length's
    // role through the skin: hs = h), then solve the outgrown particles again.
    std::copy(h.begin(), h.begin() + static_cast<std::ptrdiff_t>(n), hs.begin());
    const point_cloud cloud{x, y, std::span<const real>(h.data(), n)};
    ff_builder_.build(ctx.par(), cloud, cloud, search_criterion::symmetric, st.support, true, ff, "set 'fluid'",
                      st.search_skin, st.search_skin, nullptr, &pool);
    if (walls_) {
      const point_cloud wall{vv.x, vv.y, {}};
      fv_builder_.build(ctx.par(), cloud, wall, search_criterion::source_h, st.support, false, *fv,
                        "set 'virtual'", st.search_skin, 1, nullptr, &pool);
    }
    if (fo) {
      const point_cloud buf{bv.x, bv.y, {}};
      fo_builder_.build(ctx.par(), cloud, buf, search_criterion::source_h, st.support, false, *fo,
                        "set 'open_boundary'", st.search_skin, 1, nullptr, &pool);
    }
    ctx.report("newton_researches", 1);
  }
  engine::parallel_for(ctx.par(), n, [&](std::size_t i) { d[i] = rho[i] / rho_w; });
  if (iterate) {
    ctx.report("newton_iterations", static_cast<double>(total.iterations));
    ctx.report("newton_max_iterations", static_cast<double>(total.worst));
    if (total.fallbacks) ctx.report("newton_fallbacks", static_cast<double>(total.fallbacks));
  }
}

}  // namespace swsph::systems
