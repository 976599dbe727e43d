#pragma once
/// \file particle_store.hpp
/// One particle set (fluid, virtual, open boundary, bed) as structure-of-arrays columns. Every structural
/// operation (append, clone-row, erase, reorder) is applied to *every* registered column at once, typed
/// (component tags) and runtime-named (plug-ins) alike, so no column can fall out of step with the ids.

#include <cstdint>
#include <cstring>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <typeindex>
#include <vector>

#include "engine/checkpoint_io.hpp"
#include "engine/component.hpp"
#include "engine/error.hpp"
#include "engine/parallel.hpp"
#include "engine/real.hpp"

namespace swsph::engine {

/// How a column combines when two particles are merged into one (particle merging, scheme.md §18).
/// The merging system sets position, velocity, mass and smoothing length itself; every other column follows
/// its rule, so a plug-in column merges correctly without the merging system knowing it.
enum class merge_rule {
  keep,           ///< the survivor's value (default; also for non-numeric columns)
  mass_weighted,  ///< (m_a v_a + m_b v_b) / (m_a + m_b): intensive quantities (concentration, temperature)
  sum,            ///< v_a + v_b: extensive quantities carried per particle
};

/// Type-erased column: the operations the store applies to all columns.
class column_base {
 public:
  virtual ~column_base() = default;
  /// Merge rule of the column.
  merge_rule rule = merge_rule::keep;
  /// Row a := merge of rows a and b with weights wa, wb, by `rule` (numeric scalar columns only).
  virtual void merge_rows(std::size_t a, std::size_t b, double wa, double wb) = 0;
  /// Column label (component label or plug-in name).
  virtual const std::string& name() const = 0;
  /// Element type, for checked typed access.
  virtual std::type_index type() const = 0;
  /// Number of rows.
  virtual std::size_t size() const = 0;
  /// Appends `n` value-initialised rows.
  virtual void grow(std::size_t n) = 0;
  /// Appends a copy of row `src`.
  virtual void append_copy(std::size_t src) = 0;
  /// new[k] = old[order[k]] for all k; `order` is a permutation of [0, size).
  virtual void permute(std::span<const std::uint32_t> order) = 0;
  /// The same, gathered into `buffer` (grown to the rows if shorter) in parallel chunks and copied back:
  /// for elements no larger than a real; larger ones (a matrix per row) are permuted in place as above.
  virtual void permute(std::span<const std::uint32_t> order, std::vector<real>& buffer, parallel& par) = 0;
  /// Keeps rows with keep[i] != 0, preserving their order (swap-free compaction).
  virtual void compact(std::span<const std::uint8_t> keep) = 0;
  /// Keeps the first `n` rows (n <= size()).
  virtual void truncate(std::size_t n) = 0;
  /// Bytes held (capacity), for memory reports.
  virtual std::size_t bytes() const = 0;
  /// Size of one element in bytes (checkpoint format check).
  virtual std::size_t element_size() const = 0;
  /// The raw values (checkpoints; the element types are trivially copyable).
  virtual std::string_view raw() const = 0;
  /// Replaces the values by the `n` raw values in `bytes` (n * element_size() bytes, checked by the caller).
  virtual void assign_raw(std::string_view bytes, std::size_t n) = 0;
  /// Appends the raw values of rows `rows`, in that order, to `out`.
  virtual void gather_raw(std::span<const std::uint32_t> rows, std::string& out) const = 0;
  /// Appends `n` rows from raw values (n * element_size() bytes, checked by the caller).
  virtual void append_raw(std::string_view bytes, std::size_t n) = 0;
  /// Overwrites rows `rows` with raw values (rows.size() * element_size() bytes, checked by the caller).
  virtual void scatter_raw(std::span<const std::uint32_t> rows, std::string_view bytes) = 0;
  /// An empty column of the same name, type and merge rule.
  virtual std::unique_ptr<column_base> empty_like() const = 0;
};

/// Typed column (permuted in place).
template <class T>
class column final : public column_base {
 public:
  explicit column(std::string name) : name_(std::move(name)) {}
  std::unique_ptr<column_base> empty_like() const override {
    auto c = std::make_unique<column<T>>(name_);
    c->rule = rule;
    return c;
  }
  const std::string& name() const override { return name_; }
  std::type_index type() const override { return typeid(T); }
  std::size_t size() const override { return values_.size(); }
  void grow(std::size_t n) override { values_.resize(values_.size() + n, zero_value()); }
  void append_copy(std::size_t src) override {
    T v = values_.at(src);
    values_.push_back(v);
  }
  void permute(std::span<const std::uint32_t> order) override {
    // In place, following the permutation's cycles (no second copy of the column: memory per particle is
    // what the benchmark's bytes-per-particle figure counts).
    std::vector<bool> done(values_.size(), false);
    for (std::size_t start = 0; start < order.size(); ++start) {
      if (done[start]) continue;
      T first = values_[start];
      std::size_t j = start;
      for (;;) {
        done[j] = true;
        const std::size_t next = order[j];
        if (next == start) {
          values_[j] = first;
          break;
        }
        values_[j] = values_[next];
        j = next;
      }
    }
  }
  void permute(std::span<const std::uint32_t> order, std::vector<real>& buffer, parallel& par) override {
    if constexpr (sizeof(T) > sizeof(real)) {
      (void)buffer, (void)par;
      permute(order);
    } else {
      // A sequential write of each row from its old place, then one copy back: both passes stream, where
      // the cycles above are a serial chain of scattered reads (2.4 % of the DBDB 0.005 step at 1 thread).
      // In parallel only from 2 × 65536 rows: two fork-joins per column are otherwise more than the work
      // (on DBDB 0.005, 40 k rows, under OpenMP with the cores oversubscribed by other processes each
      // costs a time slice: a sort took up to 0.8 s with chunks of 4096).
      const std::size_t n = values_.size();
      if (buffer.size() < n) buffer.resize(n);
      auto* tmp = reinterpret_cast<unsigned char*>(buffer.data());
      T* v = values_.data();
      par.for_range(n, 65536, [&](std::size_t b, std::size_t e) {
        for (std::size_t k = b; k < e; ++k) std::memcpy(tmp + k * sizeof(T), v + order[k], sizeof(T));
      });
      par.for_range(n, 65536, [&](std::size_t b, std::size_t e) {
        std::memcpy(static_cast<void*>(v + b), tmp + b * sizeof(T), (e - b) * sizeof(T));
      });
    }
  }
  void compact(std::span<const std::uint8_t> keep) override {
    std::size_t w = 0;
    for (std::size_t r = 0; r < values_.size(); ++r)
      if (keep[r]) values_[w++] = values_[r];
    values_.resize(w);
  }
  void truncate(std::size_t n) override { values_.resize(n); }
  std::size_t bytes() const override { return values_.capacity() * sizeof(T); }
  std::size_t element_size() const override { return sizeof(T); }
  void merge_rows(std::size_t a, std::size_t b, double wa, double wb) override {
    if constexpr (std::is_arithmetic_v<T>) {
      if (rule == merge_rule::mass_weighted)
        values_.at(a) = static_cast<T>((wa * static_cast<double>(values_.at(a)) +
                                        wb * static_cast<double>(values_.at(b))) / (wa + wb));
      else if (rule == merge_rule::sum)
        values_.at(a) = static_cast<T>(values_.at(a) + values_.at(b));
    } else {
      (void)a, (void)b, (void)wa, (void)wb;
    }
  }
  std::string_view raw() const override {
    return {reinterpret_cast<const char*>(values_.data()), values_.size() * sizeof(T)};
  }
  void assign_raw(std::string_view bytes, std::size_t n) override {
    values_.resize(n);
    if (n) std::memcpy(static_cast<void*>(values_.data()), bytes.data(), n * sizeof(T));
  }
  void gather_raw(std::span<const std::uint32_t> rows, std::string& out) const override {
    const std::size_t at = out.size();
    out.resize(at + rows.size() * sizeof(T));
    char* dst = out.data() + at;
    for (std::size_t k = 0; k < rows.size(); ++k)
      std::memcpy(dst + k * sizeof(T), static_cast<const void*>(&values_.at(rows[k])), sizeof(T));
  }
  void append_raw(std::string_view bytes, std::size_t n) override {
    const std::size_t at = values_.size();
    values_.resize(at + n);
    if (n) std::memcpy(static_cast<void*>(values_.data() + at), bytes.data(), n * sizeof(T));
  }
  void scatter_raw(std::span<const std::uint32_t> rows, std::string_view bytes) override {
    for (std::size_t k = 0; k < rows.size(); ++k)
      std::memcpy(static_cast<void*>(&values_.at(rows[k])), bytes.data() + k * sizeof(T), sizeof(T));
  }
  /// The values.
  std::vector<T>& values() { return values_; }

