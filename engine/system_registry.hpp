#pragma once
/// \file system_registry.hpp
/// Systems registered by name (LAMMPS styles): the built-in systems and every plug-in's systems, so a case
/// file or a custom app can ask for a system by name. A plug-in exports
/// `void register_plugin(swsph::engine::system_registry&)` and never edits engine files.

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "engine/system.hpp"

namespace swsph::engine {

/// Named parameters handed to a factory (from a case-file table or code); typed getters name the key.
class parameters {
 public:
  /// A parameter value.
  using value = std::variant<bool, std::int64_t, double, std::string>;
  /// Sets a value.
  void set(const std::string& key, value v) { values_[key] = std::move(v); }
  /// Whether a key is present.
  bool has(const std::string& key) const { return values_.count(key) != 0; }
  /// Number (integers accepted); `fallback` if absent; throws input_error on a wrong type.
  double number(const std::string& key, double fallback) const;
  /// String; `fallback` if absent; throws input_error on a wrong type.
  std::string text(const std::string& key, const std::string& fallback) const;
  /// All keys, sorted.
  std::vector<std::string> keys() const;

 private:
  std::map<std::string, value> values_;
};

/// Registry of system factories.
class system_registry {
 public:
  /// Makes a system from parameters.
  using factory = std::function<std::unique_ptr<system>(const parameters&)>;
  /// One registered system.
  struct entry {
    std::string name;         ///< registry name
    std::string description;  ///< one line for `swsph info`
    std::string origin;       ///< "builtin" or the plug-in name
    factory make;             ///< the factory
  };
  /// Registers a system; throws pipeline_error if the name is taken.
  void add(entry e);
  /// The entry of `name`; throws input_error listing the registered names.
  const entry& find(const std::string& name) const;
  /// Whether `name` is registered.
  bool contains(const std::string& name) const { return entries_.count(name) != 0; }
  /// All entries, by name.
  std::vector<const entry*> entries() const;

 private:
  std::map<std::string, entry> entries_;
};

}  // namespace swsph::engine
