// Proves that leapfrog (scheme.md §14) integrates a constant acceleration exactly (half first kick; fixed and
// variable steps) and advances the clock, and that cfl_timestep (§13) gives CFL·h/(|u| + √(gd)), takes the
// minimum over particles, lands on clock.next_stop, and stops with a simulation_error naming the particle id
// on a NaN depth (as leapfrog does on a NaN acceleration), under every backend.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "engine/error.hpp"
#include "engine/profiler.hpp"
#include "systems/boundaries/virtual_images.hpp"
#include "systems/boundaries/wall_grid.hpp"
#include "systems/integration/leapfrog.hpp"
#include "systems/timestep/cfl_timestep.hpp"
#include "solver_test_world.hpp"

using namespace swsph;
using namespace swsph::components;

namespace {

constexpr std::size_t n = 16;

struct motion {
  std::vector<real> x, y, u, v, ax, ay;
};

motion random_motion(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> w(-1, 1);
  motion m;
  for (std::size_t i = 0; i < n; ++i) {
    m.x.push_back(static_cast<real>(w(rng)));
    m.y.push_back(static_cast<real>(w(rng)));
    m.u.push_back(static_cast<real>(2 * w(rng)));
    m.v.push_back(static_cast<real>(2 * w(rng)));
    m.ax.push_back(static_cast<real>(5 * w(rng)));
    m.ay.push_back(static_cast<real>(5 * w(rng)));
  }
  return m;
}

/// A fluid store in the initial state of a run: x0, u0 = û^{-1/2}, constant a; clock at t = 0, Δt^{-1} = 0.
engine::particle_store& load(engine::world& w, const motion& m) {
  test::put_settings(w, {});
  auto& f = test::add_fluid(w, n);
  auto cp = [](const std::vector<real>& from, std::span<real> to) { std::copy(from.begin(), from.end(), to.begin()); };
  cp(m.x, f.get<position_x>());
  cp(m.y, f.get<position_y>());
  cp(m.u, f.get<velocity_x>());
  cp(m.v, f.get<velocity_y>());
  cp(m.u, f.get<half_velocity_x>());
  cp(m.v, f.get<half_velocity_y>());
  cp(m.ax, f.get<accel_x>());
  cp(m.ay, f.get<accel_y>());
  return f;
}

/// A one-node pipeline and its scheduler, kept alive across steps.
struct stepper {
  engine::pipeline p;
  std::unique_ptr<engine::scheduler> s;
  template <class S, class... A>
  stepper(engine::world& w, engine::backend_kind b, int threads, std::in_place_type_t<S>, A&&... args) {
    p.emplace<S>(std::forward<A>(args)...);
    p.build();
    for (auto& node : p.nodes()) node.sys->attach(w);
    s = engine::make_scheduler(b, threads);
    s->prepare(p);
  }
};

/// Returns the message of the simulation_error thrown by `f`, or "" if none.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const engine::simulation_error& e) {
    return e.what();
  }
  return "";
}

/// A permutation that makes rows differ from ids (so messages must name ids, not rows).
void scramble(engine::particle_store& f) {
  std::vector<std::uint32_t> order(f.size());
  std::iota(order.begin(), order.end(), 0u);
  std::reverse(order.begin(), order.end());
  std::rotate(order.begin(), order.begin() + 3, order.end());
  f.reorder(order);
}

}  // namespace

