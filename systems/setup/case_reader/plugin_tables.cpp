/// \file plugin_tables.cpp
/// `plugins = [...]` and the [plugin.<name>] tables.

#include "systems/setup/case_reader/tables.hpp"

namespace swsph::systems::case_reader {

/// `plugins = [...]` and the [plugin.<name>] tables: names are snake_case and unique, every table belongs to
/// an enabled plug-in, and values become parameters (which keys each plug-in accepts is checked later,
/// against the registry).
void read_plugins(table_reader& top, const toml::table& root, const std::string& path, case_config& c) {
  c.plugins = read_strings(top, root, "plugins", "plug-in names");
  for (std::size_t k = 0; k < c.plugins.size(); ++k) {
    const auto& name = c.plugins[k];
    if (!snake_case(name)) top.fail("plugins", "snake_case plug-in names (a-z, 0-9, _), got '" + name + "'");
    for (std::size_t j = 0; j < k; ++j)
      if (c.plugins[j] == name) top.fail("plugins", "each plug-in once, but '" + name + "' is listed twice");
    c.plugin_parameters[name].set_source(path, "plugin." + name + ".");
  }
  top.mark("plugin");
  auto* node = root.get("plugin");
  if (!node) return;
  auto* tab = node->as_table();
  if (!tab) top.fail("plugin", "[plugin.<name>] tables");
  for (const auto& [key, sub] : *tab) {
    const std::string name(key.str());
    const std::string where = path + ": key 'plugin." + name + "'";
    auto* pt = sub.as_table();
    if (!pt) throw input_error(where + ": expected a table [plugin." + name + "]");
    auto it = c.plugin_parameters.find(name);
    if (it == c.plugin_parameters.end())
      throw input_error(where + ": plug-in '" + name + "' is not enabled (add it to plugins = [...])");
    auto& p = it->second;
    for (const auto& [vkey, v] : *pt) {
      const std::string k(vkey.str());
      if (auto b = v.value_exact<bool>()) {
        p.set(k, *b);
      } else if (auto i = v.value_exact<std::int64_t>()) {
        p.set(k, *i);
      } else if (auto d = v.value_exact<double>()) {
        if (!std::isfinite(*d)) p.fail(k, "a finite number");
        p.set(k, *d);
      } else if (auto s = v.value_exact<std::string>()) {
        p.set(k, *s);
      } else if (auto* arr = v.as_array()) {
        std::vector<double> nums;
        for (const auto& e : *arr) {
          auto x = e.value<double>();
          if (!x || !std::isfinite(*x)) p.fail(k, "an array of finite numbers");
          nums.push_back(*x);
        }
        p.set(k, std::move(nums));
      } else {
        p.fail(k, "true or false, a number, a string or an array of numbers, got " + table_reader::type_name(v));
      }
    }
  }
}

}  // namespace swsph::systems::case_reader
