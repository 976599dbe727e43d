/// \file system_registry.cpp
/// Named system factories, their parameters and plug-in entries.

#include "engine/system_registry.hpp"

#include <algorithm>

#include "engine/error.hpp"

namespace swsph::engine {

namespace {
/// What a stored value is, for "got ..." in messages.
std::string value_kind_name(const parameters::value& v) {
  switch (v.index()) {
    case 0: return "a boolean";
    case 1: return "an integer";
    case 2: return "a number";
    case 3: return "a string";
    default: return "an array of numbers";
  }
}

/// Whether `v` is acceptable where `kind` is expected.
bool fits(const parameters::value& v, parameter_kind kind) {
  switch (kind) {
    case parameter_kind::boolean: return std::holds_alternative<bool>(v);
    case parameter_kind::integer: return std::holds_alternative<std::int64_t>(v);
    case parameter_kind::number: return std::holds_alternative<double>(v) || std::holds_alternative<std::int64_t>(v);
    case parameter_kind::text: return std::holds_alternative<std::string>(v);
    case parameter_kind::numbers: return std::holds_alternative<std::vector<double>>(v);
  }
  return false;
}

template <class Map>
std::string joined_keys(const Map& m) {
  std::string out;
  for (const auto& [k, v] : m) out += (out.empty() ? "" : ", ") + k;
  return out;
}
}  // namespace

std::string_view parameter_kind_name(parameter_kind k) {
  switch (k) {
    case parameter_kind::boolean: return "true or false";
    case parameter_kind::integer: return "an integer";
    case parameter_kind::number: return "a number";
    case parameter_kind::text: return "a string";
    case parameter_kind::numbers: return "an array of numbers";
  }
  return "?";
}

const parameters::value* parameters::find(const std::string& key) const {
  auto it = values_.find(key);
  return it == values_.end() ? nullptr : &it->second;
}

void parameters::set_source(std::string file, std::string key_prefix) {
  file_ = std::move(file);
  prefix_ = std::move(key_prefix);
}

std::string parameters::describe_key(const std::string& key) const {
  if (file_.empty()) return "parameter '" + prefix_ + key + "'";
  return file_ + ": key '" + prefix_ + key + "'";
}

void parameters::fail(const std::string& key, const std::string& expected) const {
  throw input_error(describe_key(key) + ": expected " + expected);
}

double parameters::number(const std::string& key, double fallback) const {
  const auto* v = find(key);
  if (!v) return fallback;
  if (auto* d = std::get_if<double>(v)) return *d;
  if (auto* i = std::get_if<std::int64_t>(v)) return static_cast<double>(*i);
  fail(key, "a number, got " + value_kind_name(*v));
}

std::int64_t parameters::integer(const std::string& key, std::int64_t fallback) const {
  const auto* v = find(key);
  if (!v) return fallback;
  if (auto* i = std::get_if<std::int64_t>(v)) return *i;
  fail(key, "an integer, got " + value_kind_name(*v));
}

bool parameters::flag(const std::string& key, bool fallback) const {
  const auto* v = find(key);
  if (!v) return fallback;
  if (auto* b = std::get_if<bool>(v)) return *b;
  if (auto* i = std::get_if<std::int64_t>(v)) return *i != 0;
  fail(key, "true or false, got " + value_kind_name(*v));
}

std::string parameters::text(const std::string& key, const std::string& fallback) const {
  const auto* v = find(key);
  if (!v) return fallback;
  if (auto* s = std::get_if<std::string>(v)) return *s;
  fail(key, "a string, got " + value_kind_name(*v));
}

std::vector<double> parameters::numbers(const std::string& key, const std::vector<double>& fallback) const {
  const auto* v = find(key);
  if (!v) return fallback;
  if (auto* a = std::get_if<std::vector<double>>(v)) return *a;
  fail(key, "an array of numbers, got " + value_kind_name(*v));
}

std::vector<std::string> parameters::keys() const {
  std::vector<std::string> out;
  for (const auto& [k, v] : values_) out.push_back(k);
  return out;
}

void plugin_entry::check(const parameters& p) const {
  for (const auto& k : p.keys()) {
    auto it = std::find_if(keys.begin(), keys.end(), [&](const plugin_key& pk) { return pk.name == k; });
    if (it == keys.end()) {
      std::string accepted;
      for (const auto& pk : keys) accepted += (accepted.empty() ? "" : ", ") + pk.name;
      const std::string where = p.source_file().empty() ? "" : p.source_file() + ": ";
      throw input_error(where + "unknown key '" + p.key_prefix() + k + "' (plug-in '" + name + "' accepts " +
                        (accepted.empty() ? "no keys" : accepted) + ")");
    }
    const auto& v = *p.find(k);
    if (!fits(v, it->kind)) p.fail(k, std::string(parameter_kind_name(it->kind)) + ", got " + value_kind_name(v));
  }
}

void system_registry::add(entry e) {
  if (entries_.count(e.name)) throw pipeline_error("system registry: '" + e.name + "' is registered twice");
  const std::string n = e.name;
  entries_.emplace(n, std::move(e));
}

const system_registry::entry& system_registry::find(const std::string& name) const {
  auto it = entries_.find(name);
  if (it == entries_.end())
    throw input_error("unknown system '" + name + "' (registered: " + joined_keys(entries_) + ")");
  return it->second;
}

std::vector<const system_registry::entry*> system_registry::entries() const {
  std::vector<const entry*> out;
  for (const auto& [k, v] : entries_) out.push_back(&v);
  return out;
}

void system_registry::add_plugin(plugin_entry p) {
  if (plugins_.count(p.name)) throw pipeline_error("system registry: plug-in '" + p.name + "' is registered twice");
  for (const auto& s : p.systems)
    if (!contains(s))
      throw pipeline_error("system registry: plug-in '" + p.name + "' lists system '" + s +
                           "', which is not registered (register the plug-in's systems first)");
  const std::string n = p.name;
  plugins_.emplace(n, std::move(p));
}

const plugin_entry& system_registry::find_plugin(const std::string& name) const {
  auto it = plugins_.find(name);
  if (it == plugins_.end())
    throw input_error("unknown plug-in '" + name + "' (available: " +
                      (plugins_.empty() ? std::string("none") : joined_keys(plugins_)) + ")");
  return it->second;
}

std::vector<const plugin_entry*> system_registry::plugins() const {
  std::vector<const plugin_entry*> out;
  for (const auto& [k, v] : plugins_) out.push_back(&v);
  return out;
}

}  // namespace swsph::engine
