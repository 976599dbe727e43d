/// \file halo_exchange.cpp
/// Halo build, refresh and drop, and the time step over the ranks.

#include "engine/halo_exchange.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <stdexcept>

#include "engine/access.hpp"
#include "engine/pipeline.hpp"
#include "engine/scratch.hpp"
#include "engine/step_context.hpp"
#include "engine/world.hpp"

namespace swsph::engine {

namespace {
/// Sends rows_to[r] to rank r and appends what arrives as halo rows behind those here, in source-rank order:
/// every column, or the ids and `only` (the others value-initialised there).
exchange_stats append_halo(communicator& comm, particle_store& s, const std::vector<std::vector<std::uint32_t>>& rows_to,
                           const std::optional<std::vector<std::string>>& only = std::nullopt) {
  const auto n = static_cast<std::size_t>(comm.size());
  if (rows_to.size() != n) throw std::logic_error("halo exchange: one row list per rank expected");
  exchange_stats st;
  std::vector<std::string> send(n);
  for (std::size_t r = 0; r < n; ++r) {
    if (rows_to[r].empty()) continue;
    send[r] = only ? s.pack_rows(rows_to[r], *only) : s.pack_rows(rows_to[r]);
    st.rows_sent += rows_to[r].size();
    st.bytes_sent += send[r].size();
    ++st.peers;
  }
  const auto got = comm.exchange(send);
  for (const auto& bytes : got) {
    if (bytes.empty()) continue;
    const std::size_t before = s.size();
    s.unpack_halo_rows(bytes);
    st.rows_received += s.size() - before;
    st.bytes_received += bytes.size();
  }
  return st;
}

/// Whether `acc` is structural on `set` beyond appending halo rows (it may then touch any column of any row).
bool restructures(const access& acc, std::string_view set) {
  const auto& structural = acc.structural_sets();
  return std::find(structural.begin(), structural.end(), set) != structural.end() && !acc.only_appends_halo(set);
}

/// Appends to `columns` (once each) the columns of the set (keys with `prefix`) that `acc` declares: written
/// ones only, or read and written.
void add_declared_columns(const access& acc, const std::string& prefix, bool written_only,
                          std::vector<std::string>& columns) {
  for (const auto& e : acc.entries())
    if ((!written_only || e.mode == access_mode::write) && e.key.starts_with(prefix)) {
      auto column = e.key.substr(prefix.size());
      if (std::find(columns.begin(), columns.end(), column) == columns.end()) columns.push_back(std::move(column));
    }
}
}  // namespace

halo_build::halo_build(std::string set, std::string x, std::string y, std::vector<std::string> reach_columns,
                       reach_function reach)
    : set_(std::move(set)), x_(std::move(x)), y_(std::move(y)), reach_columns_(std::move(reach_columns)),
      reach_(std::move(reach)) {}

void halo_build::declare(access& a) const {
  a.structural(set_).write_resource(distributed_resource);
  for (const auto& c : reach_columns_) a.read_column(set_, c);
}

bool follow_kept_halo(distributed_run& run, const particle_store& s) {
  auto& k = run.kept;
  if (!k.valid) return false;
  const auto ids = s.ids().first(s.owned());
  if (k.partitions != run.parts->partitions() || ids.size() != k.ids.size()) {
    k.valid = false;
    return false;
  }
  if (std::equal(ids.begin(), ids.end(), k.ids.begin())) return true;
  // The same ids in another order (a cell sort): every kept id among the owned rows (there are as many) maps
  // the kept rows to the new ones one to one.
  const std::size_t n = ids.size();
  std::vector<std::uint32_t> now(n);
  for (std::size_t b = 0; b < n; ++b) {
    if (!s.contains(k.ids[b])) {
      k.valid = false;
      return false;
    }
    const auto r = s.index_of(k.ids[b]);
    if (r >= n) {
      k.valid = false;
      return false;
    }
    now[b] = static_cast<std::uint32_t>(r);
  }
  std::vector<double> x(n), y(n);
  std::vector<std::uint8_t> sent(n);
  for (std::size_t b = 0; b < n; ++b) {
    x[now[b]] = k.x[b];
    y[now[b]] = k.y[b];
    sent[now[b]] = k.sent[b];
  }
  k.x = std::move(x);
  k.y = std::move(y);
  k.sent = std::move(sent);
  k.ids.assign(ids.begin(), ids.end());
  for (auto& rows : run.halo_rows_to) {
    for (auto& r : rows) r = now[r];
    std::sort(rows.begin(), rows.end());
  }
  run.halo_layers.assign(1, run.halo_rows_to);
  return true;
}

bool halo_build::kept_rows_hold(distributed_run& run, double& widest) {
  // (See the header.) A row sent to every other rank needs nothing. Another row whose box of half-width
  // max(T, reach) still lies in the one of half-width R_b it had when chosen meets no part it was not sent to;
  // the others are asked: the parts their box of half-width T meets (halo_of_owned, its own cells), and for a
  // reach beyond T the parts that box meets.
  const auto& k = run.kept;
  auto& comm = *run.comm;
  const int rank = comm.rank(), ranks = comm.size();
  const double lim = k.radius * (1 - 1e-9), T = k.inner;
  const std::size_t owned = px_.size();
  check_rows_.clear();
  check_x_.clear();
  check_y_.clear();
  widest = 0;
  const auto sent_to = [&](std::uint32_t i, int r) {
    const auto& rows = run.halo_rows_to[static_cast<std::size_t>(r)];
    return std::binary_search(rows.begin(), rows.end(), i);
  };
  bool holds = true;
  std::vector<double> wx, wy, wr;
  for (std::size_t i = 0; i < owned; ++i) {
    const double reach = reach_of_[i];
    if (k.sent[i] > 0) widest = std::max(widest, reach);
    if (k.sent[i] == 2) continue;
    const double d = std::max(std::abs(px_[i] - k.x[i]), std::abs(py_[i] - k.y[i]));
    if (d + T > lim) {
      check_rows_.push_back(static_cast<std::uint32_t>(i));
      check_x_.push_back(px_[i]);
      check_y_.push_back(py_[i]);
    }
    if (reach > T && reach + d > lim) {
      if (k.sent[i] == 0) {
        wx.push_back(px_[i]);
        wy.push_back(py_[i]);
        wr.push_back(reach);
      } else {
        for (int r : run.parts->ranks_meeting(px_[i] - reach, py_[i] - reach, px_[i] + reach, py_[i] + reach))
          if (r != rank && !sent_to(static_cast<std::uint32_t>(i), r)) holds = false;
      }
    }
  }
  if (!wx.empty() && crossing_reach(*run.parts, rank, ranks, wx, wy, wr, &run.reach_cells) > 0) holds = false;
  if (holds && !check_rows_.empty()) {
    halo_of_owned(*run.parts, rank, ranks, check_x_, check_y_, T, check_to_, &run.kept_cells);
    for (std::size_t r = 0; holds && r < check_to_.size(); ++r)
      for (const auto m : check_to_[r])
        if (!sent_to(check_rows_[m], static_cast<int>(r))) {
          holds = false;
          break;
        }
  }
  return holds;
}

void halo_build::run(step_context& ctx) {
  auto& run = ctx.write_resource<distributed_run>(distributed_resource);
  auto& comm = *run.comm;
  auto& s = ctx.structural(set_);
  s.drop_halo();
  const auto x = s.column_data<real>(x_), y = s.column_data<real>(y_);
  assign_keeping_room(px_, x);  // (every step, and the set grows: engine/scratch.hpp)
  assign_keeping_room(py_, y);
  assign_keeping_room(reach_of_, s.size(), 0.0);
  reach_(ctx, reach_of_);
  const std::size_t owned = s.size();
  // The kept halo, where it still holds on every rank (see the header): one gather of (holds here, U).
  bool keep = false;
  if (margin_ > 0) {
    double bound[2] = {1, 0};
    if (follow_kept_halo(run, s))
      bound[0] = kept_rows_hold(run, bound[1]) ? 1 : 0;
    else
      bound[0] = 0;
    std::string mine(sizeof bound, '\0');
    std::memcpy(mine.data(), bound, sizeof bound);
    double U = 0;
    keep = true;
    for (const auto& bytes : comm.all_gather_bytes(mine)) {
      double b[2];
      std::memcpy(b, bytes.data(), sizeof b);
      keep = keep && b[0] > 0;
      U = std::max(U, b[1]);
    }
    keep = keep && U <= run.kept.inner;
    if (keep) run.halo_radius = run.kept.inner;
  }
  if (!keep) {
    // R: the largest reach that crosses into another rank's part, over every particle wherever it is owned.
    const double R =
        comm.max(crossing_reach(*run.parts, comm.rank(), comm.size(), px_, py_, reach_of_, &run.reach_cells));
    run.halo_radius = R * (1 + margin_);
    run.kept.inner = R * (1 + margin_ / 2);
    // Halo: the owned rows within the radius of another rank's part (every row is at its owner, halo_migrate:
    // no owner is asked again).
    halo_of_owned(*run.parts, comm.rank(), comm.size(), px_, py_, run.halo_radius, run.halo_rows_to,
                  &run.halo_cells);
    ++run.halo_rebuilds;
    auto& k = run.kept;
    k.valid = margin_ > 0;
    if (k.valid) {
      k.radius = run.halo_radius;
      k.partitions = run.parts->partitions();
      k.ids.assign(s.ids().begin(), s.ids().end());
      k.x = px_;
      k.y = py_;
      k.sent.assign(owned, 0);
      for (const auto& rows : run.halo_rows_to)
        for (const auto r : rows) ++k.sent[r];
      const auto others = static_cast<std::uint8_t>(comm.size() - 1);
      for (auto& c : k.sent) c = c == 0 ? 0 : c == others ? 2 : 1;
    }
  } else {
    ++run.halo_kept_steps;
  }
  if (run.keep_build_ids) run.build_ids.assign(s.ids().begin(), s.ids().end());
  run.halo_columns.reset();
  if (columns_) {
    run.halo_columns.emplace();
    for (const auto& c : *columns_)
      if (s.has(c)) run.halo_columns->push_back(c);
  }
  run.halo = append_halo(comm, s, run.halo_rows_to, run.halo_columns);
  run.halo_layers.assign(1, run.halo_rows_to);
  run.owned_at_build = owned;
  ctx.report("halo_rows", static_cast<double>(run.halo.rows_received));
  ctx.report("halo_bytes", static_cast<double>(run.halo.bytes_received));
  if (margin_ > 0) ctx.report("halo_kept", keep ? 1.0 : 0.0);
}

std::string halo_build::detail() const {
  if (!columns_) return "every column";
  std::string d = "ids";
  for (const auto& c : *columns_) d += ", " + c;
  return d;
}

void halo_migrate::declare(access& a) const { a.structural(set_).write_resource(distributed_resource); }

void halo_migrate::run(step_context& ctx) {
  auto& run = ctx.write_resource<distributed_run>(distributed_resource);
  auto& comm = *run.comm;
  auto& s = ctx.structural(set_);
  s.drop_halo();
  // Every row to the owner of its position (the partition's cuts are kept, so ownership is a function of the
  // position alone and every rank agrees on it).
  const auto x = s.column_data<real>(x_), y = s.column_data<real>(y_);
  assign_keeping_room(px_, x);  // (every step, and the set grows: engine/scratch.hpp)
  assign_keeping_room(py_, y);
  // (Cells of the last halo radius for the owner queries, the build's: any size gives the same owners.)
  if (follow_kept_halo(run, s)) {
    // A row sent to no other rank had its box of half-width R_b meet this rank's part only: within R_b of where
    // it was then, it is still here. Only the others are asked.
    const auto& k = run.kept;
    const double lim = k.radius * (1 - 1e-9);
    near_.clear();
    for (std::size_t i = 0; i < px_.size(); ++i)
      if (k.sent[i] > 0 || !(std::max(std::abs(px_[i] - k.x[i]), std::abs(py_[i] - k.y[i])) <= lim))
        near_.push_back(static_cast<std::uint32_t>(i));
    std::vector<double> nx(near_.size()), ny(near_.size());
    for (std::size_t m = 0; m < near_.size(); ++m) nx[m] = px_[near_[m]], ny[m] = py_[near_[m]];
    owners_and_halo(*run.parts, comm.rank(), comm.size(), nx, ny, run.halo_radius, near_owner_, nullptr,
                    &run.halo_cells);
    owner_.assign(px_.size(), comm.rank());
    for (std::size_t m = 0; m < near_.size(); ++m) owner_[near_[m]] = near_owner_[m];
  } else {
    owners_and_halo(*run.parts, comm.rank(), comm.size(), px_, py_, run.halo_radius, owner_, nullptr,
                    &run.halo_cells);
  }
  run.migration = migrate_rows(comm, s, owner_);
  ctx.report("migrated_rows", static_cast<double>(run.migration.rows_sent));
  ctx.report("migration_bytes", static_cast<double>(run.migration.bytes_received));
}

void halo_refresh::declare(access& a) const { a.structural(set_).write_resource(distributed_resource); }

std::string halo_refresh::detail() const {
  if (!columns_) return "every column";
  std::string d = "ids";
  for (const auto& c : *columns_) d += ", " + c;
  return d;
}

void halo_refresh::run(step_context& ctx) {
  auto& run = ctx.write_resource<distributed_run>(distributed_resource);
  auto& comm = *run.comm;
  auto& s = ctx.structural(set_);
  const auto n = static_cast<std::size_t>(comm.size());
  if (run.halo_rows_to.size() != n) throw std::logic_error(name_ + ": no halo was built");
  std::vector<std::string> send(n);
  exchange_stats st;
  if (columns_) {
    present_.clear();
    for (const auto& c : *columns_)
      if (s.has(c)) present_.push_back(c);
  }
  for (std::size_t r = 0; r < n; ++r)
    if (!run.halo_rows_to[r].empty()) {
      send[r] = columns_ ? s.pack_rows(run.halo_rows_to[r], present_) : s.pack_rows(run.halo_rows_to[r]);
      st.rows_sent += run.halo_rows_to[r].size();
      st.bytes_sent += send[r].size();
      ++st.peers;
    }
  const auto got = comm.exchange(send);
  const std::size_t owned = s.owned();
  if (!watch_.empty()) {
    const auto w = s.column_data<real>(watch_);
    before_.assign(w.begin() + static_cast<std::ptrdiff_t>(owned), w.end());
  }
  for (const auto& bytes : got)
    if (!bytes.empty()) {
      s.refresh_rows(bytes);
      st.bytes_received += bytes.size();
    }
  st.rows_received = s.halo_rows();
  run.refresh = st;
  run.changed.clear();
  if (!watch_.empty()) {
    const auto w = s.column_data<real>(watch_);
    for (std::size_t k = 0; k < before_.size(); ++k)
      if (w[owned + k] != before_[k]) run.changed.push_back(static_cast<std::uint32_t>(owned + k));
  }
  ctx.report("halo_bytes", static_cast<double>(st.bytes_received));
}

void limit_halo_refreshes(pipeline& p, std::string_view set) {
  const std::string prefix = std::string(set) + "/";
  // The columns written since the last exchange (nullopt: unknown, every column).
  std::optional<std::vector<std::string>> written;
  for (const auto k : p.order()) {
    const auto& node = p.nodes()[k];
    auto* sys = node.sys.get();
    if (auto* r = dynamic_cast<halo_refresh*>(sys); r && r->set() == set) {
      if (written) std::sort(written->begin(), written->end());
      r->limit_to(written);
      written.emplace();
      continue;
    }
    if (auto* b = dynamic_cast<halo_build*>(sys); b && b->set() == set) {
      written.emplace();
      continue;
    }
    if (auto* c = dynamic_cast<halo_copy*>(sys); c && c->set() == set) {
      written.emplace();
      continue;
    }
    if (restructures(node.acc, set)) {
      written.reset();
      continue;
    }
    if (written) add_declared_columns(node.acc, prefix, true, *written);
  }
}

void limit_halo_build(pipeline& p, std::string_view set) {
  const std::string prefix = std::string(set) + "/";
  const auto& order = p.order();
  halo_build* build = nullptr;
  std::size_t at = 0;
  for (std::size_t k = 0; k < order.size(); ++k)
    if (auto* b = dynamic_cast<halo_build*>(p.nodes()[order[k]].sys.get()); b && b->set() == set) {
      if (build) return;  // (two builds of the set: left as they are)
      build = b;
      at = k;
    }
  if (!build) return;
  // From the build on, into the next step (a step's halo is kept through the forces of the next), to the drop.
  std::vector<std::string> used;
  for (std::size_t j = 1; j < order.size(); ++j) {
    const auto& node = p.nodes()[order[(at + j) % order.size()]];
    auto* sys = node.sys.get();
    if (dynamic_cast<halo_refresh*>(sys)) continue;
    if (auto* d = dynamic_cast<halo_drop*>(sys); d && d->set() == set) {
      std::sort(used.begin(), used.end());
      build->limit_to(std::move(used));
      return;
    }
    if (restructures(node.acc, set)) return;  // it may read any column of the halo rows: every column travels
    add_declared_columns(node.acc, prefix, false, used);
  }
}

void halo_drop::declare(access& a) const { a.structural(set_); }

void halo_drop::run(step_context& ctx) { ctx.structural(set_).drop_halo(); }

void halo_copy::declare(access& a) const { a.structural(set_).write_resource(distributed_resource); }

void halo_copy::run(step_context& ctx) {
  auto& run = ctx.write_resource<distributed_run>(distributed_resource);
  auto& s = ctx.structural(set_);
  if (s.halo_rows() || s.size() != run.owned_at_build ||
      run.halo_rows_to.size() != static_cast<std::size_t>(run.comm->size()))
    throw std::logic_error("halo_copy: set '" + set_ + "' changed since the last halo build (" +
                           std::to_string(s.size()) + " rows, " + std::to_string(run.owned_at_build) + " then)");
  // Exchange by exchange, as the build and its extensions appended them (the lists index those rows).
  run.halo = {};
  for (const auto& layer : run.halo_layers) {
    const auto st = append_halo(*run.comm, s, layer);
    run.halo.rows_sent += st.rows_sent;
    run.halo.rows_received += st.rows_received;
    run.halo.bytes_sent += st.bytes_sent;
    run.halo.bytes_received += st.bytes_received;
    run.halo.peers = std::max(run.halo.peers, st.peers);
  }
  ctx.report("halo_bytes", static_cast<double>(run.halo.bytes_received));
}

std::vector<std::uint32_t> extend_halo(distributed_run& run, particle_store& s, std::string_view x,
                                       std::string_view y, double radius) {
  auto& comm = *run.comm;
  const double R = comm.max(radius);
  if (!(R > run.halo_radius)) return {};
  run.kept.valid = false;  // (the next build chooses the rows again)
  const std::size_t owned = s.owned();
  const auto cx = s.column_data<real>(std::string(x)), cy = s.column_data<real>(std::string(y));
  const std::vector<double> px(cx.begin(), cx.begin() + static_cast<std::ptrdiff_t>(owned)),
      py(cy.begin(), cy.begin() + static_cast<std::ptrdiff_t>(owned));
  std::vector<int> owner;
  std::vector<std::vector<std::uint32_t>> wider;
  owners_and_halo(*run.parts, comm.rank(), comm.size(), px, py, R, owner, &wider);
  // The rows the wider radius adds, per rank (both lists ascending: the build's and each extension's are
  // disjoint, so their union is sorted here first).
  std::vector<std::vector<std::uint32_t>> add(wider.size());
  for (std::size_t r = 0; r < wider.size(); ++r) {
    std::vector<std::uint32_t> sent = run.halo_rows_to[r];
    std::sort(sent.begin(), sent.end());
    std::set_difference(wider[r].begin(), wider[r].end(), sent.begin(), sent.end(), std::back_inserter(add[r]));
    run.halo_rows_to[r].insert(run.halo_rows_to[r].end(), add[r].begin(), add[r].end());
  }
  const std::size_t before = s.size();
  const auto st = append_halo(comm, s, add, run.halo_columns);
  run.halo_layers.push_back(std::move(add));
  run.halo_radius = R;
  ++run.halo_extensions;
  run.halo.rows_sent += st.rows_sent;
  run.halo.rows_received += st.rows_received;
  run.halo.bytes_sent += st.bytes_sent;
  run.halo.bytes_received += st.bytes_received;
  std::vector<std::uint32_t> rows(s.size() - before);
  for (std::size_t k = 0; k < rows.size(); ++k) rows[k] = static_cast<std::uint32_t>(before + k);
  return rows;
}

void refresh_halo_column(const distributed_run& run, std::span<real> column, std::size_t owned) {
  // The halo rows were appended exchange by exchange (the build, then each extension), each exchange's in
  // source-rank order, each source's in the order it sent them.
  std::size_t at = owned;
  for (const auto& layer : run.halo_layers) {
    std::vector<std::string> send(layer.size());
    for (std::size_t r = 0; r < send.size(); ++r) {
      send[r].resize(layer[r].size() * sizeof(real));
      for (std::size_t k = 0; k < layer[r].size(); ++k)
        std::memcpy(send[r].data() + k * sizeof(real), &column[layer[r][k]], sizeof(real));
    }
    for (const auto& bytes : run.comm->exchange(send)) {
      const std::size_t n = bytes.size() / sizeof(real);
      if (at + n > column.size()) throw std::logic_error("refresh_halo_column: more values than halo rows");
      if (n) std::memcpy(&column[at], bytes.data(), n * sizeof(real));
      at += n;
    }
  }
  if (at != column.size()) throw std::logic_error("refresh_halo_column: fewer values than halo rows");
}

void global_timestep::declare(access& a) const {
  a.write_resource("clock").read_resource(distributed_resource);
}

void global_timestep::run(step_context& ctx) {
  auto& comm = *ctx.read_resource<distributed_run>(distributed_resource).comm;
  auto& clock = ctx.write_clock();
  clock.dt = comm.min(clock.dt);
}

}  // namespace swsph::engine
