#pragma once
/// \file pipeline_recipe.hpp
/// A pipeline as data before it exists: an ordered list of (registry name, parameters). The simulation
/// writes the recipe of a case (solver systems, then every enabled plug-in's systems); a custom app may drop
/// entries, insert new ones or change their parameters before the pipeline is built from it. The pipeline
/// still orders the systems by phase and derives every edge from their declared accesses; the order of the
/// recipe only breaks ties inside a phase (an entry after `leapfrog` in the integrate phase sees the drifted
/// positions, one before it the positions at t^n).

#include <string>
#include <vector>

#include "engine/pipeline.hpp"
#include "engine/system_registry.hpp"

namespace swsph::engine {

/// One system of a recipe.
struct recipe_entry {
  std::string system;  ///< registry name
  parameters params;   ///< handed to the system's factory
};

/// An ordered list of systems to build a pipeline from.
class pipeline_recipe {
 public:
  /// The entries, in order.
  const std::vector<recipe_entry>& entries() const { return entries_; }
  /// Whether an entry builds the system `system`.
  bool contains(const std::string& system) const;
  /// The entry of `system` (to change its parameters); throws pipeline_error listing the recipe.
  recipe_entry& at(const std::string& system);
  /// Appends an entry.
  void add(recipe_entry e);
  /// Inserts `e` right after the entry of `system`; throws pipeline_error if there is none.
  void insert_after(const std::string& system, recipe_entry e);
  /// Removes the entry of `system`; throws pipeline_error if there is none.
  void remove(const std::string& system);
  /// Registry names in order.
  std::vector<std::string> names() const;
  /// Makes every system with its factory and builds the pipeline (input_error for an unknown name).
  pipeline build(const system_registry& registry) const;

 private:
  std::size_t index_of(const std::string& system) const;
  std::vector<recipe_entry> entries_;
};

}  // namespace swsph::engine
