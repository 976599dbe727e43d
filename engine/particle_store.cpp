/// \file particle_store.cpp
/// Structural operations of the particle store, applied to every column at once.

#include "engine/particle_store.hpp"

#include <algorithm>
#include <limits>
#include <numeric>


namespace swsph::engine {

namespace {
constexpr std::uint32_t no_row = std::numeric_limits<std::uint32_t>::max();
/// Rows from which a parallel reorder shares the columns out between the threads (below: one thread).
constexpr std::size_t split_columns_from = 16384;
}

particle_store::particle_store(std::string name) : name_(std::move(name)) { add<particle_id>(); }

particle_store particle_store::empty_copy() const {
  particle_store s(name_);
  s.columns_.clear();
  for (const auto& c : columns_) s.columns_.push_back(c->empty_like());
  return s;
}

column_base* particle_store::find(std::string_view name) {
  for (auto& c : columns_)
    if (c->name() == name) return c.get();
  return nullptr;
}

std::vector<std::string> particle_store::column_names() const {
  std::vector<std::string> out;
  for (const auto& c : columns_) out.push_back(c->name());
  return out;
}

merge_rule particle_store::rule_of(std::string_view name) const {
  auto* c = const_cast<particle_store*>(this)->find(name);
  if (!c) throw lookup_error("set '" + name_ + "' has no column '" + std::string(name) + "'");
  return c->rule;
}

void particle_store::merge_rows(std::size_t a, std::size_t b, double wa, double wb) {
  if (a >= size_ || b >= size_ || a == b)
    throw lookup_error("set '" + name_ + "': cannot merge rows " + std::to_string(a) + " and " + std::to_string(b));
  for (auto& c : columns_) c->merge_rows(a, b, wa, wb);
}

std::size_t particle_store::bytes() const {
  std::size_t b = row_of_id_.capacity() * sizeof(std::uint32_t);
  for (const auto& c : columns_) b += c->bytes();
  return b;
}

std::size_t particle_store::row_bytes() const {
  std::size_t b = sizeof(std::uint32_t);
  for (const auto& c : columns_) b += c->element_size();
  return b;
}

std::span<const particle_id_t> particle_store::ids() const { return get<particle_id>(); }

void particle_store::check_no_halo(const char* what) const {
  if (halo_rows_)
    throw std::logic_error("set '" + name_ + "': " + what + " while it holds " + std::to_string(halo_rows_) +
                           " halo rows (drop them first)");
}

void particle_store::set_halo_rows(std::size_t n) {
  if (n > size_)
    throw std::logic_error("set '" + name_ + "': " + std::to_string(n) + " halo rows of " + std::to_string(size_));
  halo_rows_ = n;
}

void particle_store::drop_halo() {
  if (!halo_rows_) return;
  // The halo rows are the last ones: truncate every column (an erase would compact every owned row too).
  const std::size_t keep = owned();
  const auto id = get<particle_id>();
  for (std::size_t r = keep; r < size_; ++r) row_of_id_[id[r]] = no_row;
  for (auto& c : columns_) c->truncate(keep);
  size_ = keep;
  halo_rows_ = 0;
  ++epoch_;
}

std::size_t particle_store::append(std::size_t n) {
  check_no_halo("append");
  const std::size_t first = size_;
  for (auto& c : columns_) c->grow(n);
  size_ += n;
  auto id = get<particle_id>();
  row_of_id_.resize(next_id_ + n, no_row);
  for (std::size_t k = 0; k < n; ++k) {
    id[first + k] = next_id_;
    row_of_id_[next_id_] = static_cast<std::uint32_t>(first + k);
    ++next_id_;
  }
  ++epoch_;
  return first;
}

std::size_t particle_store::clone_row(std::size_t src) {
  check_no_halo("clone_row");
  if (src >= size_)
    throw lookup_error("set '" + name_ + "': clone_row of row " + std::to_string(src) + " out of " +
                       std::to_string(size_));
  for (auto& c : columns_) c->append_copy(src);
  const std::size_t row = size_++;
  get<particle_id>()[row] = next_id_;
  row_of_id_.push_back(static_cast<std::uint32_t>(row));
  ++next_id_;
  ++epoch_;
  return row;
}

void particle_store::erase(std::span<const std::uint8_t> keep) {
  check_no_halo("erase");
  if (keep.size() != size_)
    throw lookup_error("set '" + name_ + "': erase mask has " + std::to_string(keep.size()) + " entries for " +
                       std::to_string(size_) + " particles");
  for (auto& c : columns_) c->compact(keep);
  std::size_t n = 0;
  for (auto k : keep) n += k != 0;
  size_ = n;
  rebuild_reverse_map();
  ++epoch_;
}

void particle_store::reorder(std::span<const std::uint32_t> order) { reorder_columns(order, nullptr, nullptr); }

void particle_store::reorder(std::span<const std::uint32_t> order, std::vector<real>& buffer, parallel& par) {
  reorder_columns(order, &buffer, &par);
}

void particle_store::reorder_columns(std::span<const std::uint32_t> order, std::vector<real>* buffer,
                                     parallel* par) {
  check_no_halo("reorder");
  if (order.size() != size_)
    throw lookup_error("set '" + name_ + "': reorder with " + std::to_string(order.size()) +
                       " indices for " + std::to_string(size_) + " particles");
  {
    // One bit per row, freed before the columns are permuted (a byte per row kept in the store was 1 B per
    // particle of resident memory for the whole run).
    std::vector<bool> seen(size_, false);
    for (auto o : order) {
      if (o >= size_ || seen[o]) throw lookup_error("set '" + name_ + "': reorder index list is not a permutation");
      seen[o] = true;
    }
  }
  if (buffer && par->threads() > 1 && size_ >= split_columns_from && size_ < 2 * 65536) {
    // Below the rows where column_base::permute splits each column (2 x 65536), the columns themselves are
    // shared out: one fork-join for the whole sort, each thread permuting whole columns through its own
    // work vector (the first part through `buffer`), so the copies are no longer the main thread's alone
    // while the worker waits. Largest column first to the least loaded part, by bytes per row (a column
    // permuted in place, a matrix per row, counted three times: its cycles are a chain of scattered reads).
    // Each column is permuted exactly as on one thread: the same bits.
    const std::size_t parts = static_cast<std::size_t>(par->threads());
    auto cost = [&](std::size_t k) {
      const std::size_t b = columns_[k]->element_size();
      return b > sizeof(real) ? 3 * b : b;
    };
    std::vector<std::size_t> by_cost(columns_.size()), part_of(columns_.size()), load(parts, 0);
    std::iota(by_cost.begin(), by_cost.end(), std::size_t(0));
    std::stable_sort(by_cost.begin(), by_cost.end(), [&](std::size_t u, std::size_t w) { return cost(u) > cost(w); });
    for (auto k : by_cost) {
      const auto p = static_cast<std::size_t>(std::min_element(load.begin(), load.end()) - load.begin());
      part_of[k] = p;
      load[p] += cost(k);
    }
    static const auto serial = make_parallel(backend_kind::serial, 1);
    par->for_range(parts, 1, [&](std::size_t b, std::size_t e) {
      thread_local std::vector<real> own;
      for (std::size_t p = b; p < e; ++p)
        for (std::size_t k = 0; k < columns_.size(); ++k)
          if (part_of[k] == p) columns_[k]->permute(order, p == 0 ? *buffer : own, *serial);
    });
  } else {
    for (auto& c : columns_) {
      if (buffer)
        c->permute(order, *buffer, *par);
      else
        c->permute(order);
    }
  }
  rebuild_reverse_map();
  ++epoch_;
}

void particle_store::rebuild_reverse_map() {
  std::fill(row_of_id_.begin(), row_of_id_.end(), no_row);
  auto id = get<particle_id>();
  for (std::size_t r = 0; r < size_; ++r) row_of_id_[id[r]] = static_cast<std::uint32_t>(r);
}

bool particle_store::contains(particle_id_t id) const { return id < next_id_ && row_of_id_[id] != no_row; }

std::size_t particle_store::index_of(particle_id_t id) const {
  if (!contains(id))
    throw lookup_error("set '" + name_ + "': no live particle with id " + std::to_string(id));
  return row_of_id_[id];
}

void particle_store::save(checkpoint_writer& w) const {
  section_builder dir;
  dir.put<std::uint64_t>(size_).put<std::uint64_t>(epoch_).put<std::uint64_t>(next_id_);
  dir.put<std::uint64_t>(columns_.size());
  for (const auto& c : columns_) dir.put_string(c->name()).put<std::uint64_t>(c->element_size());
  w.section("set/" + name_, dir);
  for (const auto& c : columns_) w.section("set/" + name_ + "/" + c->name(), {c->raw()});
}

void particle_store::load(checkpoint_reader& r) {
  auto dir = r.next("set/" + name_);
  const auto n = dir.take<std::uint64_t>();
  const auto epoch = dir.take<std::uint64_t>();
  const auto next = dir.take<std::uint64_t>();
  // Rows and ids index 32-bit row maps (row_of_id_), so both stay below 2^32.
  if (n >= no_row || next >= no_row || n > next)
    dir.fail(std::to_string(n) + " particles with next id " + std::to_string(next) + " (at most 2^32 - 1, and rows <= next id)");
  const auto ncols = dir.take_count(2 * sizeof(std::uint64_t));
  std::vector<std::pair<column_base*, std::uint64_t>> cols;
  for (std::uint64_t k = 0; k < ncols; ++k) {
    const auto cname = dir.take_string(255);
    const auto esize = dir.take<std::uint64_t>();
    auto* c = find(cname);
    if (!c) dir.fail("set '" + name_ + "' has no column '" + cname + "' here (a plug-in or build that wrote it is missing)");
    if (c->element_size() != esize)
      dir.fail("column '" + cname + "' has elements of " + std::to_string(esize) + " bytes, this build's have " +
               std::to_string(c->element_size()));
    for (const auto& [other, s] : cols)
      if (other == c) dir.fail("column '" + cname + "' is listed twice");
    cols.emplace_back(c, esize);
  }
  dir.expect_end();
  for (const auto& c : columns_) {
    bool listed = false;
    for (const auto& [col, s] : cols) listed = listed || col == c.get();
    if (!listed) dir.fail("column '" + c->name() + "' of set '" + name_ + "' is missing from the file");
  }
  for (const auto& [c, esize] : cols) {
    auto s = r.next("set/" + name_ + "/" + c->name());
    if (s.remaining() != n * esize)
      s.fail("holds " + std::to_string(s.remaining()) + " bytes; " + std::to_string(n) + " particles of " +
             std::to_string(esize) + " bytes need " + std::to_string(n * esize));
    c->assign_raw(s.payload(), n);
  }
  size_ = n;
  next_id_ = next;
  row_of_id_.assign(next_id_, no_row);
  auto id = get<particle_id>();
  for (std::size_t i = 0; i < size_; ++i) {
    if (id[i] >= next_id_ || row_of_id_[id[i]] != no_row)
      r.fail("is corrupt: set '" + name_ + "' row " + std::to_string(i) + " has id " + std::to_string(id[i]) +
             (id[i] >= next_id_ ? " (not below the next id " + std::to_string(next_id_) + ")" : " (a duplicate)"));
    row_of_id_[id[i]] = static_cast<std::uint32_t>(i);
  }
  epoch_ = epoch;
}

}  // namespace swsph::engine
