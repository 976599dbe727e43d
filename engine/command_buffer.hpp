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
  /// As spawn, with the new particle's id given: the store's next id is raised to `id` first (ids skipped stay
  /// unused), and it is an error if the store has already issued `id` (std::logic_error at apply). Over MPI the
  /// ids of a step's creations are numbered over every rank, so that they do not depend on the rank count.
  void spawn_with_id(const std::string& set, init_fn init, const particle_id_t* template_id, particle_id_t id);
  /// Raises `set`'s next id to `id` (particle_store::reserve_ids_below) at the next barrier, in order with the
  /// creations: a rank that creates fewer particles of the step than others still issues the same ids next.
  void reserve_ids(const std::string& set, particle_id_t id);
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
    enum class id_kind { next, given, reserve_only } ids = id_kind::next;
    particle_id_t id = 0;  // the given id, or the id to reserve below
  };
  mutable std::mutex mutex_;
  std::vector<spawn_cmd> spawns_;
  std::vector<std::pair<std::string, particle_id_t>> deletions_;
};

}  // namespace swsph::engine
