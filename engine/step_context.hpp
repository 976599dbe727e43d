#pragma once
/// \file step_context.hpp
/// What a running system sees: the columns and resources it declared (checked), the backend-neutral
/// parallel executor, the command buffer and the clock. Any undeclared access throws access_error naming the
/// system and the key, so a missing declaration (and so a missing graph edge) cannot go unnoticed.

#include <span>
#include <string>
#include <vector>

#include "engine/access.hpp"
#include "engine/observer.hpp"
#include "engine/parallel.hpp"
#include "engine/system.hpp"
#include "engine/world.hpp"

namespace swsph::engine {

/// Per-run view handed to system::run.
class step_context {
 public:
  /// Context for node `node` running `sys` with declaration `acc`.
  step_context(world& w, parallel& par, const access& acc, const system& sys, std::size_t node,
               const std::vector<observer*>* observers)
      : world_(w), par_(par), access_(acc), system_(sys), node_(node), observers_(observers) {}

  /// Read-only column of component C in `set`.
  template <component_tag C>
  std::span<const typename C::type> read(std::string_view set) {
    check_read(column_key(set, C::label));
    return world_.set(set).template get<C>();
  }
  /// Writable column of component C in `set`.
  template <component_tag C>
  std::span<typename C::type> write(std::string_view set) {
    check_write(column_key(set, C::label));
    return world_.set(set).template get<C>();
  }
  /// Read-only runtime-named column.
  template <class T>
  std::span<const T> read_column(std::string_view set, std::string_view column) {
    check_read(column_key(set, column));
    return world_.set(set).template column_data<T>(column);
  }
  /// Writable runtime-named column.
  template <class T>
  std::span<T> write_column(std::string_view set, std::string_view column) {
    check_write(column_key(set, column));
    return world_.set(set).template column_data<T>(column);
  }
  /// Read-only resource.
  template <class T>
  const T& read_resource(std::string_view name) {
    check_read(std::string(name));
    return world_.template get<T>(name);
  }
  /// Writable resource.
  template <class T>
  T& write_resource(std::string_view name) {
    check_write(std::string(name));
    return world_.template get<T>(name);
  }
  /// Row of a particle id (needs a declared read of `set/particle_id`); throws lookup_error if not alive.
  std::size_t row_of(std::string_view set, particle_id_t id) {
    check_read(column_key(set, particle_id::label));
    return world_.set(set).index_of(id);
  }
  /// Whether a particle id is alive in `set` (needs a declared read of `set/particle_id`).
  bool has_row(std::string_view set, particle_id_t id) {
    check_read(column_key(set, particle_id::label));
    return world_.set(set).contains(id);
  }
  /// Whole store, for structural systems that declared `structural(set)`.
  particle_store& structural(std::string_view set);
  /// Applies the command buffer (structural systems only); returns (created, deleted).
  std::pair<std::size_t, std::size_t> apply_commands();
  /// Number of particles in a set (always allowed: sizes only change at barriers).
  std::size_t size(std::string_view set) { return world_.has_set(set) ? world_.set(set).size() : 0; }
  /// Rows of a set this rank computes: its own, before the halo copies of a distributed run (= size() on one
  /// rank). Pair passes loop over these and read every row as a neighbour.
  std::size_t owned(std::string_view set) { return world_.has_set(set) ? world_.set(set).owned() : 0; }
  /// The id a set issues next (always allowed: ids are only issued at barriers); lets a system number the
  /// particles it asks the command buffer to create.
  particle_id_t next_id(std::string_view set) { return world_.set(set).next_id(); }
  /// Structural epoch of a set (always allowed: it only changes at barriers); lets systems cache per-set data.
  std::uint64_t epoch(std::string_view set) { return world_.set(set).epoch(); }
  /// Whether a set exists.
  bool has_set(std::string_view set) const { return world_.has_set(set); }
  /// Whether a set exists and has the column `column` (always allowed: columns are registered at set-up, so a
  /// system may write an optional column, such as an output-only one, only where it is stored).
  bool has_column(std::string_view set, std::string_view column) const {
    return world_.has_set(set) && world_.set(set).has(column);
  }
  /// Whether a resource exists.
  bool has_resource(std::string_view name) const { return world_.has(name); }

  /// The backend-neutral executor.
  parallel& par() { return par_; }
  /// Deferred creation/deletion.
  command_buffer& commands() { return world_.commands(); }
  /// The clock (read: every system may know the time; only the time-step and integration systems write it
  /// through their declared "clock" resource).
  const sim_clock& clock() const { return world_.clock(); }
  /// Writable clock (declare write_resource("clock")).
  sim_clock& write_clock() {
    check_write("clock");
    return world_.clock();
  }
  /// Reports a counter (e.g. Newton iterations) to the observers.
  void report(std::string_view name, double value) {
    if (observers_)
      for (auto* o : *observers_) o->on_counter(node_, name, value);
  }
  /// Name of the running system.
  std::string system_name() const { return system_.name(); }

 private:
  void check_read(const std::string& key) const;
  void check_write(const std::string& key) const;
  world& world_;
  parallel& par_;
  const access& access_;
  const system& system_;
  std::size_t node_;
  const std::vector<observer*>* observers_;
};

}  // namespace swsph::engine
