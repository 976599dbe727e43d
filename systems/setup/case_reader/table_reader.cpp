/// \file table_reader.cpp
/// The typed readers shared by the table readers, and `--set` overrides.

#include "systems/setup/case_reader/table_reader.hpp"

#include <filesystem>

namespace swsph::systems::case_reader {

/// Reads the numbers of a surface specification: a number or an array of `want` numbers.
std::vector<double> read_surface(table_reader& t, const toml::table& tab, std::size_t want) {
  t.mark("surface");
  auto* node = tab.get("surface");
  if (!node) return {};
  if (auto d = node->value<double>()) {
    if (!std::isfinite(*d)) t.fail("surface", "a finite surface elevation");
    return {*d};
  }
  auto v = t.numbers("surface", want);
  return *v;
}

bool read_bool(table_reader& t, const toml::table& tab, const std::string& k, bool fallback) {
  t.mark(k);
  auto* node = tab.get(k);
  if (!node) return fallback;
  auto b = node->value_exact<bool>();
  if (!b) t.fail(k, "true or false, got " + table_reader::type_name(*node));
  return *b;
}

int read_count(table_reader& t, const std::string& k, int fallback, int min) {
  auto v = t.integer(k, "an integer >= " + std::to_string(min));
  if (!v) return fallback;
  const std::int64_t max = 1'000'000'000;
  if (*v < min || *v > max)
    t.fail(k, "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "], got " + std::to_string(*v));
  return static_cast<int>(*v);
}

double read_nonneg(table_reader& t, const std::string& k, double fallback) {
  auto v = t.number(k, "a number >= 0");
  if (!v) return fallback;
  if (*v < 0) t.fail(k, "a number >= 0, got " + table_reader::fmt(*v));
  return *v;
}

std::string read_data_file(table_reader& t, const std::string& case_path, const std::string& k, const std::string& what) {
  namespace fs = std::filesystem;
  auto f = t.text(k);
  if (!f) t.fail(k, what + " file name (the key is missing)");
  const std::string file = (fs::path(case_path).parent_path() / *f).string();
  std::error_code ec;
  if (!fs::exists(file, ec)) t.fail(k, "an existing file, but '" + file + "' does not exist");
  return file;
}

std::pair<double, double> read_point(table_reader& t, const std::string& k) {
  auto v = t.numbers(k, 2);
  if (!v) t.fail(k, "an array [x, y] (the key is missing)");
  return {(*v)[0], (*v)[1]};
}

/// A snake_case name (a-z, 0-9, _), as gauges, probes and plug-ins are named.
bool snake_case(const std::string& s) {
  return !s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") == std::string::npos;
}

/// An array of strings (`what` names its elements in messages).
std::vector<std::string> read_strings(table_reader& t, const toml::table& tab, const std::string& k,
                                      const std::string& what) {
  t.mark(k);
  std::vector<std::string> out;
  auto* node = tab.get(k);
  if (!node) return out;
  auto* arr = node->as_array();
  if (!arr) t.fail(k, "an array of " + what + " (strings), got " + table_reader::type_name(*node));
  for (const auto& e : *arr) {
    auto s = e.value_exact<std::string>();
    if (!s) t.fail(k, "an array of " + what + " (strings)");
    out.push_back(*s);
  }
  return out;
}

/// Applies one "a.b.c=value" override to the parsed document.
void apply_override(toml::table& root, const std::string& file, const std::string& ov) {
  const auto eq = ov.find('=');
  if (eq == std::string::npos || eq == 0)
    throw input_error("--set '" + ov + "': expected table.key=value");
  const std::string path = ov.substr(0, eq), text = ov.substr(eq + 1);
  toml::table* table = &root;
  std::size_t start = 0;
  for (;;) {
    const auto dot = path.find('.', start);
    if (dot == std::string::npos) break;
    std::string part = path.substr(start, dot - start);
    // "fluid[1]" addresses one table of an array of tables; "fluid" alone means every one of them is not
    // supported (ambiguous): the index is required there.
    std::optional<std::size_t> index;
    if (const auto lb = part.find('['); lb != std::string::npos && part.back() == ']') {
      const std::string num = part.substr(lb + 1, part.size() - lb - 2);
      if (num.empty() || num.find_first_not_of("0123456789") != std::string::npos)
        throw input_error("--set '" + ov + "': bad index in '" + part + "'");
      index = std::stoul(num);
      part = part.substr(0, lb);
    }
    auto* sub = table->get(part);
    if (!sub) {
      if (index) throw input_error(file + ": --set '" + ov + "': there is no [[" + part + "]] table");
      table->insert(part, toml::table{});
      sub = table->get(part);
    }
    if (index) {
      auto* arr = sub->as_array();
      if (!arr || !arr->is_array_of_tables() || *index >= arr->size())
        throw input_error(file + ": --set '" + ov + "': no table " + part + "[" + std::to_string(*index) + "]");
      sub = arr->get(*index);
    }
    if (!sub->is_table())
      throw input_error(file + ": --set '" + ov + "': '" + part + "' is not a table (use " + part +
                        "[N] for one of several [[" + part + "]] tables)");
    table = sub->as_table();
    start = dot + 1;
  }
  const std::string leaf = path.substr(start);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + text);
  } catch (const toml::parse_error&) {
    parsed.insert("v", text);  // not TOML: a bare string such as lax_friedrichs
  }
  table->insert_or_assign(leaf, *parsed.get("v"));
}

}  // namespace swsph::systems::case_reader