 private:
  /// A zero of T: value-initialised, or T::Zero() for Eigen matrices (whose default constructor leaves the
  /// entries uninitialised — new rows must never hold garbage).
  static T zero_value() {
    if constexpr (requires { T::Zero(); }) {
      return T::Zero();
    } else {
      return T{};
    }
  }
  std::string name_;
  std::vector<T> values_;
};

/// Stable id of a particle, kept through reorder, erase and splitting (HOOMD's tag).
using particle_id_t = std::uint64_t;

/// The stable-id component every store has.
struct particle_id {
  using type = particle_id_t;
  static constexpr std::string_view label = "particle_id";
};

/// A particle set: SoA columns, stable ids with a reverse map, and a structural epoch.
class particle_store {
 public:
  /// Creates an empty set named `name` (used in access keys "name/column").
  explicit particle_store(std::string name);

  /// Set name.
  const std::string& name() const { return name_; }
  /// Number of particles.
  std::size_t size() const { return size_; }
  /// Bumped by every structural change (append, clone, erase, reorder).
  std::uint64_t epoch() const { return epoch_; }
  /// Rows 0 .. owned()-1 are this rank's own particles; the rows after them are a distributed run's halo:
  /// copies of other ranks' particles that pair passes read as neighbours but never compute (size() when
  /// there is no halo, as in every run on one rank).
  std::size_t owned() const { return size_ - halo_rows_; }
  /// Rows at the end that are halo copies.
  std::size_t halo_rows() const { return halo_rows_; }
  /// Marks the last `n` rows as halo copies (the halo exchange, right after appending them). Until
  /// drop_halo(), every other structural change throws std::logic_error: it would mix owned and halo rows.
  void set_halo_rows(std::size_t n);
  /// Removes the halo rows (a structural change; the owned rows are not touched, so it costs the halo rows only).
  void drop_halo();

