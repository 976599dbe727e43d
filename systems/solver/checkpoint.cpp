/// \file checkpoint.cpp
/// The simulation's checkpoints (engine/checkpoint_io.hpp holds the container): sections `case` (file name,
/// text, overrides), `clock` (clock, solver settings, the caller's value), `record` (lost fluid, initial count
/// and mass, counter totals), `pipeline` (the step systems' names, without those only a distributed run has),
/// `system/NAME` (each of those step systems' own state), `sets` (set names), each set's sections
/// (particle_store::save), `lists` (names) and `list/NAME` (the neighbour lists the next step's forces read,
/// built at the end of the last step: per fluid row of the file, in its order, the neighbours' stable ids),
/// then `end`. Every restored list is checked against its sets: offsets start at 0, never decrease, cover
/// every source particle and end at the id count; every id is a live particle of the target set. (Rebuilding
/// the lists instead would need the h of the search that built them, which the skin-less search does not
/// keep; the restart must stay bit-identical.)
///
/// Over MPI (issue 16) the file is the one a run on one rank writes: rank 0 writes it with every rank's fluid
/// rows gathered in id order (gather_begin), their lists gathered in the same order (lists_by_id), the lost
/// fluid and counter totals summed over the ranks; the replicated sets (walls, bed, open-boundary buffer),
/// the clock and the system states are rank 0's (the same on every rank, but for the cell sort's baseline, a
/// layout choice: a baseline of another length makes the next step sort afresh, and particle_merging's own
/// tally, which nothing reads: merges_total comes from the counters, summed over the ranks). A restart on M ranks (M = 1
/// included) reads the whole file on every rank, keeps each rank's part by the partition of a fresh set-up,
/// copies to each rank as halo rows the particles its stored lists reach (their values at the end of the
/// step, which is what a halo holds then: halo_refresh_gradients is the step's last system) and maps the ids
/// back to rows. The next step's forces then sum each particle's neighbours in the stored order over the same
/// values, and since a distributed run sums in id order (numerics.canonical_order, always on over MPI) its
/// answer does not depend on the store's order or the ranks' shares: the restarted run on M ranks gives the
/// uninterrupted run's bits, which are those of one rank with canonical_order = true.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "components/neighbours.hpp"
#include "components/open_boundary.hpp"
#include "components/particle.hpp"
#include "engine/checkpoint_io.hpp"
#include "engine/error.hpp"
#include "engine/halo_exchange.hpp"
#include "engine/neighbour_list.hpp"
#include "engine/row_exchange.hpp"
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

/// Throws unless `l` is a well-formed list from `sources` rows to live particles of `target` (or empty: never
/// built).
void check_list(const engine::section_reader& s, const std::vector<std::uint32_t>& offset,
                const std::vector<engine::particle_id_t>& id, std::size_t sources, const engine::particle_store& target) {
  if (offset.empty() && id.empty()) return;
  if (offset.size() != sources + 1)
    s.fail("has " + std::to_string(offset.size()) + " offsets for " + std::to_string(sources) + " source particles");
  if (offset.front() != 0 || offset.back() != id.size())
    s.fail("offsets run from " + std::to_string(offset.front()) + " to " + std::to_string(offset.back()) +
           ", expected 0 to " + std::to_string(id.size()));
  for (std::size_t i = 0; i + 1 < offset.size(); ++i)
    if (offset[i + 1] < offset[i]) s.fail("offsets decrease at source particle " + std::to_string(i));
  for (std::size_t k = 0; k < id.size(); ++k)
    if (!target.contains(id[k]))
      s.fail("pair " + std::to_string(k) + " names particle " + std::to_string(id[k]) + ", which set '" +
             target.name() + "' does not hold");
}

/// Rank 0's message after a collective step that failed there (or the message of this rank).
std::string failure_on_root(const std::string& mine, const std::string& path, const char* what) {
  return mine.empty() ? "checkpoint '" + path + "': rank 0 could not " + what + " it" : mine;
}
}  // namespace