TEST_CASE("leapfrog integrates a constant acceleration exactly and advances the clock") {
  // Half first kick (Δt^{-1} = 0): û^{n+1/2} = u0 + a(t_n + ½Δt_n), so x_n = x0 + u0 t_n + ½ a t_n² and
  // u_n = u0 + a t_n exactly, for fixed and for variable steps. Tolerance 1e-12 relative to the scale
  // |x0| + |u0|t + |a|t² [float: 1e-5].
  const auto m = random_motion(61);
  const double tol = sizeof(real) == 8 ? 1e-12 : 1e-5;
  for (auto [backend, threads] : test::all_runs()) {
    CAPTURE(engine::backend_name(backend));
    CAPTURE(threads);
    for (bool variable : {false, true}) {
      CAPTURE(variable);
      engine::world w;
      auto& f = load(w, m);
      stepper st(w, backend, threads, std::in_place_type<systems::leapfrog>);
      const int steps = 100;
      double t = 0;
      for (int k = 0; k < steps; ++k) {
        const double dt = variable ? 0.004 + 0.003 * std::sin(0.7 * k) : 0.005;
        w.clock().dt = dt;
        st.s->run_step(w);
        t += dt;
        CHECK(w.clock().step == std::uint64_t(k + 1));
        CHECK(w.clock().dt_prev == dt);
        if (k == 0) {
          // First step: u^1 = u0 + Δt a (half kick then half synchronisation), û^{1/2} = u0 + ½Δt a.
          for (std::size_t i = 0; i < n; ++i) {
            CHECK(f.get<velocity_x>()[i] == doctest::Approx(m.u[i] + dt * m.ax[i]).epsilon(tol));
            CHECK(f.get<half_velocity_y>()[i] == doctest::Approx(m.v[i] + 0.5 * dt * m.ay[i]).epsilon(tol));
          }
        }
      }
      CHECK(w.clock().time == doctest::Approx(t).epsilon(1e-14));
      auto x = f.get<position_x>(), y = f.get<position_y>(), u = f.get<velocity_x>(), v = f.get<velocity_y>();
      double worst = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const double ex = m.x[i] + m.u[i] * t + 0.5 * m.ax[i] * t * t;
        const double ey = m.y[i] + m.v[i] * t + 0.5 * m.ay[i] * t * t;
        const double scale = 1 + std::abs(m.u[i]) * t + std::abs(m.ax[i]) * t * t;
        worst = std::max({worst, std::abs(x[i] - ex) / scale, std::abs(y[i] - ey) / scale});
        CHECK(std::abs(x[i] - ex) <= tol * scale);
        CHECK(std::abs(y[i] - ey) <= tol * scale);
        CHECK(u[i] == doctest::Approx(m.u[i] + m.ax[i] * t).epsilon(tol));
        CHECK(v[i] == doctest::Approx(m.v[i] + m.ay[i] * t).epsilon(tol));
      }
      MESSAGE((variable ? std::string("variable") : std::string("fixed"))
              << " steps: max position error / scale after 100 steps " << worst);
    }
  }
}

TEST_CASE("leapfrog stops on a non-finite acceleration, naming the particle id") {
  const auto m = random_motion(62);
  for (auto [backend, threads] : test::all_runs()) {
    CAPTURE(engine::backend_name(backend));
    CAPTURE(threads);
    engine::world w;
    auto& f = load(w, m);
    scramble(f);
    const std::size_t row = 5;
    const auto id = f.ids()[row];
    REQUIRE(id != row);
    f.get<accel_x>()[row] = std::numeric_limits<real>::quiet_NaN();
    stepper st(w, backend, threads, std::in_place_type<systems::leapfrog>);
    w.clock().dt = 0.01;
    const auto msg = error_of([&] { st.s->run_step(w); });
    CAPTURE(msg);
    CHECK(msg.find("id " + std::to_string(id)) != std::string::npos);
  }
}

TEST_CASE("cfl_timestep: CFL h/(|u| + c), minimum over particles, dt_max, bed length, landing on stops") {
  // Tolerances 1e-12 relative [float: 1e-6].
  const double tol = sizeof(real) == 8 ? 1e-12 : 1e-6;
  for (auto [backend, threads] : test::all_runs()) {
    CAPTURE(engine::backend_name(backend));
    CAPTURE(threads);
    engine::world w;
    systems::solver_settings st;
    st.cfl = real(0.4);
    auto& s = test::put_settings(w, st);
    auto& f = test::add_fluid(w, 1);
    f.get<velocity_x>()[0] = 3;
    f.get<velocity_y>()[0] = 4;
    f.get<depth>()[0] = 2;
    f.get<smoothing_length>()[0] = f.get<reference_smoothing_length>()[0] = real(0.12);
    stepper cfl(w, backend, threads, std::in_place_type<systems::cfl_timestep>, false);
    const double expected = 0.4 * 0.12 / (5 + std::sqrt(9.81 * 2));
    auto dt_at = [&](double time, double stop) {
      w.clock().time = time;
      w.clock().next_stop = stop;
      cfl.s->run_step(w);
      return w.clock().dt;
    };
    const double inf = std::numeric_limits<double>::infinity();
    CHECK(dt_at(0, inf) == doctest::Approx(expected).epsilon(tol));
    // Shortened to land exactly on the next stop.
    CHECK(dt_at(1, 1 + 0.5 * expected) == doctest::Approx(0.5 * expected).epsilon(1e-9));
    CHECK(w.clock().time + w.clock().dt == 1 + 0.5 * expected);
    // A stop just beyond one step (within 1 %) is reached by stretching, not by a sliver step.
    CHECK(dt_at(1, 1 + 1.005 * expected) == doctest::Approx(1.005 * expected).epsilon(1e-9));
    // A stop 1.5 steps away does not shorten this step.
    CHECK(dt_at(1, 1 + 1.5 * expected) == doctest::Approx(expected).epsilon(tol));
    // dt_max caps it.
    s.dt_max = real(1e-3);
    CHECK(dt_at(0, inf) == doctest::Approx(1e-3).epsilon(tol));
    s.dt_max = 10;
    // The bed length c_h √V_b,min replaces h when shorter.
    s.bed_dt_length = real(0.06);
    CHECK(dt_at(0, inf) == doctest::Approx(0.4 * 0.06 / (5 + std::sqrt(9.81 * 2))).epsilon(tol));
    s.bed_dt_length = 0;
    // Fixed step: dt_max, still landing on stops.
    s.fixed_step = true;
    s.dt_max = real(0.25);
    CHECK(dt_at(0, inf) == doctest::Approx(0.25).epsilon(tol));
    CHECK(dt_at(0, 0.1) == doctest::Approx(0.1).epsilon(1e-12));
  }
}

