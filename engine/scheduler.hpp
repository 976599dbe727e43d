#pragma once
/// \file scheduler.hpp
/// Schedulers run a built pipeline every step. They build their plan once (prepare) and own the
/// data-parallel executor their systems use:
///  - serial: nodes in topological order, serial loops (the reference);
///  - openmp: nodes in topological order, each system's loops OpenMP static-scheduled (the seed's model);
///  - tbb: a oneTBB flow graph, one continue_node per system and one edge per dependency, built once and
///    fired every step with try_put + wait_for_all; loops run as TBB tasks in the same arena.
/// Observers (the profiler) are told of every node's entry and exit.

#include <memory>
#include <string_view>
#include <vector>

#include "engine/observer.hpp"
#include "engine/parallel.hpp"
#include "engine/pipeline.hpp"
#include "engine/world.hpp"

namespace swsph::engine {

/// Runs a pipeline's plan on a world.
class scheduler {
 public:
  virtual ~scheduler() = default;
  /// Backend name.
  std::string_view name() const { return par_->name(); }
  /// The executor the systems get.
  parallel& par() { return *par_; }
  /// Threads in use.
  int threads() const { return par_->threads(); }
  /// Builds the plan for `p` (which must be built and must outlive the scheduler's use of it).
  virtual void prepare(pipeline& p) = 0;
  /// Runs one step of the prepared plan.
  virtual void run_step(world& w) = 0;
  /// Adds an observer (not owned).
  void add_observer(observer* o);

 protected:
  explicit scheduler(std::unique_ptr<parallel> par) : par_(std::move(par)) {}
  /// Runs node `k` of `p` with observer notifications.
  void run_node(pipeline& p, std::size_t k, world& w);
  void notify_step_begin();
  void notify_step_end();
  /// Records the pipeline and tells the observers.
  void set_pipeline(pipeline& p);
  pipeline* pipeline_ = nullptr;
  std::unique_ptr<parallel> par_;
  std::vector<observer*> observers_;
};

/// Creates a scheduler; threads >= 1 (input_error otherwise).
std::unique_ptr<scheduler> make_scheduler(backend_kind kind, int threads);

}  // namespace swsph::engine