std::vector<simulation::id_list> simulation::lists_by_id() {
  auto& w = world_;
  auto& f = w.set(components::sets::fluid);
  const std::size_t owned = f.owned();
  const auto fid = f.ids();
  std::vector<id_list> out;
  for (const auto& sl : stored_lists) {
    if (!w.has(sl.name)) continue;
    const auto& l = w.get<engine::neighbour_list>(sl.name);
    if (!l.offset.empty() && l.sources() != owned)
      throw std::logic_error("checkpoint: list '" + std::string(sl.name) + "' covers " + std::to_string(l.sources()) +
                             " source rows, the fluid set owns " + std::to_string(owned));
    const auto tid = w.set(sl.target).ids();
    id_list mine{std::string(sl.name), l.offset, {}};
    mine.id.resize(l.index.size());
    for (std::size_t k = 0; k < l.index.size(); ++k) mine.id[k] = tid[l.index[k]];
    if (!distributed()) {
      out.push_back(std::move(mine));
      continue;
    }
    // Every rank's owned rows to rank 0: (source ids, neighbour counts, neighbour ids), merged there in the
    // id order of the sources, which is the order of the gathered fluid set.
    engine::section_builder b;
    std::vector<engine::particle_id_t> src(fid.begin(), fid.begin() + static_cast<std::ptrdiff_t>(mine.offset.empty() ? 0 : owned));
    b.put_vector(src).put_vector(mine.offset).put_vector(mine.id);
    std::vector<std::string> send(static_cast<std::size_t>(comm_->size()));
    send[0] = std::string(b.bytes());
    const auto got = comm_->exchange(send);
    if (comm_->rank() != 0) continue;
    struct part {
      std::vector<engine::particle_id_t> src, id;
      std::vector<std::uint32_t> offset;
    };
    std::vector<part> parts;
    for (const auto& bytes : got) {
      engine::section_reader r("(gathered)", std::string(sl.name), bytes);
      part p;
      p.src = r.take_vector<engine::particle_id_t>();
      p.offset = r.take_vector<std::uint32_t>();
      p.id = r.take_vector<engine::particle_id_t>();
      parts.push_back(std::move(p));
    }
    std::vector<std::pair<engine::particle_id_t, std::pair<std::size_t, std::size_t>>> order;  // id, (rank, row)
    for (std::size_t r = 0; r < parts.size(); ++r)
      for (std::size_t i = 0; i < parts[r].src.size(); ++i) order.push_back({parts[r].src[i], {r, i}});
    std::sort(order.begin(), order.end());
    id_list all{std::string(sl.name), {}, {}};
    if (!order.empty()) {
      all.offset.reserve(order.size() + 1);
      all.offset.push_back(0);
      for (const auto& [id, at] : order) {
        const auto& p = parts[at.first];
        all.id.insert(all.id.end(), p.id.begin() + p.offset[at.second], p.id.begin() + p.offset[at.second + 1]);
        all.offset.push_back(static_cast<std::uint32_t>(all.id.size()));
      }
    }
    out.push_back(std::move(all));
  }
  return out;
}

void simulation::save_checkpoint(const std::string& path, double extra) {
  // Over MPI: the lists in id form and the largest next id first (collective), then every rank's particles to
  // rank 0 (gather_begin: its fluid set is every rank's owned rows in id order), which writes the file.
  const auto lists = lists_by_id();
  const auto next_id =
      distributed() ? comm_->max(static_cast<std::uint64_t>(world_.set(components::sets::fluid).next_id())) : 0;
  gather_begin();
  std::string failed;
  if (comm_->rank() == 0) {
    try {
      // The gathered set's next id is its largest id + 1; every id ever issued on any rank stays taken.
      if (distributed()) world_.set(components::sets::fluid).reserve_ids_below(next_id);
      write_checkpoint(path, extra, lists);
    } catch (const engine::input_error& e) {
      failed = e.what();
    }
  }
  gather_end();
  if (distributed() ? comm_->any(!failed.empty()) : !failed.empty())
    throw engine::input_error(failure_on_root(failed, path, "write"));
}