TEST_CASE("cfl_timestep takes the minimum over particles and names the particle with a NaN depth") {
  for (auto [backend, threads] : test::all_runs()) {
    CAPTURE(engine::backend_name(backend));
    CAPTURE(threads);
    engine::world w;
    test::put_settings(w, {});
    // 5000 particles (several reduction blocks) with random states; the binding one is checked against a
    // brute-force minimum.
    const std::size_t m = 5000;
    auto& f = test::add_fluid(w, m);
    std::mt19937 rng(63);
    std::uniform_real_distribution<double> p(0, 1);
    auto u = f.get<velocity_x>(), v = f.get<velocity_y>(), d = f.get<depth>(), h = f.get<smoothing_length>();
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < m; ++i) {
      u[i] = static_cast<real>(2 * p(rng) - 1);
      v[i] = static_cast<real>(2 * p(rng) - 1);
      d[i] = static_cast<real>(0.1 + 3 * p(rng));
      h[i] = static_cast<real>(0.05 + 0.1 * p(rng));
      best = std::min(best, double(h[i]) / (std::hypot(double(u[i]), double(v[i])) + std::sqrt(9.81 * d[i])));
    }
    scramble(f);
    stepper cfl(w, backend, threads, std::in_place_type<systems::cfl_timestep>, false);
    cfl.s->run_step(w);
    CHECK(w.clock().dt == doctest::Approx(0.4 * best).epsilon(sizeof(real) == 8 ? 1e-12 : 1e-6));
    // A NaN depth stops the run, naming the particle's id (not its row).
    const std::size_t row = 4321;
    const auto id = f.ids()[row];
    REQUIRE(id != row);
    f.get<depth>()[row] = std::numeric_limits<real>::quiet_NaN();  // re-fetched: reorder swaps the buffers
    const auto msg = error_of([&] { cfl.s->run_step(w); });
    CAPTURE(msg);
    CHECK(msg.find("id " + std::to_string(id)) != std::string::npos);
  }
}

