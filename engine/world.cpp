/// \file world.cpp
/// Particle sets and the command buffer's application.

#include "engine/world.hpp"

#include <stdexcept>

namespace swsph::engine {

particle_store& world::add_set(const std::string& name) {
  if (sets_.count(name)) throw lookup_error("particle set '" + name + "' exists already");
  auto& p = sets_[name];
  p = std::make_unique<particle_store>(name);
  return *p;
}

particle_store& world::set(std::string_view name) {
  auto it = sets_.find(name);
  if (it == sets_.end()) throw lookup_error("no particle set '" + std::string(name) + "'");
  return *it->second;
}

bool world::has_set(std::string_view name) const { return sets_.find(name) != sets_.end(); }

std::vector<std::string> world::set_names() const {
  std::vector<std::string> out;
  for (const auto& [k, v] : sets_) out.push_back(k);
  return out;
}

void command_buffer::destroy(const std::string& set, particle_id_t id) {
  std::lock_guard lock(mutex_);
  deletions_.emplace_back(set, id);
}

void command_buffer::spawn(const std::string& set, init_fn init, const particle_id_t* template_id) {
  std::lock_guard lock(mutex_);
  spawns_.push_back({set, std::move(init), template_id != nullptr, template_id ? *template_id : 0});
}

void command_buffer::spawn_with_id(const std::string& set, init_fn init, const particle_id_t* template_id,
                                   particle_id_t id) {
  std::lock_guard lock(mutex_);
  spawns_.push_back({set, std::move(init), template_id != nullptr, template_id ? *template_id : 0,
                     spawn_cmd::id_kind::given, id});
}

void command_buffer::reserve_ids(const std::string& set, particle_id_t id) {
  std::lock_guard lock(mutex_);
  spawns_.push_back({set, {}, false, 0, spawn_cmd::id_kind::reserve_only, id});
}

std::size_t command_buffer::size() const {
  std::lock_guard lock(mutex_);
  return spawns_.size() + deletions_.size();
}

std::pair<std::size_t, std::size_t> command_buffer::apply(world& w) {
  std::lock_guard lock(mutex_);
  std::size_t created = 0, deleted = 0;
  for (auto& s : spawns_) {
    auto& store = w.set(s.set);
    if (s.ids != spawn_cmd::id_kind::next) {
      if (store.next_id() > s.id && s.ids == spawn_cmd::id_kind::given)
        throw std::logic_error("command_buffer: set '" + s.set + "' has issued id " + std::to_string(s.id) +
                               " already (next id " + std::to_string(store.next_id()) + ")");
      store.reserve_ids_below(s.id);
      if (s.ids == spawn_cmd::id_kind::reserve_only) continue;
    }
    const std::size_t row = s.from_template ? store.clone_row(store.index_of(s.template_id)) : store.append(1);
    if (s.init) s.init(store, row);
    ++created;
  }
  // Deletions grouped per set into one compaction each.
  std::map<std::string, std::vector<std::uint8_t>> masks;
  for (auto& [set, id] : deletions_) {
    auto& store = w.set(set);
    auto& mask = masks[set];
    if (mask.empty()) mask.assign(store.size(), 1);
    auto& slot = mask[store.index_of(id)];
    deleted += slot;
    slot = 0;
  }
  for (auto& [set, mask] : masks) w.set(set).erase(mask);
  spawns_.clear();
  deletions_.clear();
  return {created, deleted};
}

}  // namespace swsph::engine