  /// Registers the column of component C (no-op if present with the same type) and returns it.
  template <component_tag C>
  std::span<typename C::type> add() {
    return add_column<typename C::type>(std::string(C::label));
  }
  /// Registers a runtime-named column of type T (plug-ins) with its merge rule and returns it.
  template <class T>
  std::span<T> add_column(const std::string& name, merge_rule rule = merge_rule::keep) {
    if (auto* c = find(name)) {
      if (c->type() != typeid(T))
        throw lookup_error("set '" + name_ + "': column '" + name + "' already exists with another type");
      c->rule = rule;
      return static_cast<column<T>*>(c)->values();
    }
    auto c = std::make_unique<column<T>>(name);
    c->rule = rule;
    c->grow(size_);
    auto& v = c->values();
    columns_.push_back(std::move(c));
    return v;
  }
  /// Column of component C.
  template <component_tag C>
  std::span<typename C::type> get() {
    return column_data<typename C::type>(C::label);
  }
  /// Column of component C (read-only).
  template <component_tag C>
  std::span<const typename C::type> get() const {
    return const_cast<particle_store*>(this)->column_data<typename C::type>(C::label);
  }
  /// Runtime-named column; throws lookup_error naming the set and column if absent or mistyped.
  template <class T>
  std::span<T> column_data(std::string_view name) {
    auto* c = find(name);
    if (!c) throw lookup_error("set '" + name_ + "' has no column '" + std::string(name) + "'");
    if (c->type() != typeid(T))
      throw lookup_error("set '" + name_ + "': column '" + std::string(name) + "' has another type");
    return static_cast<column<T>*>(c)->values();
  }
  /// Whether a column of that label exists.
  bool has(std::string_view name) const { return const_cast<particle_store*>(this)->find(name) != nullptr; }
  /// Merge rule of a column (lookup_error if absent).
  merge_rule rule_of(std::string_view name) const;
  /// Row a := the merge of rows a and b (weights wa, wb: the masses) in every column by its rule; the
  /// caller then erases b and sets the columns it owns (position, velocity, mass, h) itself.
  void merge_rows(std::size_t a, std::size_t b, double wa, double wb);
  /// A store of the same name with the same columns (names, types, merge rules, order) and no rows: where
  /// rows packed from this one can be unpacked (a rank gathering every rank's rows for output).
  particle_store empty_copy() const;
  /// Labels of all columns, in registration order.
  std::vector<std::string> column_names() const;
  /// Bytes held by all columns and the id map.
  std::size_t bytes() const;

