// Proves that particle merging (scheme.md §18) conserves mass and momentum to round-off, merges only mutual
// nearest candidates inside the zone (each particle at most once, the smaller id surviving), gives the
// merged particle the h that preserves the kernel sum at its position, mass-weights a plug-in column with
// that merge rule, never merges across a wall, and gives identical particles under every backend and
// thread count.
#include <doctest/doctest.h>

#include <cmath>
#include <map>

#include "components/particle.hpp"
#include "components/shallow_water.hpp"
#include "solver_test_world.hpp"
#include "systems/boundaries/wall_grid.hpp"
#include "systems/kernels/kernels.hpp"
#include "systems/merging/particle_merging.hpp"

using namespace swsph;
using namespace swsph::components;

namespace {
struct outcome {
  std::map<engine::particle_id_t, std::tuple<real, real, real, real, real>> by_id;  // x y m u h
  double mass = 0, px = 0, py = 0, pollutant = 0;
  std::uint64_t merges = 0;
  std::size_t size = 0;
};

// A 10 x 10 lattice; pairs of close particles (offset 0.3 dx) in the left half; a wall at x = 0.5 crossing
// one pair; zone covers everything.
outcome run(engine::backend_kind b, int threads, bool wall) {
  engine::world w;
  systems::solver_settings st;
  st.dim = 2;
  test::put_settings(w, st);
  const real dx = real(0.1);
  std::vector<real> x, y;
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 10; ++i) {
      x.push_back(dx * (real(i) + real(0.5)));
      y.push_back(dx * (real(j) + real(0.5)));
    }
  // Close pairs: particle (i, j) moved towards (i + 1, j) for even i < 5 in odd rows.
  for (int j = 1; j < 10; j += 2)
    for (int i = 0; i < 4; i += 2) x[static_cast<std::size_t>(j * 10 + i)] += real(0.35) * dx;
  // One pair straddling x = 0.5 (i = 4 moved right, i = 5 stays).
  x[5 * 10 + 4] += real(0.35) * dx;
  auto& f = test::add_fluid(w, x.size());
  auto conc = f.add_column<real>("pollutant_concentration", engine::merge_rule::mass_weighted);
  test::still_water(f, x, y, dx, dx * dx, real(0.2), st);
  auto m = f.get<mass>(), u = f.get<velocity_x>(), v = f.get<velocity_y>();
  for (std::size_t i = 0; i < f.size(); ++i) {
    m[i] *= real(1) + real(0.01) * static_cast<real>(i % 7);  // unequal masses
    u[i] = real(0.3) + real(0.1) * x[i];
    v[i] = real(-0.1) * y[i];
    conc[i] = static_cast<real>(i % 5);
  }
  if (wall) w.emplace<systems::wall_grid>(systems::wall_grid_resource, std::vector<systems::wall_line>{{0.5, 0.0, 0.5, 1.0, 0.05}});
  outcome before;
  for (std::size_t i = 0; i < f.size(); ++i) {
    before.mass += m[i];
    before.px += m[i] * u[i];
    before.py += m[i] * v[i];
    before.pollutant += m[i] * conc[i];
  }
  systems::merging_settings ms;
  ms.area_max0 = 2 * dx * dx;  // every particle (area 0.01) is a candidate at ratio 0.9
  ms.zones.push_back({0.0, 1.0, 0.0, 1.0, 0.9});
  engine::pipeline p;
  auto& merge = p.emplace<systems::particle_merging>(ms, wall, false);
  test::run_pipeline(w, p, b, threads);
  outcome out;
  out.merges = merge.total_merges();
  auto& g = w.set("fluid");
  out.size = g.size();
  auto id = g.ids();
  auto gx = g.get<position_x>(), gy = g.get<position_y>(), gm = g.get<mass>(), gh = g.get<smoothing_length>();
  auto gu = g.get<velocity_x>(), gv = g.get<velocity_y>();
  auto gc = g.column_data<real>("pollutant_concentration");
  for (std::size_t i = 0; i < g.size(); ++i) {
    out.by_id[id[i]] = {gx[i], gy[i], gm[i], gu[i], gh[i]};
    out.mass += gm[i];
    out.px += gm[i] * gu[i];
    out.py += gm[i] * gv[i];
    out.pollutant += gm[i] * gc[i];
    CHECK(g.index_of(id[i]) == i);
  }
  CHECK(std::abs(out.mass - before.mass) <= 1e-13 * before.mass);
  CHECK(std::abs(out.px - before.px) <= 1e-12 * std::abs(before.px));
  CHECK(std::abs(out.py - before.py) <= 1e-12 * std::abs(before.py));
  CHECK(std::abs(out.pollutant - before.pollutant) <= 1e-12 * before.pollutant);
  CHECK(g.size() + out.merges == x.size());
  return out;
}
}  // namespace