TEST_CASE("cfl_timestep's wall term: the least over rows and mirror images, rows far from binding skipped exactly") {
  // Fluid in front of a straight wall (x = 0, virtual particles 0.01 m apart) with random states, some particles
  // nearly on the wall and fast: τ_wall = 0.5 r/(|u·e| + 10⁻¹⁰) over each row's images (scheme.md §13) binds in
  // some draws, the flow term in others. The system evaluates a row's images only where a lower bound of them
  // does not clear its block's least flow term; the step must be the brute-force least over every row and image,
  // and 0.4 times it exactly where it is set by the same term (tolerance: the flow term's rounding, vector
  // against scalar; 1e-12 relative [float: 1e-6]).
  const double tol = sizeof(real) == 8 ? 1e-12 : 1e-6;
  for (auto [backend, threads] : test::all_runs()) {
    CAPTURE(engine::backend_name(backend));
    CAPTURE(threads);
    int wall_bound = 0, flow_bound = 0;
    for (unsigned seed = 1; seed <= 12; ++seed) {
      CAPTURE(seed);
      engine::world w;
      auto& st = test::put_settings(w, {});
      const std::size_t nv = 201, m = 3000;
      auto& vs = test::add_virtual(w, nv);
      for (std::size_t k = 0; k < nv; ++k) {
        vs.get<position_x>()[k] = 0;
        vs.get<position_y>()[k] = static_cast<real>(-1 + 0.01 * static_cast<double>(k));
        vs.get<normal_x>()[k] = 1;
        vs.get<wall_spacing>()[k] = real(0.01);
        vs.get<smoothing_length>()[k] = real(0.012);
      }
      auto& f = test::add_fluid(w, m);
      std::mt19937 rng(seed);
      std::uniform_real_distribution<double> p(0, 1);
      // Every other draw keeps the particles 6 mm or more from the wall and slower: rows with images whose term
      // does not bind.
      const double near = seed % 2 ? 0.0002 : 0.006, speed = seed % 2 ? 3 : 1;
      for (std::size_t i = 0; i < m; ++i) {
        f.get<position_x>()[i] = static_cast<real>(near + 0.08 * p(rng) * p(rng));
        f.get<position_y>()[i] = static_cast<real>(1.8 * p(rng) - 0.9);
        f.get<velocity_x>()[i] = static_cast<real>(speed * (2 * p(rng) - 1));
        f.get<velocity_y>()[i] = static_cast<real>(speed * (2 * p(rng) - 1));
        f.get<depth>()[i] = static_cast<real>(0.05 + 0.5 * p(rng));
        f.get<smoothing_length>()[i] = f.get<reference_smoothing_length>()[i] =
            f.get<search_smoothing_length>()[i] = static_cast<real>(0.008 + 0.008 * p(rng));
      }
      // The time step comes before the search in a step: a search-only step first builds the list it reads.
      engine::pipeline search, pl;
      test::add_search(search, st, true, false);
      test::run_pipeline(w, search, backend, threads);
      test::add_search(pl, st, true, false);
      pl.emplace<systems::cfl_timestep>(true);
      test::run_pipeline(w, pl, backend, threads);
      // Brute force over the rows (the search may have reordered them) and every image of their virtual
      // neighbours, through the same image construction.
      const auto& fv = w.get<engine::neighbour_list>(neighbours::fluid_virtual);
      const auto x = f.get<position_x>(), y = f.get<position_y>(), u = f.get<velocity_x>(), v = f.get<velocity_y>();
      const auto d = f.get<depth>(), h = f.get<smoothing_length>(), h0 = f.get<reference_smoothing_length>();
      const systems::virtual_view vv{vs.get<position_x>(), vs.get<position_y>(), vs.get<normal_x>(),
                                     vs.get<normal_y>(), vs.get<wall_spacing>(), vs.get<wall_corner_start>(),
                                     vs.get<wall_corner_end>(), 2};
      double best = std::numeric_limits<double>::infinity();
      bool by_wall = false;
      for (std::size_t i = 0; i < f.size(); ++i) {
        const double flow = h[i] / (std::hypot(double(u[i]), double(v[i])) + std::sqrt(9.81 * d[i]));
        double t = flow;
        const systems::image_source src{x[i], y[i], u[i], v[i], h[i], h0[i], 0};
        systems::for_each_image(vv, fv, i, src, 0, [&](const systems::mirror_image& im) {
          const real r = im.r_seed;
          if (r >= st.support * h[i] || r <= real(1e-9)) return;
          t = std::min(t, double(real(0.5) * r / (std::abs(u[i] * im.ex_seed + v[i] * im.ey_seed) + real(1e-10))));
        });
        if (t < best) {
          best = t;
          by_wall = t < flow;
        }
      }
      (by_wall ? wall_bound : flow_bound) += 1;
      CHECK(w.clock().dt == doctest::Approx(0.4 * best).epsilon(tol));
    }
    // Both kinds of draw occurred, so both paths were checked.
    CHECK(wall_bound >= 3);
    CHECK(flow_bound >= 3);
  }
}

