/// \file particle_store.cpp
/// Structural operations of the particle store, applied to every column at once.

#include "engine/particle_store.hpp"

#include "engine/binary_io.hpp"

#include <limits>

namespace swsph::engine {

namespace {
constexpr std::uint32_t no_row = std::numeric_limits<std::uint32_t>::max();
}

particle_store::particle_store(std::string name) : name_(std::move(name)) { add<particle_id>(); }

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

std::span<const particle_id_t> particle_store::ids() const { return get<particle_id>(); }

std::size_t particle_store::append(std::size_t n) {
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

void particle_store::reorder(std::span<const std::uint32_t> order) {
  if (order.size() != size_)
    throw lookup_error("set '" + name_ + "': reorder with " + std::to_string(order.size()) +
                       " indices for " + std::to_string(size_) + " particles");
  seen_.assign(size_, 0);
  for (auto o : order) {
    if (o >= size_ || seen_[o]) throw lookup_error("set '" + name_ + "': reorder index list is not a permutation");
    seen_[o] = 1;
  }
  for (auto& c : columns_) c->permute(order);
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

namespace {
template <class T>
void put(std::ostream& os, const T& v) {
  put_binary(os, v);
}
template <class T>
T get_value(std::istream& is) {
  return take_binary<T>(is);
}
void put_string(std::ostream& os, const std::string& s) { put_binary_string(os, s); }
std::string get_string(std::istream& is) { return take_binary_string(is, "checkpoint"); }
}  // namespace

void particle_store::save(std::ostream& os) const {
  put_string(os, name_);
  put<std::uint64_t>(os, size_);
  put<std::uint64_t>(os, epoch_);
  put<std::uint64_t>(os, next_id_);
  put<std::uint64_t>(os, columns_.size());
  for (const auto& c : columns_) {
    put_string(os, c->name());
    put<std::uint64_t>(os, c->element_size());
    c->write(os);
  }
}

void particle_store::load(std::istream& is) {
  const auto name = get_string(is);
  if (name != name_) throw lookup_error("checkpoint: expected set '" + name_ + "', found '" + name + "'");
  const auto n = get_value<std::uint64_t>(is);
  const auto epoch = get_value<std::uint64_t>(is);
  const auto next = get_value<std::uint64_t>(is);
  const auto ncols = get_value<std::uint64_t>(is);
  if (!is) throw lookup_error("checkpoint: truncated header of set '" + name_ + "'");
  for (std::uint64_t k = 0; k < ncols; ++k) {
    const auto cname = get_string(is);
    const auto esize = get_value<std::uint64_t>(is);
    auto* c = find(cname);
    if (!c)
      throw lookup_error("checkpoint: set '" + name_ + "' has no column '" + cname +
                         "' (a plug-in or build that wrote it is missing)");
    if (c->element_size() != esize)
      throw lookup_error("checkpoint: column '" + name_ + "/" + cname + "' has another element size (a float/double build mismatch?)");
    c->read(is, n);
    if (!is) throw lookup_error("checkpoint: truncated column '" + name_ + "/" + cname + "'");
  }
  for (auto& c : columns_)
    if (c->size() != n) throw lookup_error("checkpoint: column '" + name_ + "/" + c->name() + "' missing from the file");
  size_ = n;
  next_id_ = next;
  row_of_id_.assign(next_id_, std::numeric_limits<std::uint32_t>::max());
  rebuild_reverse_map();
  epoch_ = epoch;
}

}  // namespace swsph::engine