TEST_CASE("merging conserves mass, momentum and a mass-weighted plug-in column; pairs are mutual nearest") {
  const auto o = run(engine::backend_kind::serial, 1, false);
  // The 11 close pairs (10 in the left half + the straddling one) are each other's nearest neighbours; the
  // lattice particles left around them are equidistant, so a few further mutual pairs can form only where
  // the tie-break by id makes two of them mutual.
  CHECK(o.merges >= 11);
  // Each merged particle: the survivor keeps the smaller id, so ids 10*j + i (i even < 5, j odd) survive.
  for (int j = 1; j < 10; j += 2)
    for (int i = 0; i < 4; i += 2) {
      const auto sid = static_cast<engine::particle_id_t>(j * 10 + i);
      REQUIRE(o.by_id.count(sid));
      CHECK(!o.by_id.count(sid + 1));
      // Mass-weighted position, mass sum, and h from the kernel sum m_M W(0, h_M) = m_a W(r_a, h) + m_b W(r_b, h)
      // (h = 1.2 dx before the merge), recomputed here from the set-up.
      const auto [xm, ym, mm, um, hm] = o.by_id.at(sid);
      const double h = 1.2 * 0.1, ma = 2.0 * (1 + 0.01 * static_cast<double>(sid % 7)),
                   mb = 2.0 * (1 + 0.01 * static_cast<double>((sid + 1) % 7));
      const double xa = 0.1 * (i + 0.5 + 0.35), xb = 0.1 * (i + 1.5), xM = (ma * xa + mb * xb) / (ma + mb);
      CHECK(mm == doctest::Approx(ma + mb).epsilon(1e-12));
      CHECK(xm == doctest::Approx(xM).epsilon(1e-12));
      CHECK(ym == doctest::Approx(0.1 * (j + 0.5)).epsilon(1e-12));
      const systems::cubic_spline k;
      const double S = ma * k.w(static_cast<real>(xM - xa), static_cast<real>(h), 2) +
                       mb * k.w(static_cast<real>(xb - xM), static_cast<real>(h), 2);
      CHECK(hm == doctest::Approx(std::sqrt((ma + mb) * k.w(0, 1, 2) / S)).epsilon(1e-6));
      CHECK(um == doctest::Approx((ma * (0.3 + 0.1 * xa) + mb * (0.3 + 0.1 * xb)) / (ma + mb)).epsilon(1e-12));
    }
}

TEST_CASE("merging never pairs across a wall") {
  const auto open = run(engine::backend_kind::serial, 1, false);
  const auto walled = run(engine::backend_kind::serial, 1, true);
  CHECK(open.by_id.count(5 * 10 + 5) == 0);  // without the wall the straddling pair merges
  CHECK(walled.by_id.count(5 * 10 + 5) == 1);
  CHECK(walled.by_id.count(5 * 10 + 4) == 1);
}

TEST_CASE("merging gives identical particles under every backend and thread count") {
  const auto ref = run(engine::backend_kind::serial, 1, true);
  for (auto [b, t] : test::all_runs()) {
    CAPTURE(engine::backend_name(b));
    CAPTURE(t);
    const auto o = run(b, t, true);
    CHECK(o.merges == ref.merges);
    CHECK(o.by_id == ref.by_id);
  }
}