  /// Appends `n` value-initialised particles with fresh ids; returns the index of the first.
  std::size_t append(std::size_t n);
  /// Appends a copy of particle `src` (every column) with a fresh id; returns its index.
  std::size_t clone_row(std::size_t src);
  /// Removes particles with keep[i] == 0, keeping the order of the rest.
  void erase(std::span<const std::uint8_t> keep);
  /// Reorders every column: new row k holds old row order[k]. Throws if `order` is not a permutation.
  void reorder(std::span<const std::uint32_t> order);
  /// The same, each column through `buffer` in parallel (column_base::permute; cell_sort hands it a work
  /// vector of the pool, engine/scratch.hpp, whose capacity the neighbour search's copies left there).
  void reorder(std::span<const std::uint32_t> order, std::vector<real>& buffer, parallel& par);

  /// Stable ids, one per row.
  std::span<const particle_id_t> ids() const;
  /// Row of a particle id; throws lookup_error for an unknown or erased id.
  std::size_t index_of(particle_id_t id) const;
  /// Whether the id is alive in this set.
  bool contains(particle_id_t id) const;
  /// One past the largest id ever issued.
  particle_id_t next_id() const { return next_id_; }

  /// Packs rows `rows` (every column, the ids included, in that order) for a store with the same columns on
  /// another rank: a column directory (names, element sizes) and then each column's values.
  std::string pack_rows(std::span<const std::uint32_t> rows) const;
  /// Packs rows `rows` as pack_rows does, but only the ids and the columns named in `only` (in the set's column
  /// order): for refresh_rows on a rank whose copies of the other columns are still current. Throws lookup_error
  /// for a name that is not a column of the set.
  std::string pack_rows(std::span<const std::uint32_t> rows, std::span<const std::string> only) const;
  /// Appends the rows packed by pack_rows, keeping their ids (migration and halo copies between ranks);
  /// returns the index of the first. The next id becomes at least one past the largest id received. Throws
  /// lookup_error naming the set if the columns differ or an id is already alive here.
  std::size_t unpack_rows(std::string_view bytes);
  /// Appends rows packed by pack_rows as more halo rows, after those here (a halo grown within a step:
  /// engine/halo_exchange.hpp, extend_halo); the owned rows and the halo rows before keep their rows. Returns
  /// the index of the first; throws as unpack_rows.
  std::size_t unpack_halo_rows(std::string_view bytes);
  /// Overwrites the rows holding the packed particles' ids with their packed values (fresh halo values), in
  /// the columns packed (every column, or the ids and those of pack_rows' `only`); throws lookup_error if an id
  /// is not alive here, the ids are not packed, or a packed column is not one of this set's (or out of its
  /// order). Not a structural change.
  void refresh_rows(std::string_view bytes);
  /// Makes the next id issued at least `id` (ids stay globally unique when several ranks create particles).
  void reserve_ids_below(particle_id_t id);

  /// Bytes one particle takes: one element of every registered column plus its id-map entry (memory
  /// estimates before a set is filled).
  std::size_t row_bytes() const;

  /// Writes the whole set for a checkpoint: section `set/NAME` (size, epoch, next id, the column directory of
  /// names and element sizes), then one section `set/NAME/COLUMN` of raw values per column.
  void save(checkpoint_writer& w) const;
  /// Restores a set written by save() into this store, whose columns must already be registered with the
  /// same names and element sizes. Every size is checked, and the ids must be distinct and below the next id;
  /// anything else is an input_error naming the checkpoint, the set and the column. The epoch is restored
  /// too, so systems that cache by epoch see the same history.
  void load(checkpoint_reader& r);

 private:
  column_base* find(std::string_view name);
  void check_no_halo(const char* what) const;
  void rebuild_reverse_map();
  void reorder_columns(std::span<const std::uint32_t> order, std::vector<real>* buffer, parallel* par);

  std::string name_;
  std::size_t size_ = 0;
  std::uint64_t epoch_ = 0;
  std::size_t halo_rows_ = 0;
  particle_id_t next_id_ = 0;
  std::vector<std::unique_ptr<column_base>> columns_;
  std::vector<std::uint32_t> row_of_id_;  // UINT32_MAX = not alive
};

}  // namespace swsph::engine
