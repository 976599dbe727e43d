/// \file builtin_systems.cpp
/// Built-in systems by name, and the case pipeline.

#include "apps/swsph/builtin_systems.hpp"

#include "systems/cell_sort/cell_sort.hpp"
#include "systems/commands/apply_commands.hpp"
#include "systems/kernels/kernels.hpp"
#include "systems/neighbour_search/neighbour_search.hpp"

namespace swsph::apps {

void register_builtin_systems(engine::system_registry& r) {
  r.add({"cell_sort", "keeps the fluid store cell-sorted (re-sort every N steps or on displacement)", "builtin",
         [](const engine::parameters& p) {
           return std::make_unique<systems::cell_sort>(
               std::vector<std::string>{"fluid"}, static_cast<real>(p.number("support", 2.0)),
               systems::cell_sort_policy{static_cast<int>(p.number("every_steps", 20)),
                                         p.number("displacement_fraction", 0.5)});
         }});
  r.add({"neighbour_search", "cell-linked CSR neighbour lists fluid->fluid/virtual/open boundary/bed",
         "builtin", [](const engine::parameters& p) {
           return std::make_unique<systems::neighbour_search>(
               "fluid",
               systems::neighbour_search::standard_targets(p.number("virtual", 0) != 0,
                                                           p.number("open_boundary", 0) != 0,
                                                           p.number("bed", 0) != 0),
               static_cast<real>(p.number("support", 2.0)));
         }});
  r.add({"apply_commands", "applies deferred particle creation/deletion at a barrier", "builtin",
         [](const engine::parameters&) {
           return std::make_unique<systems::apply_commands>(std::vector<std::string>{"fluid"});
         }});
}

engine::pipeline make_case_pipeline(const systems::case_config& c, const engine::system_registry& r) {
  const double support = systems::kernel_support(systems::kernel_from_name(c.kernel));
  engine::pipeline p;
  engine::parameters sort;
  sort.set("support", support);
  sort.set("every_steps", static_cast<std::int64_t>(c.sort_every));
  sort.set("displacement_fraction", c.sort_displacement);
  p.add(r.find("cell_sort").make(sort));
  engine::parameters search;
  search.set("support", support);
  p.add(r.find("neighbour_search").make(search));
  p.build();
  return p;
}

}  // namespace swsph::apps
