#pragma once
/// \file world.hpp
/// Everything a pipeline works on: named particle sets, named typed resources (neighbour lists, grids,
/// parameters), the command buffer and the simulation clock.

#include <limits>
#include <map>
#include <memory>
#include <string>
#include <typeindex>
#include <vector>

#include "engine/command_buffer.hpp"
#include "engine/error.hpp"
#include "engine/particle_store.hpp"

namespace swsph::engine {

/// Simulation clock, the `clock` resource.
struct sim_clock {
  double time = 0.0;     ///< t^n
  double dt = 0.0;       ///< Δt^n
  double dt_prev = 0.0;  ///< Δt^{n-1}
  std::uint64_t step = 0;
  double next_stop = std::numeric_limits<double>::infinity();  ///< next output/end time steps must land on
};

/// Particle sets, resources, commands and clock.
class world {
 public:
  /// Adds a particle set (throws if the name is taken).
  particle_store& add_set(const std::string& name);
  /// A particle set; throws lookup_error naming the set.
  particle_store& set(std::string_view name);
  /// Whether a set of that name exists.
  bool has_set(std::string_view name) const;
  /// Names of all sets.
  std::vector<std::string> set_names() const;

  /// Creates (or replaces) resource `name` of type T.
  template <class T, class... Args>
  T& emplace(const std::string& name, Args&&... args) {
    auto h = std::make_unique<holder<T>>(std::forward<Args>(args)...);
    T& ref = h->value;
    resources_[name] = std::move(h);
    return ref;
  }
  /// Resource `name`, which must have type T; throws lookup_error otherwise.
  template <class T>
  T& get(std::string_view name) {
    auto it = resources_.find(std::string(name));
    if (it == resources_.end()) throw lookup_error("no resource '" + std::string(name) + "'");
    if (it->second->type() != typeid(T))
      throw lookup_error("resource '" + std::string(name) + "' has another type");
    return static_cast<holder<T>*>(it->second.get())->value;
  }
  /// Whether a resource exists.
  bool has(std::string_view name) const { return resources_.count(std::string(name)) != 0; }

  /// Deferred create/delete commands.
  command_buffer& commands() { return commands_; }
  /// The clock.
  sim_clock& clock() { return clock_; }

 private:
  struct holder_base {
    virtual ~holder_base() = default;
    virtual std::type_index type() const = 0;
  };
  template <class T>
  struct holder final : holder_base {
    template <class... A>
    explicit holder(A&&... a) : value(std::forward<A>(a)...) {}
    std::type_index type() const override { return typeid(T); }
    T value;
  };
  std::map<std::string, std::unique_ptr<particle_store>, std::less<>> sets_;
  std::map<std::string, std::unique_ptr<holder_base>> resources_;
  command_buffer commands_;
  sim_clock clock_;
};

}  // namespace swsph::engine
