// Proves that one pipeline (cell sort, neighbour search, a gather kernel sum, a deterministic reduction, an
// integration, and deferred particle creation/deletion) gives bit-identical particles under the serial,
// OpenMP and TBB schedulers, at the thread count ctest sets (1 and 2).
#include <doctest/doctest.h>

#include <cmath>
#include <map>
#include <random>

#include "components/neighbours.hpp"
#include "components/particle.hpp"
#include "engine/scheduler.hpp"
#include "engine/step_context.hpp"
#include "systems/cell_sort/cell_sort.hpp"
#include "systems/commands/apply_commands.hpp"
#include "systems/neighbour_search/neighbour_search.hpp"
#include "test_support.hpp"

using namespace swsph;
using namespace swsph::components;

namespace {

struct sum_col {
  using type = real;
  static constexpr std::string_view label = "kernel_sum";
};

// Gather sum over the fluid-fluid list with a smooth weight (a stand-in for a density pass).
struct kernel_sum final : engine::system {
  std::string name() const override { return "kernel_sum"; }
  engine::phase phase() const override { return engine::phase::depth; }
  void declare(engine::access& a) const override {
    a.read<position_x>("fluid").read<position_y>("fluid").read<smoothing_length>("fluid");
    a.read_resource(neighbours::fluid_fluid).write<sum_col>("fluid");
  }
  void run(engine::step_context& ctx) override {
    auto x = ctx.read<position_x>("fluid");
    auto y = ctx.read<position_y>("fluid");
    auto h = ctx.read<smoothing_length>("fluid");
    auto& nl = ctx.read_resource<engine::neighbour_list>(neighbours::fluid_fluid);
    auto s = ctx.write<sum_col>("fluid");
    engine::parallel_for(ctx.par(), s.size(), [&](std::size_t i) {
      real acc = 1;
      engine::for_each_neighbour(nl, i, [&](std::uint32_t j) {
        const real dx = x[i] - x[j], dy = y[i] - y[j];
        const real q2 = (dx * dx + dy * dy) / (4 * h[i] * h[i]);
        acc += q2 < 1 ? (1 - q2) * (1 - q2) : 0;
      });
      s[i] = acc;
    });
  }
};

// Moves particles along a field scaled by a global deterministic reduction, and spawns/deletes.
struct move final : engine::system {
  std::string name() const override { return "move"; }
  engine::phase phase() const override { return engine::phase::integrate; }
  void declare(engine::access& a) const override {
    a.read<sum_col>("fluid").write<position_x>("fluid").write<position_y>("fluid").read<engine::particle_id>(
        "fluid");
  }
  void run(engine::step_context& ctx) override {
    auto s = ctx.read<sum_col>("fluid");
    auto x = ctx.write<position_x>("fluid");
    auto y = ctx.write<position_y>("fluid");
    auto id = ctx.read<engine::particle_id>("fluid");
    const real total = engine::parallel_reduce(
        ctx.par(), s.size(), real(0), [&](std::size_t i) { return s[i]; }, [](real a, real b) { return a + b; });
    const real scale = total > 0 ? real(0.01) * static_cast<real>(s.size()) / total : real(0);
    engine::parallel_for(ctx.par(), x.size(), [&](std::size_t i) {
      x[i] += scale * std::sin(real(3) * y[i]) * s[i];
      y[i] += scale * std::cos(real(2) * x[i]);
    });
    // Deferred structure: delete every id divisible by 97 once, clone id 5.
    for (std::size_t i = 0; i < id.size(); ++i)
      if (id[i] % 97 == 0 && id[i] > 0) ctx.commands().destroy("fluid", id[i]);
    const engine::particle_id_t five = 5;
    ctx.commands().spawn(
        "fluid", [](engine::particle_store& st, std::size_t row) { st.get<position_y>()[row] += real(0.001); },
        &five);
  }
};

struct state {
  std::map<engine::particle_id_t, std::tuple<real, real, real>> by_id;
};

state run_pipeline(engine::backend_kind b, int threads, int steps) {
  engine::world w;
  auto& f = w.add_set("fluid");
  f.add<position_x>();
  f.add<position_y>();
  f.add<smoothing_length>();
  f.add<sum_col>();
  const std::size_t n = 3000;
  f.append(n);
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0, 1);
  auto x = f.get<position_x>(), y = f.get<position_y>(), h = f.get<smoothing_length>();
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = static_cast<real>(u(rng));
    y[i] = static_cast<real>(u(rng) * 0.5);
    h[i] = static_cast<real>(0.01 + 0.02 * u(rng));
  }
  engine::pipeline p;
  p.emplace<systems::cell_sort>(std::vector<std::string>{"fluid"}, real(2), systems::cell_sort_policy{3, 0.25});
  p.emplace<systems::neighbour_search>("fluid", systems::neighbour_search::standard_targets(false, false, false),
                                       real(2));
  p.emplace<kernel_sum>();
  p.emplace<move>();
  p.emplace<systems::apply_commands>(std::vector<std::string>{"fluid"});
  p.build();
  for (auto& nd : p.nodes()) nd.sys->attach(w);
  auto s = engine::make_scheduler(b, threads);
  s->prepare(p);
  for (int k = 0; k < steps; ++k) s->run_step(w);
  state out;
  auto id = f.ids();
  auto xs = f.get<position_x>(), ys = f.get<position_y>(), ss = f.get<sum_col>();
  for (std::size_t i = 0; i < f.size(); ++i) out.by_id[id[i]] = {xs[i], ys[i], ss[i]};
  return out;
}

}  // namespace

TEST_CASE("serial, OpenMP and TBB give bit-identical particles") {
  const int threads = test::test_threads();
  const auto ref = run_pipeline(engine::backend_kind::serial, 1, 8);
  CHECK(ref.by_id.size() == 3000 - 30 + 8);  // 30 ids in 97..2910 deleted, 8 clones of id 5
  for (auto b : test::all_backends()) {
    CAPTURE(engine::backend_name(b));
    CAPTURE(threads);
    const auto got = run_pipeline(b, threads, 8);
    REQUIRE(got.by_id.size() == ref.by_id.size());
    std::size_t diff = 0;
    for (const auto& [id, v] : ref.by_id) {
      auto it = got.by_id.find(id);
      REQUIRE(it != got.by_id.end());
      if (it->second != v) ++diff;
    }
    CHECK(diff == 0);
  }
}

TEST_CASE("thread count below one is rejected") {
  CHECK_THROWS_AS(engine::make_scheduler(engine::backend_kind::openmp, 0), engine::input_error);
  CHECK_THROWS_WITH_AS(engine::backend_from_name("cuda"), doctest::Contains("serial, openmp or tbb"),
                       engine::input_error);
}
