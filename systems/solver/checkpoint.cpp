/// \file checkpoint.cpp
/// The simulation's checkpoints (engine/checkpoint_io.hpp holds the container): sections `case` (file name,
/// text, overrides), `clock` (clock, solver settings, the caller's value), `record` (lost fluid, initial count
/// and mass, counter totals), `pipeline` (the step systems' names),
/// `system/NAME` (each step system's own state), `sets` (set names), each set's sections
/// (particle_store::save), `lists` (names) and `list/NAME` (the neighbour lists the next step's forces read,
/// built at the end of the last step), then `end`. Every restored list is checked against its sets: offsets
/// start at 0, never decrease, cover every source particle and end at the index count; every index is a row of
/// the target set. (Rebuilding the lists instead would need the h of the search that built them, which the
/// skin-less search does not keep; the restart must stay bit-identical.)

#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "components/neighbours.hpp"
#include "components/open_boundary.hpp"
#include "components/particle.hpp"
#include "engine/checkpoint_io.hpp"
#include "engine/error.hpp"
#include "engine/neighbour_list.hpp"
#include "systems/solver/simulation.hpp"

namespace swsph::systems {

namespace {
/// Reads the `case` section: the case as the run that wrote the checkpoint read it.
case_config read_case(engine::checkpoint_reader& r) {
  auto s = r.next("case");
  const auto case_path = s.take_string(4096);
  const auto text = s.take_string();
  const auto n = s.take_count(sizeof(std::uint64_t));
  std::vector<std::string> overrides;
  for (std::uint64_t k = 0; k < n; ++k) overrides.push_back(s.take_string(1 << 20));
  s.expect_end();
  try {
    return load_case_text(text, case_path, overrides);
  } catch (const engine::input_error& e) {
    throw engine::input_error("checkpoint '" + r.path() + "': the case stored in it does not read with this build: " +
                              e.what());
  }
}
/// The neighbour lists a checkpoint carries, with their source and target sets.
struct stored_list {
  std::string_view name, source, target;
};
constexpr stored_list stored_lists[] = {
    {components::neighbours::fluid_fluid, components::sets::fluid, components::sets::fluid},
    {components::neighbours::fluid_virtual, components::sets::fluid, components::sets::virtual_boundary},
    {components::neighbours::fluid_bed, components::sets::fluid, components::sets::bed},
    {components::neighbours::fluid_open_boundary, components::sets::fluid, components::sets::open_boundary},
};

/// Throws unless `l` is a well-formed CSR list from `sources` rows to `targets` rows (or empty: never built).
void check_list(const engine::section_reader& s, const engine::neighbour_list& l, std::size_t sources,
                std::size_t targets) {
  if (l.offset.empty() && l.index.empty()) return;
  if (l.offset.size() != sources + 1)
    s.fail("has " + std::to_string(l.offset.size()) + " offsets for " + std::to_string(sources) + " source particles");
  if (l.offset.front() != 0 || l.offset.back() != l.index.size())
    s.fail("offsets run from " + std::to_string(l.offset.front()) + " to " + std::to_string(l.offset.back()) +
           ", expected 0 to " + std::to_string(l.index.size()));
  for (std::size_t i = 0; i + 1 < l.offset.size(); ++i)
    if (l.offset[i + 1] < l.offset[i]) s.fail("offsets decrease at source particle " + std::to_string(i));
  for (std::size_t k = 0; k < l.index.size(); ++k)
    if (l.index[k] >= targets)
      s.fail("pair " + std::to_string(k) + " points at row " + std::to_string(l.index[k]) + " of a set of " +
             std::to_string(targets));
}
}  // namespace

void simulation::save_checkpoint(const std::string& path, double extra) const {
  const std::string tmp = path + ".tmp";
  auto& w = const_cast<engine::world&>(world_);
  try {
    engine::checkpoint_writer out(tmp, sizeof(real));
    {
      engine::section_builder s;
      s.put_string(case_.path).put_string(case_.source).put<std::uint64_t>(case_.overrides.size());
      for (const auto& o : case_.overrides) s.put_string(o);
      out.section("case", s);
    }
    {
      engine::section_builder s;
      s.put(w.clock()).put(w.get<solver_settings>(settings_resource)).put(extra);
      out.section("clock", s);
    }
    {
      // The run's record: lost fluid, the initial particle count and mass, every counter's total so far.
      engine::section_builder s;
      s.put(lost()).put<std::uint64_t>(initial_particles_).put(initial_mass_);
      std::map<std::string, double> totals = carried_counters_;
      for (const auto& [name, c] : profiler_.counters()) totals[name] += c.total;
      s.put<std::uint64_t>(totals.size());
      for (const auto& [name, v] : totals) s.put_string(name).put(v);
      out.section("record", s);
    }
    {
      engine::section_builder s;
      s.put<std::uint64_t>(step_.nodes().size());
      for (const auto& n : step_.nodes()) s.put_string(n.sys->name());
      out.section("pipeline", s);
    }
    for (const auto& n : step_.nodes()) {
      std::ostringstream state;
      n.sys->save_state(state);
      out.section("system/" + n.sys->name(), {state.view()});
    }
    const auto names = w.set_names();
    {
      engine::section_builder s;
      s.put<std::uint64_t>(names.size());
      for (const auto& name : names) s.put_string(name);
      out.section("sets", s);
    }
    for (const auto& name : names) w.set(name).save(out);
    {
      engine::section_builder s;
      std::vector<std::string_view> lists;
      for (const auto& l : stored_lists)
        if (w.has(l.name)) lists.push_back(l.name);
      s.put<std::uint64_t>(lists.size());
      for (auto name : lists) s.put_string(name);
      out.section("lists", s);
      for (auto name : lists) {
        const auto& l = w.get<engine::neighbour_list>(name);
        engine::section_builder b;
        b.put_vector(l.offset).put_vector(l.index);
        out.section("list/" + std::string(name), b);
      }
    }
    out.finish();
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);  // never leave a partial checkpoint behind (a full disk)
    throw;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw engine::input_error("cannot move checkpoint to '" + path + "': " + ec.message());
  }
}

