#pragma once
/// \file access.hpp
/// What a system reads and writes, declared once. Keys are "set/column" for particle columns and plain
/// names ("neighbours/fluid_fluid", "dt") for resources. The pipeline derives its edges from these
/// declarations; the step context refuses any access that is not declared.

#include <string>
#include <string_view>
#include <vector>

#include "engine/component.hpp"

namespace swsph::engine {

/// Read or write.
enum class access_mode { read, write };

/// One declared access.
struct access_entry {
  std::string key;   ///< "set/column" or resource name
  access_mode mode;  ///< read or write (write implies read)
};

/// Key of a particle column in an access declaration.
inline std::string column_key(std::string_view set, std::string_view column) {
  return std::string(set) + "/" + std::string(column);
}

/// The declaration a system fills in `declare`.
class access {
 public:
  /// Reads component C of particle set `set`.
  template <component_tag C>
  access& read(std::string_view set) {
    return add(column_key(set, C::label), access_mode::read);
  }
  /// Writes component C of particle set `set`.
  template <component_tag C>
  access& write(std::string_view set) {
    return add(column_key(set, C::label), access_mode::write);
  }
  /// Reads a runtime-named column.
  access& read_column(std::string_view set, std::string_view column) {
    return add(column_key(set, column), access_mode::read);
  }
  /// Writes a runtime-named column.
  access& write_column(std::string_view set, std::string_view column) {
    return add(column_key(set, column), access_mode::write);
  }
  /// Reads a resource (neighbour list, dt, ...).
  access& read_resource(std::string_view name) { return add(std::string(name), access_mode::read); }
  /// Writes a resource.
  access& write_resource(std::string_view name) { return add(std::string(name), access_mode::write); }
  /// Adds, removes or reorders particles of `set`: the system becomes a barrier and may touch every column.
  access& structural(std::string_view set) {
    structural_sets_.emplace_back(set);
    return *this;
  }
  /// Structural on `set` only to append halo rows, copies of other ranks' rows (engine/halo_exchange.hpp,
  /// extend_halo): a barrier as with structural(), but the rows already there change only in the columns it
  /// declares written (a halo refresh after it sends those: engine::limit_halo_refreshes).
  access& appends_halo(std::string_view set) {
    halo_append_sets_.emplace_back(set);
    return structural(set);
  }
  /// Whether the system is structural on `set` only through appends_halo.
  bool only_appends_halo(std::string_view set) const {
    for (const auto& s : halo_append_sets_)
      if (s == set) return true;
    return false;
  }

  /// All declared entries (a key appears once; write wins over read).
  const std::vector<access_entry>& entries() const { return entries_; }
  /// Sets this system changes structurally.
  const std::vector<std::string>& structural_sets() const { return structural_sets_; }
  /// Whether the system is a barrier.
  bool is_structural() const { return !structural_sets_.empty(); }
  /// Whether reading `key` is allowed (declared read or write, or structural on its set).
  bool may_read(std::string_view key) const;
  /// Whether writing `key` is allowed (declared write, or structural on its set).
  bool may_write(std::string_view key) const;

 private:
  access& add(std::string key, access_mode mode);
  bool structural_covers(std::string_view key) const;
  std::vector<access_entry> entries_;
  std::vector<std::string> structural_sets_;
  std::vector<std::string> halo_append_sets_;
};

}  // namespace swsph::engine
