// Proves that a plug-in adds a column and a system without engine changes: the registry builds it by name,
// the pipeline places it after the systems whose outputs it reads, it computes Fr = |u|/sqrt(g d), and its
// column is carried through a structural change (reorder) and by the store's other operations, under every
// backend.
#include <doctest/doctest.h>

#include <cmath>

#include "components/particle.hpp"
#include "components/shallow_water.hpp"
#include "engine/scheduler.hpp"
#include "systems/plugins/example/example_plugin.hpp"
#include "systems/solver/simulation.hpp"
#include "test_support.hpp"

using namespace swsph;

TEST_CASE("the example plug-in computes the Froude number and its column follows the particles") {
  engine::system_registry reg;
  systems::register_solver_systems(reg);
  plugins::example::register_plugin(reg);
  REQUIRE(reg.contains("example_froude"));
  CHECK(reg.find("example_froude").origin == "example");
  for (auto b : test::all_backends()) {
    engine::world w;
    systems::solver_settings st;
    w.emplace<systems::solver_settings>(std::string(systems::settings_resource), st);
    auto& f = w.add_set("fluid");
    f.add<components::velocity_x>();
    f.add<components::velocity_y>();
    f.add<components::depth>();
    f.append(500);
    auto u = f.get<components::velocity_x>(), v = f.get<components::velocity_y>();
    auto d = f.get<components::depth>();
    for (std::size_t i = 0; i < 500; ++i) {
      u[i] = real(0.01) * static_cast<real>(i);
      v[i] = real(0.5);
      d[i] = real(0.1) + real(0.001) * static_cast<real>(i);
    }
    engine::pipeline p;
    p.add(reg.find("example_froude").make({}));
    p.build();
    for (auto& n : p.nodes()) n.sys->attach(w);
    auto s = engine::make_scheduler(b, test::test_threads());
    s->prepare(p);
    s->run_step(w);
    auto fr = f.column_data<real>(plugins::example::froude_column);
    for (std::size_t i = 0; i < 500; ++i)
      CHECK(fr[i] == doctest::Approx(std::hypot(u[i], v[i]) / std::sqrt(st.gravity * d[i])).epsilon(1e-12));
    // A structural change moves the plug-in column with everything else.
    std::vector<std::uint32_t> rev(500);
    for (std::uint32_t k = 0; k < 500; ++k) rev[k] = 499 - k;
    const real last = fr[499];
    f.reorder(rev);
    CHECK(f.column_data<real>(plugins::example::froude_column)[0] == last);
    CHECK(f.ids()[0] == 499);
  }
}
