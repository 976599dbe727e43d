/// \file particle_csv.cpp
/// Particle tables in CSV.

#include "systems/output/particle_csv.hpp"

#include <charconv>
#include <functional>
#include <ostream>
#include <set>
#include <type_traits>

#include "components/particle.hpp"
#include "engine/error.hpp"
#include "systems/output/atomic_file.hpp"

namespace swsph::systems {

namespace {

/// Appends the shortest round-trip text of `v` (to_chars: exact for floating point and integers).
template <class T>
void put_number(std::string& line, T v) {
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  line.append(buf, r.ptr);
}

/// One column of the table: its header cells and a writer of row i's cells (each cell preceded by ',').
struct csv_column {
  std::vector<std::string> header;
  std::function<void(std::string&, std::size_t)> cells;
};

template <class T>
csv_column scalar_column(const std::string& name, std::span<const T> v) {
  return {{name}, [v](std::string& line, std::size_t i) {
            line += ',';
            if constexpr (std::is_same_v<T, std::uint8_t>)
              put_number(line, static_cast<unsigned>(v[i]));
            else
              put_number(line, v[i]);
          }};
}

}  // namespace

void write_particles_csv(const std::string& path, const engine::particle_store& store,
                         const std::vector<std::string>& columns, std::span<const derived_column> derived) {
  const std::size_t n = store.size();
  const std::string px(components::position_x::label), py(components::position_y::label);
  if (!store.has(px))
    throw engine::input_error("particle CSV '" + path + "': set '" + store.name() + "' has no column '" + px +
                              "'");
  std::vector<csv_column> table;
  table.push_back(scalar_column("x", column_view<real>(store, px)));
  if (store.has(py)) table.push_back(scalar_column("y", column_view<real>(store, py)));
  for (const auto& [name, d] : resolve_output_columns(store, columns, derived, "particle CSV", path,
                                                     writable_columns(store, derived))) {
    if (d) {
      table.push_back(scalar_column(name, d->values));
      continue;
    }
    const bool known = visit_column(store, name, [&](auto v) {
      using T = std::remove_const_t<typename decltype(v)::element_type>;
      if constexpr (std::is_same_v<T, components::matrix2>) {
        table.push_back(
            {{name + "_xx", name + "_xy", name + "_yx", name + "_yy"}, [v](std::string& line, std::size_t i) {
               for (int r = 0; r < 2; ++r)
                 for (int c = 0; c < 2; ++c) {
                   line += ',';
                   put_number(line, v[i](r, c));
                 }
             }});
      } else {
        table.push_back(scalar_column(name, v));
      }
    });
    if (!known)
      throw engine::input_error("particle CSV '" + path + "': column '" + name + "' of set '" + store.name() +
                                "' has an element type the writer cannot write (writable columns: " +
                                join_names(writable_columns(store, derived)) + ")");
  }
  write_file_atomically(path, [&](std::ostream& os) {
    std::string line;
    for (const auto& c : table)
      for (const auto& h : c.header) line += (line.empty() ? "" : ",") + h;
    os << line << '\n';
    for (std::size_t i = 0; i < n; ++i) {
      line.clear();
      for (const auto& c : table) c.cells(line, i);
      os.write(line.data() + 1, static_cast<std::streamsize>(line.size() - 1));  // without the first ','
      os << '\n';
    }
  });
}

}  // namespace swsph::systems
