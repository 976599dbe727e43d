/// \file particle_splitting.cpp
/// Hexagonal 7-daughter splitting and the family velocity rescale (scheme.md §17).

#include "systems/splitting/particle_splitting.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <sstream>

#include "components/particle.hpp"
#include "components/shallow_water.hpp"
#include "engine/binary_io.hpp"
#include "engine/halo_exchange.hpp"
#include "engine/step_context.hpp"
#include "engine/world.hpp"
#include "systems/boundaries/wall_grid.hpp"
#include "systems/solver/solver_settings.hpp"

namespace swsph::systems {

using namespace components;

namespace {
/// Rows per block of the parallel candidate test.
constexpr std::size_t candidate_block = 4096;
}  // namespace

void particle_splitting::declare(engine::access& a) const {
  a.structural("fluid").read_resource(settings_resource).write_resource(split_families_resource);
  if (walls_) a.read_resource(wall_grid_resource);
  if (distributed_) a.read_resource(engine::distributed_resource);
}

void particle_splitting::attach(engine::world& w) {
  if (!w.has(split_families_resource)) w.emplace<std::vector<split_family>>(split_families_resource);
}

void particle_splitting::run(engine::step_context& ctx) {
  const auto& st = ctx.read_resource<solver_settings>(settings_resource);
  auto& families = ctx.write_resource<std::vector<split_family>>(split_families_resource);
  auto& f = ctx.structural("fluid");
  const real rho_w = st.water_density;
  const bool one_d = st.dim == 1;
  const int nv = one_d ? 2 : 6;  // vertex daughters
  if (one_d && !(fraction_1d_ > 0)) fraction_1d_ = split_vertex_fraction_1d(st.kernel, settings_.eta, settings_.alpha);
  const double fraction = one_d ? fraction_1d_ : split_vertex_fraction;
  // Which particles are candidates, and then which candidates a wall blocks, are tested by all threads: the
  // rows in fixed blocks, each block listing its own candidates, then joined in block order (row order,
  // whatever the threads); then a flag per candidate.
  candidates_.clear();
  {
    auto x = f.get<position_x>(), y = f.get<position_y>(), m = f.get<mass>(), d = f.get<depth>();
    auto lattice = f.get<area>();
    const std::size_t n = f.size(), blocks = (n + candidate_block - 1) / candidate_block;
    if (block_candidates_.size() < blocks) block_candidates_.resize(blocks);
    ctx.par().for_range(blocks, 1, [&](std::size_t b0, std::size_t b1) {
      for (std::size_t b = b0; b < b1; ++b) {
        auto& found = block_candidates_[b];
        found.clear();
        const std::size_t last = std::min(n, (b + 1) * candidate_block);
        for (auto i = static_cast<std::uint32_t>(b * candidate_block); i < last; ++i) {
          if (!(d[i] > settings_.min_depth)) continue;
          const double a = m[i] / (rho_w * d[i]);
          for (const auto& z : settings_.zones)
            if (z.contains(x[i], y[i])) {
              if (a > z.area_ratio * settings_.reference_area(lattice[i])) found.push_back(i);
              break;
            }
        }
      }
    });
    for (std::size_t b = 0; b < blocks; ++b)
      candidates_.insert(candidates_.end(), block_candidates_[b].begin(), block_candidates_[b].end());
  }
  // Parents in id order, so the daughters' ids (issued in that order) do not depend on the store's order.
  {
    const auto ids = f.ids();
    std::sort(candidates_.begin(), candidates_.end(), [&](std::uint32_t a, std::uint32_t b) { return ids[a] < ids[b]; });
  }
  const wall_grid* walls = walls_ ? &ctx.read_resource<wall_grid>(wall_grid_resource) : nullptr;
  std::size_t skipped = 0;
  parents_.clear();
  if (walls) {
    // A daughter must not be placed on the other side of a wall (a thin dam wall is thinner than the
    // hexagon near its corners): such a particle is left unsplit.
    auto x = f.get<position_x>(), y = f.get<position_y>(), h = f.get<smoothing_length>();
    auto u = f.get<velocity_x>(), v = f.get<velocity_y>();
    blocked_.resize(candidates_.size());
    ctx.par().for_range(candidates_.size(), 4, [&](std::size_t c0, std::size_t c1) {
      for (std::size_t c = c0; c < c1; ++c) {
        const auto i = candidates_[c];
        const real xP0 = x[i], yP0 = y[i];
        const double reach0 = settings_.eta * h[i];
        const real u0 = u[i], v0 = v[i];
        const double th0 = (std::abs(u0) > 1e-3 || std::abs(v0) > 1e-3) ? std::atan2(v0, u0) : 0.0;
        bool blocked = false;
        for (int k = 0; k < nv && !blocked; ++k) {
          const double th = one_d ? k * std::numbers::pi : th0 + k * std::numbers::pi / 3;  // 1-D: x ± ε h_P
          // Test a little beyond the daughter (its own support must not straddle the wall either), and keep
          // every daughter at least half the daughters' spacing from any wall.
          const double cs = std::cos(th), sn = one_d ? 0.0 : std::sin(th);
          blocked = walls->crosses(xP0, yP0, xP0 + 1.5 * reach0 * cs, yP0 + 1.5 * reach0 * sn) ||
                    walls->near(xP0 + reach0 * cs, yP0 + reach0 * sn, 0.5 * reach0);
        }
        blocked_[c] = blocked;
      }
    });
    for (std::size_t c = 0; c < candidates_.size(); ++c) {
      if (blocked_[c])
        ++skipped;
      else
        parents_.push_back(candidates_[c]);
    }
  } else {
    parents_ = candidates_;
  }
  // Every split of this step over all ranks, in parent-id order: the j-th takes the ids base + nv j .. base + nv j +
  // nv − 1 (nv vertex daughters: 6, or 2 in 1-D), base the next id before the step (the same on every rank), so the
  // ids are those one rank issues.
  struct parent {
    engine::particle_id_t id;
    double mass, u, v, hu, hv;
  };
  std::vector<parent> all;
  engine::particle_id_t base = f.next_id();
  for (const auto i : parents_)
    all.push_back({f.ids()[i], f.get<mass>()[i], f.get<velocity_x>()[i], f.get<velocity_y>()[i],
                   f.get<half_velocity_x>()[i], f.get<half_velocity_y>()[i]});
  if (distributed_) {
    auto& comm = *ctx.read_resource<engine::distributed_run>(engine::distributed_resource).comm;
    std::ostringstream os;
    engine::put_binary<std::uint64_t>(os, f.next_id());
    for (const auto& p : all) engine::put_binary(os, p);
    all.clear();
    for (const auto& bytes : comm.all_gather_bytes(os.str())) {
      std::istringstream is(bytes);
      base = std::max<engine::particle_id_t>(base, engine::take_binary<std::uint64_t>(is));
      for (std::size_t k = sizeof(std::uint64_t); k < bytes.size(); k += sizeof(parent))
        all.push_back(engine::take_binary<parent>(is));
    }
    std::sort(all.begin(), all.end(), [](const parent& a, const parent& b) { return a.id < b.id; });
  }
  for (std::size_t j = 0; j < all.size(); ++j) {
    split_family fam;
    fam.centre = all[j].id;
    fam.mass = all[j].mass;
    fam.u = all[j].u;
    fam.v = all[j].v;
    fam.hu = all[j].hu;
    fam.hv = all[j].hv;
    for (int k = 0; k < nv; ++k) fam.daughters.push_back(base + nv * j + static_cast<engine::particle_id_t>(k));
    families.push_back(std::move(fam));
  }
  std::size_t j = 0;  // the global index of this rank's next parent
  for (const auto i : parents_) {
    const auto id = f.ids()[i];
    while (all[j].id != id) ++j;
    f.reserve_ids_below(base + nv * j);
    if (f.next_id() != base + nv * j) throw std::logic_error("particle_splitting: an id beyond the step's base was issued");
    const real mP = f.get<mass>()[i];
    const real hP = f.get<smoothing_length>()[i];
    const real h0P = f.get<reference_smoothing_length>()[i];
    const real uP = f.get<velocity_x>()[i], vP = f.get<velocity_y>()[i];
    const double theta0 = (std::abs(uP) > 1e-3 || std::abs(vP) > 1e-3) ? std::atan2(vP, uP) : 0.0;
    const real mv = static_cast<real>(fraction) * mP;
    const real xP = f.get<position_x>()[i], yP = f.get<position_y>()[i];
    const real reach = static_cast<real>(settings_.eta) * hP;
    const real as = static_cast<real>(settings_.alpha);
    for (int k = 0; k < nv; ++k) {
      const auto row = f.clone_row(i);  // every column inherited (plug-ins too)
      if (one_d) {  // x_P − ε h_P, x_P + ε h_P on the line (y stays 0)
        f.get<position_x>()[row] = k == 0 ? xP - reach : xP + reach;
      } else {
        const double th = theta0 + k * std::numbers::pi / 3;
        f.get<position_x>()[row] = xP + reach * static_cast<real>(std::cos(th));
        f.get<position_y>()[row] = yP + reach * static_cast<real>(std::sin(th));
      }
      f.get<mass>()[row] = mv;
      f.get<reference_mass>()[row] = mP;
      f.get<smoothing_length>()[row] = as * hP;
      f.get<reference_smoothing_length>()[row] = as * h0P;
    }
    f.get<mass>()[i] = mP - static_cast<real>(nv) * mv;
    f.get<smoothing_length>()[i] = as * hP;
    f.get<reference_smoothing_length>()[i] = as * h0P;
  }
  f.reserve_ids_below(base + nv * all.size());
  total_ += all.size();
  ctx.report("splits", static_cast<double>(parents_.size()));
  if (skipped) ctx.report("splits_skipped_near_wall", static_cast<double>(skipped));
}

double split_vertex_fraction_1d(kernel_kind kernel, double eta, double alpha) {
  return with_kernel(kernel, [&](auto k) {
    const double kappa = decltype(k)::support;
    // f0 = W(x, 1) − W(x, α), g = W(x − ε, α) + W(x + ε, α) − 2 W(x, α): the error is f0 − m_v g, least squares
    // m_v = ∫ f0 g / ∫ g². Composite Simpson over [−L, L] (every kernel is 0 beyond κ·max(1, α) + ε).
    const double L = kappa * std::max(1.0, alpha) + eta;
    const int n = 20000;  // even
    const double dx = 2 * L / n;
    auto w = [&](double x, double h) { return static_cast<double>(k.w(static_cast<real>(std::abs(x)), static_cast<real>(h), 1)); };
    double fg = 0, gg = 0;
    for (int s = 0; s <= n; ++s) {
      const double x = -L + s * dx, c = (s == 0 || s == n) ? 1.0 : (s % 2 ? 4.0 : 2.0);
      const double f0 = w(x, 1) - w(x, alpha), g = w(x - eta, alpha) + w(x + eta, alpha) - 2 * w(x, alpha);
      fg += c * f0 * g;
      gg += c * g * g;
    }
    return fg / gg;
  });
}

void particle_splitting::save_state(std::ostream& os) const {
  engine::put_binary(os, settings_.area_max0);
  engine::put_binary(os, total_);
  engine::put_binary<std::uint64_t>(os, settings_.block_area_max.size());
  for (const auto& [a, amax] : settings_.block_area_max) {
    engine::put_binary(os, a);
    engine::put_binary(os, amax);
  }
}

void particle_splitting::load_state(std::istream& is) {
  settings_.area_max0 = engine::take_binary<double>(is);
  total_ = engine::take_binary<std::uint64_t>(is);
  const auto n = engine::take_binary<std::uint64_t>(is);
  settings_.block_area_max.clear();
  for (std::uint64_t k = 0; k < n && is; ++k) {
    const auto a = engine::take_binary<double>(is);
    settings_.block_area_max.emplace_back(a, engine::take_binary<double>(is));
  }
}

void split_velocity::declare(engine::access& a) const {
  a.read<depth>("fluid").read<mass>("fluid").read<engine::particle_id>("fluid");
  a.write<velocity_x>("fluid").write<velocity_y>("fluid").write<half_velocity_x>("fluid");
  a.write<half_velocity_y>("fluid").write_resource(split_families_resource);
}

void split_velocity::attach(engine::world& w) {
  if (!w.has(split_families_resource)) w.emplace<std::vector<split_family>>(split_families_resource);
}

void split_velocity::run(engine::step_context& ctx) {
  auto& families = ctx.write_resource<std::vector<split_family>>(split_families_resource);
  if (families.empty()) return;
  auto d = ctx.read<depth>("fluid");
  auto m = ctx.read<mass>("fluid");
  auto u = ctx.write<velocity_x>("fluid"), v = ctx.write<velocity_y>("fluid");
  auto hu = ctx.write<half_velocity_x>("fluid"), hv = ctx.write<half_velocity_y>("fluid");
  // Rows by id: the store was re-sorted since the split (and over MPI its members may have moved to other
  // ranks). A family is rescaled where all its members are held, owned or halo rows alike, from the same
  // values (the halo rows hold their owners' depths after halo_refresh_depth), so every copy takes the bits its
  // owner computes; the gradients then read rescaled velocities everywhere. A family with an owned member and
  // a member not held here cannot be rescaled: an error (the halo radius is far larger than a hexagon).
  const std::size_t owned = ctx.owned("fluid");
  std::vector<std::size_t> rows;
  for (const auto& fam : families) {
    rows.clear();
    bool mine = false, missing = false;
    auto add = [&](engine::particle_id_t id) {
      if (!ctx.has_row("fluid", id)) {
        missing = true;
        return;
      }
      rows.push_back(ctx.row_of("fluid", id));
      mine = mine || rows.back() < owned;
    };
    add(fam.centre);
    for (auto id : fam.daughters) add(id);
    if (missing) {
      if (mine)
        throw engine::lookup_error("split_velocity: the family of particle " + std::to_string(fam.centre) +
                                   " is not all held here (a daughter is neither owned nor a halo row)");
      continue;
    }
    const double dc = d[rows[0]];
    auto ratio = [&](std::size_t r) { return std::clamp(dc / d[r], 1 / ratio_max_, ratio_max_); };
    double weighted = 0;
    for (auto r : rows) weighted += static_cast<double>(m[r]) * ratio(r);
    const double cv = fam.mass / weighted;
    for (auto r : rows) {
      const double s = cv * ratio(r);
      u[r] = static_cast<real>(s * fam.u);
      v[r] = static_cast<real>(s * fam.v);
      hu[r] = static_cast<real>(s * fam.hu);
      hv[r] = static_cast<real>(s * fam.hv);
    }
  }
  families.clear();
}

}  // namespace swsph::systems