case_config simulation::checkpoint_case(const std::string& path) {
  engine::checkpoint_reader r(path, sizeof(real));
  return read_case(r);
}

double simulation::restore(const std::string& path) {
  engine::checkpoint_reader r(path, sizeof(real));
  (void)read_case(r);
  create_sets(nullptr);
  check_interrupt("restoring the checkpoint");
  auto& w = world_;
  double extra = 0;
  {
    auto s = r.next("clock");
    const auto clock = s.take<engine::sim_clock>();
    const auto settings = s.take<solver_settings>();
    extra = s.take<double>();
    s.expect_end();
    if (!std::isfinite(clock.time) || clock.time < 0 || !std::isfinite(clock.dt) || clock.dt < 0 ||
        !std::isfinite(clock.dt_prev) || clock.dt_prev < 0 || !std::isfinite(extra))
      s.fail("time " + std::to_string(clock.time) + " s, dt " + std::to_string(clock.dt) +
             " s: not a state a run reaches");
    w.clock() = clock;
    w.get<solver_settings>(settings_resource) = settings;
  }
  lost_fluid gone;
  {
    auto s = r.next("record");
    gone = s.take<lost_fluid>();
    initial_particles_ = s.take<std::uint64_t>();
    initial_mass_ = s.take<double>();
    carried_counters_.clear();
    const auto n = s.take_count(sizeof(std::uint64_t) + sizeof(double));
    for (std::uint64_t k = 0; k < n; ++k) {
      const auto name = s.take_string(255);
      carried_counters_[name] = s.take<double>();
    }
    s.expect_end();
  }
  finish_setup();
  if (!world_.has(lost_fluid_resource)) world_.emplace<lost_fluid>(lost_fluid_resource);
  world_.get<lost_fluid>(lost_fluid_resource) = gone;
  {
    auto s = r.next("pipeline");
    const auto n = s.take_count(sizeof(std::uint64_t));
    std::vector<std::string> names;
    for (std::uint64_t k = 0; k < n; ++k) names.push_back(s.take_string(255));
    s.expect_end();
    std::string mine;
    for (const auto& node : step_.nodes()) mine += (mine.empty() ? "" : ", ") + node.sys->name();
    bool same = names.size() == step_.nodes().size();
    for (std::size_t k = 0; same && k < names.size(); ++k) same = names[k] == step_.nodes()[k].sys->name();
    if (!same) {
      std::string theirs;
      for (const auto& name : names) theirs += (theirs.empty() ? "" : ", ") + name;
      s.fail("the run that wrote it had the step systems [" + theirs + "], this case builds [" + mine +
             "] (another build, plug-in set or recipe editor)");
    }
  }
  for (auto& node : step_.nodes()) {
    auto s = r.next("system/" + node.sys->name());
    std::istringstream ss(s.payload());
    try {
      node.sys->load_state(ss);
    } catch (const engine::lookup_error& e) {
      s.fail(e.what());
    }
    if (ss.fail()) s.fail("shorter than the system's state");
    if (ss.peek() != std::char_traits<char>::eof()) s.fail("longer than the system's state");
  }
  {
    auto s = r.next("sets");
    const auto n = s.take_count(sizeof(std::uint64_t));
    std::vector<std::string> names;
    for (std::uint64_t k = 0; k < n; ++k) names.push_back(s.take_string(255));
    s.expect_end();
    if (names != w.set_names()) s.fail("holds other particle sets than this case builds");
    for (const auto& name : names) w.set(name).load(r);
  }
  if (w.has_set(components::sets::open_boundary)) {
    // The one index column: it selects the buffer's boundary in the case.
    auto& ob = w.set(components::sets::open_boundary);
    auto k = ob.get<components::open_boundary_index>();
    for (std::size_t i = 0; i < k.size(); ++i)
      if (k[i] >= case_.open_boundaries.size())
        r.fail("is corrupt: open-boundary particle row " + std::to_string(i) + " belongs to boundary " +
               std::to_string(k[i]) + ", the case has " + std::to_string(case_.open_boundaries.size()));
  }
  {
    auto s = r.next("lists");
    const auto n = s.take_count(sizeof(std::uint64_t));
    std::vector<std::string> names;
    for (std::uint64_t k = 0; k < n; ++k) names.push_back(s.take_string(255));
    s.expect_end();
    for (const auto& name : names) {
      const stored_list* known = nullptr;
      for (const auto& l : stored_lists)
        if (l.name == name) known = &l;
      if (!known || !w.has(name) || !w.has_set(known->source) || !w.has_set(known->target))
        s.fail("holds a neighbour list '" + name + "' this case lacks");
      auto ls = r.next("list/" + name);
      auto& l = w.get<engine::neighbour_list>(name);
      l.offset = ls.take_vector<std::uint32_t>();
      l.index = ls.take_vector<std::uint32_t>();
      ls.expect_end();
      check_list(ls, l, w.set(known->source).size(), w.set(known->target).size());
    }
  }
  r.finish();
  return extra;
}

}  // namespace swsph::systems
