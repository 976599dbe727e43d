/// \file scheduler_tbb.cpp
/// oneTBB flow-graph scheduler: one broadcast_node start, one continue_node per system, one make_edge per
/// derived dependency; built once in prepare(), fired each step with try_put + wait_for_all inside the
/// backend's arena. Nodes are owned by unique_ptr containers. An exception in a system is captured and
/// rethrown from run_step after the graph drains.

#include <tbb/flow_graph.h>

#include <exception>
#include <mutex>

#include "engine/error.hpp"
#include "engine/scheduler.hpp"

namespace swsph::engine {

namespace {

class tbb_scheduler final : public scheduler {
 public:
  explicit tbb_scheduler(int threads) : scheduler(make_parallel(backend_kind::tbb, threads)) {}

  void prepare(pipeline& p) override {
    set_pipeline(p);
    nodes_.clear();
    // The graph is built inside the backend's arena: a flow graph runs its tasks in the arena it was created
    // in, and the systems' parallel loops then find that arena's workers (built outside, the graph ran in
    // the default arena and every nested loop ran on one thread).
    par_->execute([&] { build_graph(p); });
  }

  void build_graph(pipeline& p) {
    graph_ = std::make_unique<tbb::flow::graph>();
    start_ = std::make_unique<tbb::flow::broadcast_node<tbb::flow::continue_msg>>(*graph_);
    const auto n = p.nodes().size();
    for (std::size_t k = 0; k < n; ++k) {
      nodes_.push_back(std::make_unique<tbb::flow::continue_node<tbb::flow::continue_msg>>(
          *graph_, [this, k](const tbb::flow::continue_msg&) {
            if (failed_) return;
            try {
              run_node(*pipeline_, k, *world_);
            } catch (...) {
              std::lock_guard lock(error_mutex_);
              if (!error_) error_ = std::current_exception();
              failed_ = true;
            }
          }));
    }
    for (std::size_t k = 0; k < n; ++k)
      if (p.predecessors()[k].empty()) tbb::flow::make_edge(*start_, *nodes_[k]);
    for (const auto& e : p.edges()) tbb::flow::make_edge(*nodes_[e.from], *nodes_[e.to]);
  }

  void run_step(world& w) override {
    if (!pipeline_) throw pipeline_error("scheduler: run_step before prepare");
    world_ = &w;
    failed_ = false;
    error_ = nullptr;
    notify_step_begin();
    par_->execute([&] {
      start_->try_put(tbb::flow::continue_msg());
      graph_->wait_for_all();
    });
    if (error_) std::rethrow_exception(error_);
    notify_step_end();
  }

 private:
  world* world_ = nullptr;
  std::unique_ptr<tbb::flow::graph> graph_;
  std::unique_ptr<tbb::flow::broadcast_node<tbb::flow::continue_msg>> start_;
  std::vector<std::unique_ptr<tbb::flow::continue_node<tbb::flow::continue_msg>>> nodes_;
  std::mutex error_mutex_;
  std::exception_ptr error_;
  std::atomic<bool> failed_{false};
};

}  // namespace

std::unique_ptr<scheduler> make_tbb_scheduler(int threads) { return std::make_unique<tbb_scheduler>(threads); }

}  // namespace swsph::engine
