/// \file column_access.cpp
/// Column type probing for the particle writers.

#include "systems/output/column_access.hpp"

#include <set>
#include <stdexcept>

namespace swsph::systems {

namespace {

/// Whether the existing column `name` holds elements of type T (the store has no public type query, so
/// this asks for the typed column and reports a type mismatch as false).
template <class T>
bool column_is(const engine::particle_store& store, const std::string& name) {
  try {
    column_view<T>(store, name);
    return true;
  } catch (const engine::lookup_error&) {
    return false;
  }
}

}  // namespace

column_kind column_kind_of(const engine::particle_store& store, const std::string& name) {
  if (column_is<double>(store, name)) return column_kind::f64;
  if (column_is<float>(store, name)) return column_kind::f32;
  if (column_is<std::int32_t>(store, name)) return column_kind::i32;
  if (column_is<std::uint32_t>(store, name)) return column_kind::u32;
  if (column_is<std::int64_t>(store, name)) return column_kind::i64;
  if (column_is<std::uint64_t>(store, name)) return column_kind::u64;
  if (column_is<std::uint8_t>(store, name)) return column_kind::u8;
  if (column_is<components::matrix2>(store, name)) return column_kind::mat2;
  return column_kind::unsupported;
}

std::vector<std::string> writable_columns(const engine::particle_store& store,
                                          std::span<const derived_column> derived) {
  std::vector<std::string> r;
  for (const auto& c : store.column_names())
    if (column_kind_of(store, c) != column_kind::unsupported) r.push_back(c);
  for (const auto& d : derived) r.push_back(d.name);
  return r;
}

const derived_column* find_derived(std::span<const derived_column> derived, const std::string& name) {
  for (const auto& d : derived)
    if (d.name == name) return &d;
  return nullptr;
}

std::vector<output_column> resolve_output_columns(const engine::particle_store& store,
                                                  const std::vector<std::string>& columns,
                                                  std::span<const derived_column> derived, const std::string& writer,
                                                  const std::string& path, const std::vector<std::string>& offered) {
  std::vector<output_column> out;
  std::set<std::string> seen;
  for (const auto& name : columns.empty() ? writable_columns(store, derived) : columns) {
    if (!seen.insert(name).second) continue;
    if (const auto* d = find_derived(derived, name)) {
      if (d->values.size() != store.size())
        throw std::invalid_argument(writer + ": derived column '" + name + "' has " +
                                    std::to_string(d->values.size()) + " values for " +
                                    std::to_string(store.size()) + " particles");
      out.push_back({name, d});
      continue;
    }
    if (!store.has(name))
      throw engine::input_error(writer + " '" + path + "': set '" + store.name() + "' has no column '" + name +
                                "' (columns: " + join_names(offered) + ")");
    out.push_back({name, nullptr});
  }
  return out;
}

std::string join_names(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& c : names) s += (s.empty() ? "" : ", ") + c;
  return s;
}

}  // namespace swsph::systems