// Wall guard (systems/integration/leapfrog.hpp): a drift that would cross a wall ends δ = 0.2Δv on the fluid
// side of the first wall met, the normal velocity into the wall is removed and the tangential one kept; at a
// concave corner the particle stays where it was; steps that meet no wall are untouched.
TEST_CASE("leapfrog's wall guard stops a crossing drift on the fluid side and removes the normal velocity") {
  // Walls: x = 1 (Δv 0.05) from y = -5 to 5, and y = 1 (Δv 0.05) from x = -5 to 1: a concave corner at (1, 1).
  const std::vector<systems::wall_line> walls{{1.0, -5.0, 1.0, 5.0, 0.05}, {-5.0, 1.0, 1.0, 1.0, 0.05}};
  for (auto [backend, threads] : test::all_runs()) {
    CAPTURE(engine::backend_name(backend));
    CAPTURE(threads);
    engine::world w;
    test::put_settings(w, {});
    auto& f = test::add_fluid(w, 3);
    w.emplace<systems::wall_grid>(systems::wall_grid_resource, walls);
    // 0: heads through x = 1 at 45° (0.95, 0) → (1.15, 0.2); 1: into the corner, (0.98, 0.98) → (1.08, 1.08);
    // 2: parallel to the wall, no hit.
    const real px[] = {0.95, 0.98, 0.5}, py[] = {0.0, 0.98, 0.0}, pu[] = {2.0, 1.0, 0.0}, pv[] = {2.0, 1.0, 1.0};
    for (std::size_t i = 0; i < 3; ++i) {
      f.get<position_x>()[i] = px[i];
      f.get<position_y>()[i] = py[i];
      f.get<velocity_x>()[i] = f.get<half_velocity_x>()[i] = pu[i];
      f.get<velocity_y>()[i] = f.get<half_velocity_y>()[i] = pv[i];
    }
    engine::profiler prof;
    stepper st(w, backend, threads, std::in_place_type<systems::leapfrog>, true);
    st.s->add_observer(&prof);
    w.clock().dt = 0.1;
    st.s->run_step(w);
    auto x = f.get<position_x>(), y = f.get<position_y>();
    auto u = f.get<velocity_x>(), v = f.get<velocity_y>(), hu = f.get<half_velocity_x>(), hv = f.get<half_velocity_y>();
    // 0: meets x = 1 at y = 0.05 (t = 0.25), ends at (1 − 0.01, 0.05) with u = 0, v = 2.
    CHECK(x[0] == doctest::Approx(0.99));
    CHECK(y[0] == doctest::Approx(0.05));
    CHECK(u[0] == 0);
    CHECK(hu[0] == 0);
    CHECK(v[0] == doctest::Approx(2.0));
    CHECK(hv[0] == doctest::Approx(2.0));
    // 1: moving back from x = 1 by δ would still cross y = 1: it stays at its start, u = 0 (x = 1's normal).
    CHECK(x[1] == doctest::Approx(0.98));
    CHECK(y[1] == doctest::Approx(0.98));
    CHECK(u[1] == 0);
    // 2: untouched drift.
    CHECK(x[2] == doctest::Approx(0.5));
    CHECK(y[2] == doctest::Approx(0.1));
    CHECK(f.get<step_start_x>()[2] == doctest::Approx(0.5));
    CHECK(f.get<step_start_y>()[2] == doctest::Approx(0.0));
    REQUIRE(prof.counters().count("wall_reflections") == 1);
    CHECK(prof.counters().at("wall_reflections").total == 2);
    // Every end point is on the fluid side of both walls.
    for (std::size_t i = 0; i < 3; ++i) {
      CHECK(x[i] < 1.0);
      CHECK(y[i] < 1.0);
    }
  }
}

TEST_CASE("leapfrog's wall guard in 1-D: a particle driven through a wall point stops 0.2 dv inside") {
  for (auto [backend, threads] : test::all_runs()) {
    CAPTURE(engine::backend_name(backend));
    engine::world w;
    test::put_settings(w, {});
    auto& f = test::add_fluid(w, 1);
    w.emplace<systems::wall_grid>(systems::wall_grid_resource,
                                  std::vector<systems::wall_line>{{0.0, 0.0, 0.0, 0.0, 0.025}});
    f.get<position_x>()[0] = 0.01;
    f.get<velocity_x>()[0] = f.get<half_velocity_x>()[0] = -1.0;
    stepper st(w, backend, threads, std::in_place_type<systems::leapfrog>, true);
    w.clock().dt = 0.05;
    st.s->run_step(w);
    CHECK(f.get<position_x>()[0] == doctest::Approx(0.005));
    CHECK(f.get<velocity_x>()[0] == 0);
    CHECK(f.get<half_velocity_x>()[0] == 0);
  }
}
