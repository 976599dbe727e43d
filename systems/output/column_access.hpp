#pragma once
/// \file column_access.hpp
/// Typed read access to a particle store's columns by name, shared by the particle writers (VTU, CSV):
/// which element type a column holds, and a visit that hands a column to a generic writer as a span of its
/// element type. Also the per-particle values computed for output only (derived columns, e.g. the particle
/// area m/ρ), which the writers take beside the store and find by name like its columns.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "components/shallow_water.hpp"
#include "engine/error.hpp"
#include "engine/particle_store.hpp"
#include "engine/real.hpp"

namespace swsph::systems {

/// The element types the particle writers know, probed in this order.
enum class column_kind { f64, f32, i32, u32, i64, u64, u8, mat2, unsupported };

/// Values computed for output only, one per row of the store they go with.
struct derived_column {
  std::string name;              ///< how files and [output] columns name it
  std::span<const real> values;  ///< one per particle
};

/// Read-only typed view of a column; throws engine::lookup_error if absent or of another type. The store
/// has only a non-const runtime-named accessor; nothing is modified through it.
template <class T>
std::span<const T> column_view(const engine::particle_store& store, const std::string& name) {
  return const_cast<engine::particle_store&>(store).column_data<T>(name);
}

/// Element type of the existing column `name`.
column_kind column_kind_of(const engine::particle_store& store, const std::string& name);

/// Calls `f(std::span<const T>)` with the column `name` as a span of its element type (T one of double,
/// float, int32, uint32, int64, uint64, uint8 or components::matrix2); false, without calling, for a column
/// of another type.
template <class F>
bool visit_column(const engine::particle_store& store, const std::string& name, F&& f) {
  switch (column_kind_of(store, name)) {
    case column_kind::f64:
      f(column_view<double>(store, name));
      return true;
    case column_kind::f32:
      f(column_view<float>(store, name));
      return true;
    case column_kind::i32:
      f(column_view<std::int32_t>(store, name));
      return true;
    case column_kind::i64:
      f(column_view<std::int64_t>(store, name));
      return true;
    case column_kind::u32:
      f(column_view<std::uint32_t>(store, name));
      return true;
    case column_kind::u64:
      f(column_view<std::uint64_t>(store, name));
      return true;
    case column_kind::u8:
      f(column_view<std::uint8_t>(store, name));
      return true;
    case column_kind::mat2:
      f(column_view<components::matrix2>(store, name));
      return true;
    case column_kind::unsupported:
      return false;
  }
  return false;
}

/// The columns of `store` whose element type the writers can write, in registration order, then the
/// derived columns (what an empty column list writes).
std::vector<std::string> writable_columns(const engine::particle_store& store,
                                          std::span<const derived_column> derived = {});

/// The derived column called `name`, or nullptr.
const derived_column* find_derived(std::span<const derived_column> derived, const std::string& name);

/// One column a particle writer writes: a derived column, or (derived == nullptr) a column of the store.
struct output_column {
  std::string name;                      ///< the column's name
  const derived_column* derived = nullptr;  ///< its values, if derived
};

/// The columns a particle writer writes, in order and each once: `columns`, or every writable column if it is
/// empty. Throws std::invalid_argument for a derived column without one value per row of `store`, and
/// engine::input_error for a name that is neither derived nor in the store, listing `offered`; `writer` names
/// the writer and `path` its file in the messages.
std::vector<output_column> resolve_output_columns(const engine::particle_store& store,
                                                  const std::vector<std::string>& columns,
                                                  std::span<const derived_column> derived, const std::string& writer,
                                                  const std::string& path, const std::vector<std::string>& offered);

/// "a, b, c", for error messages.
std::string join_names(const std::vector<std::string>& names);

}  // namespace swsph::systems
