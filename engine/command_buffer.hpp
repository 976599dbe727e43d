#pragma once
/// \file command_buffer.hpp
/// Deferred particle creation and deletion. Systems that are not barriers push commands here (thread-safe);
/// the structural system `apply_commands` applies them at the next barrier, so no parallel loop ever sees a
/// store change size under it.

#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "engine/particle_store.hpp"

namespace swsph::engine {

class world;

/// Queue of deferred structural changes.
class command_buffer {
 public:
  /// Initialises a new particle's columns, given its row.
  using init_fn = std::function<void(particle_store&, std::size_t row)>;

  /// Deletes particle `id` of `set` at the next barrier.
  void destroy(const std::string& set, particle_id_t id);
  /// Creates a particle in `set` at the next barrier: a copy of live particle `template_id` when given
  /// (every column copied), otherwise value-initialised; then `init` sets its columns.
  void spawn(const std::string& set, init_fn init, const particle_id_t* template_id = nullptr);
  /// Pending commands.
  std::size_t size() const;
  /// Applies and clears every command: creations first (in push order), then deletions.
  /// Returns the number of particles created and deleted.
  std::pair<std::size_t, std::size_t> apply(world& w);

 private:
  struct spawn_cmd {
    std::string set;
    init_fn init;
    bool from_template;
    particle_id_t template_id;
  };
  mutable std::mutex mutex_;
  std::vector<spawn_cmd> spawns_;
  std::vector<std::pair<std::string, particle_id_t>> deletions_;
};

}  // namespace swsph::engine
