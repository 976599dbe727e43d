/// \file pipeline_recipe.cpp
/// Editing a recipe and building a pipeline from it.

#include "engine/pipeline_recipe.hpp"

#include "engine/error.hpp"

namespace swsph::engine {

std::size_t pipeline_recipe::index_of(const std::string& system) const {
  for (std::size_t k = 0; k < entries_.size(); ++k)
    if (entries_[k].system == system) return k;
  std::string known;
  for (const auto& e : entries_) known += (known.empty() ? "" : ", ") + e.system;
  throw pipeline_error("pipeline recipe: no system '" + system + "' (recipe: " + known + ")");
}

bool pipeline_recipe::contains(const std::string& system) const {
  for (const auto& e : entries_)
    if (e.system == system) return true;
  return false;
}

recipe_entry& pipeline_recipe::at(const std::string& system) { return entries_[index_of(system)]; }

void pipeline_recipe::add(recipe_entry e) { entries_.push_back(std::move(e)); }

void pipeline_recipe::insert_after(const std::string& system, recipe_entry e) {
  const auto k = index_of(system);
  entries_.insert(entries_.begin() + static_cast<std::ptrdiff_t>(k + 1), std::move(e));
}

void pipeline_recipe::remove(const std::string& system) {
  entries_.erase(entries_.begin() + static_cast<std::ptrdiff_t>(index_of(system)));
}

std::vector<std::string> pipeline_recipe::names() const {
  std::vector<std::string> out;
  for (const auto& e : entries_) out.push_back(e.system);
  return out;
}

pipeline pipeline_recipe::build(const system_registry& registry) const {
  pipeline p;
  for (const auto& e : entries_) p.add(registry.find(e.system).make(e.params));
  p.build();
  return p;
}

}  // namespace swsph::engine
