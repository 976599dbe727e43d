/// \file system_registry.cpp
/// Named system factories and their parameters.

#include "engine/system_registry.hpp"

#include "engine/error.hpp"

namespace swsph::engine {

double parameters::number(const std::string& key, double fallback) const {
  auto it = values_.find(key);
  if (it == values_.end()) return fallback;
  if (auto* d = std::get_if<double>(&it->second)) return *d;
  if (auto* i = std::get_if<std::int64_t>(&it->second)) return static_cast<double>(*i);
  throw input_error("parameter '" + key + "' must be a number");
}

std::string parameters::text(const std::string& key, const std::string& fallback) const {
  auto it = values_.find(key);
  if (it == values_.end()) return fallback;
  if (auto* s = std::get_if<std::string>(&it->second)) return *s;
  throw input_error("parameter '" + key + "' must be a string");
}

std::vector<std::string> parameters::keys() const {
  std::vector<std::string> out;
  for (const auto& [k, v] : values_) out.push_back(k);
  return out;
}

void system_registry::add(entry e) {
  if (entries_.count(e.name)) throw pipeline_error("system registry: '" + e.name + "' is registered twice");
  const std::string n = e.name;
  entries_.emplace(n, std::move(e));
}

const system_registry::entry& system_registry::find(const std::string& name) const {
  auto it = entries_.find(name);
  if (it == entries_.end()) {
    std::string known;
    for (const auto& [k, v] : entries_) known += (known.empty() ? "" : ", ") + k;
    throw input_error("unknown system '" + name + "' (registered: " + known + ")");
  }
  return it->second;
}

std::vector<const system_registry::entry*> system_registry::entries() const {
  std::vector<const entry*> out;
  for (const auto& [k, v] : entries_) out.push_back(&v);
  return out;
}

}  // namespace swsph::engine