void simulation::write_checkpoint(const std::string& path, double extra, const std::vector<id_list>& lists) {
  const std::string tmp = path + ".tmp";
  auto& w = world_;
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
      // The run's record: lost fluid, the initial particle count and mass, every counter's total so far (over
      // every rank while gathered).
      engine::section_builder s;
      s.put(lost()).put<std::uint64_t>(initial_particles_).put(initial_mass_);
      std::map<std::string, double> totals = carried_counters_;
      if (gathered_)
        for (const auto& [name, v] : gathered_counters_) totals[name] += v;
      else
        for (const auto& [name, c] : profiler_.counters()) totals[name] += c.total;
      s.put<std::uint64_t>(totals.size());
      for (const auto& [name, v] : totals) s.put_string(name).put(v);
      out.section("record", s);
    }
    std::vector<const engine::system*> kept;  // the step systems a run on one rank has too
    for (const auto& n : step_.nodes())
      if (!distributed_only_system(n.sys->name())) kept.push_back(n.sys.get());
    {
      engine::section_builder s;
      s.put<std::uint64_t>(kept.size());
      for (const auto* sys : kept) s.put_string(sys->name());
      out.section("pipeline", s);
    }
    for (const auto* sys : kept) {
      std::ostringstream state;
      sys->save_state(state);
      out.section("system/" + sys->name(), {state.view()});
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
      s.put<std::uint64_t>(lists.size());
      for (const auto& l : lists) s.put_string(l.name);
      out.section("lists", s);
      for (const auto& l : lists) {
        engine::section_builder b;
        b.put_vector(l.offset).put_vector(l.id);
        out.section("list/" + l.name, b);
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
  // Every rank reads the whole file before the first exchange; a rank that cannot (a file another node does
  // not see, say) fails them all there with its message, instead of leaving them waiting in a collective.
  std::vector<id_list> lists;
  std::vector<engine::particle_id_t> file_ids;  // the fluid rows of the file, whose lists `lists` holds
  double extra = 0;
  lost_fluid gone;
  std::string failed;
  try {
    engine::checkpoint_reader r(path, sizeof(real));
    (void)read_case(r);
    create_sets(nullptr);
    check_interrupt("restoring the checkpoint");
    auto& w = world_;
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
    std::vector<engine::system*> kept;  // the step systems a run on one rank has too
    for (auto& node : step_.nodes())
      if (!distributed_only_system(node.sys->name())) kept.push_back(node.sys.get());
    {
      auto s = r.next("pipeline");
      const auto n = s.take_count(sizeof(std::uint64_t));
      std::vector<std::string> names;
      for (std::uint64_t k = 0; k < n; ++k) names.push_back(s.take_string(255));
      s.expect_end();
      std::string mine;
      for (const auto* sys : kept) mine += (mine.empty() ? "" : ", ") + sys->name();
      bool same = names.size() == kept.size();
      for (std::size_t k = 0; same && k < names.size(); ++k) same = names[k] == kept[k]->name();
      if (!same) {
        std::string theirs;
        for (const auto& name : names) theirs += (theirs.empty() ? "" : ", ") + name;
        s.fail("the run that wrote it had the step systems [" + theirs + "], this case builds [" + mine +
               "] (another build, plug-in set or recipe editor)");
      }
    }
    for (auto* sys : kept) {
      auto s = r.next("system/" + sys->name());
      std::istringstream ss(s.payload());
      try {
        sys->load_state(ss);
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
      const auto& fluid = w.set(components::sets::fluid);
      for (const auto& name : names) {
        const stored_list* known = nullptr;
        for (const auto& l : stored_lists)
          if (l.name == name) known = &l;
        if (!known || !w.has(name) || !w.has_set(known->source) || !w.has_set(known->target))
          s.fail("holds a neighbour list '" + name + "' this case lacks");
        auto ls = r.next("list/" + name);
        id_list l{name, ls.take_vector<std::uint32_t>(), ls.take_vector<engine::particle_id_t>()};
        ls.expect_end();
        check_list(ls, l.offset, l.id, fluid.size(), w.set(known->target));
        lists.push_back(std::move(l));
      }
      file_ids.assign(fluid.ids().begin(), fluid.ids().end());
    }
    r.finish();
  } catch (const engine::input_error& e) {
    failed = e.what();
    if (!distributed()) throw;
  }
  if (distributed() && comm_->any(!failed.empty()))
    throw engine::input_error(failed.empty() ? "checkpoint '" + path + "': another rank could not read it" : failed);
  // Lost fluid is summed over the ranks (gather_begin): rank 0 carries the run's so far.
  if (!world_.has(lost_fluid_resource)) world_.emplace<lost_fluid>(lost_fluid_resource);
  world_.get<lost_fluid>(lost_fluid_resource) = comm_->rank() == 0 ? gone : lost_fluid{};
  if (distributed()) partition_fluid();
  restore_lists(lists, file_ids);
  return extra;
}

void simulation::restore_lists(const std::vector<id_list>& lists, const std::vector<engine::particle_id_t>& file_ids) {
  auto& f = world_.set(components::sets::fluid);
  const std::size_t owned = f.size();
  constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> file_row(f.next_id(), none);  // the lists' source index of each id
  for (std::size_t i = 0; i < file_ids.size(); ++i) file_row[file_ids[i]] = static_cast<std::uint32_t>(i);
  if (distributed()) {
    // The halo the next step's forces read: every owned row the stored fluid-fluid lists of another rank's
    // rows name, copied there in id order (as a build would: source-rank order, each source's in its order).
    const auto ranks = static_cast<std::size_t>(comm_->size()), me = static_cast<std::size_t>(comm_->rank());
    std::string mine(owned * sizeof(engine::particle_id_t), '\0');
    if (owned) std::memcpy(mine.data(), f.ids().data(), mine.size());
    std::vector<std::uint32_t> owner(f.next_id(), none);
    const auto all = comm_->all_gather_bytes(mine);
    for (std::size_t r = 0; r < all.size(); ++r)
      for (std::size_t k = 0; k < all[r].size() / sizeof(engine::particle_id_t); ++k) {
        engine::particle_id_t id;
        std::memcpy(&id, all[r].data() + k * sizeof id, sizeof id);
        owner[id] = static_cast<std::uint32_t>(r);
      }
    std::vector<std::vector<engine::particle_id_t>> wanted(ranks);
    for (const auto& l : lists) {
      if (l.name != components::neighbours::fluid_fluid || l.offset.empty()) continue;
      for (std::size_t s = 0; s < file_ids.size(); ++s) {
        const auto r = owner[file_ids[s]];
        for (auto k = l.offset[s]; k < l.offset[s + 1]; ++k)
          if (owner[l.id[k]] == me && r != me) wanted[r].push_back(l.id[k]);
      }
    }
    std::vector<std::vector<std::uint32_t>> rows_to(ranks);
    for (std::size_t r = 0; r < ranks; ++r) {
      std::sort(wanted[r].begin(), wanted[r].end());
      wanted[r].erase(std::unique(wanted[r].begin(), wanted[r].end()), wanted[r].end());
      for (auto id : wanted[r]) rows_to[r].push_back(static_cast<std::uint32_t>(f.index_of(id)));
    }
    auto& dist = world_.get<engine::distributed_run>(std::string(engine::distributed_resource));
    dist.halo = engine::copy_rows(*comm_, f, rows_to);
    f.set_halo_rows(f.size() - owned);
    // As halo_build leaves them for halo_copy (plug-ins) and refresh_halo_column; the radius is the next
    // build's to set.
    dist.halo_layers.assign(1, rows_to);
    dist.halo_columns.reset();  // (every column copied)
    dist.halo_rows_to = std::move(rows_to);
    dist.owned_at_build = owned;
    dist.halo_radius = 0;
    dist.kept.valid = false;  // (the next build chooses its rows)
    dist.changed.clear();
    dist.build_ids.assign(f.ids().begin(), f.ids().begin() + static_cast<std::ptrdiff_t>(owned));  // load_balance
  }
  const auto ids = f.ids();
  for (const auto& l : lists) {
    auto& nl = world_.get<engine::neighbour_list>(l.name);
    nl.offset.clear();
    nl.index.clear();
    if (l.offset.empty()) continue;
    const stored_list* known = nullptr;
    for (const auto& sl : stored_lists)
      if (sl.name == l.name) known = &sl;
    const auto& target = world_.set(known->target);
    nl.offset.reserve(owned + 1);
    nl.offset.push_back(0);
    for (std::size_t i = 0; i < owned; ++i) {
      const auto s = file_row[ids[i]];
      for (auto k = l.offset[s]; k < l.offset[s + 1]; ++k)
        nl.index.push_back(static_cast<std::uint32_t>(target.index_of(l.id[k])));
      nl.offset.push_back(static_cast<std::uint32_t>(nl.index.size()));
    }
  }
}

}  // namespace swsph::systems
