/// \file scheduler.cpp
/// Node execution shared by all schedulers, the serial/OpenMP sequential plan, and the factory.

#include "engine/scheduler.hpp"

#include "engine/error.hpp"
#include "engine/step_context.hpp"

namespace swsph::engine {

std::unique_ptr<scheduler> make_tbb_scheduler(int threads);  // scheduler_tbb.cpp

void scheduler::run_node(pipeline& p, std::size_t k, world& w) {
  auto& n = const_cast<pipeline::node&>(p.nodes()[k]);
  for (auto* o : observers_) o->on_entry(k, *n.sys);
  step_context ctx(w, *par_, n.acc, *n.sys, k, &observers_);
  n.sys->run(ctx);
  for (auto* o : observers_) o->on_exit(k, *n.sys);
}

void scheduler::add_observer(observer* o) {
  observers_.push_back(o);
  if (pipeline_) o->on_prepare(*pipeline_);
}

void scheduler::set_pipeline(pipeline& p) {
  if (!p.built()) p.build();
  pipeline_ = &p;
  for (auto* o : observers_) o->on_prepare(p);
}

void scheduler::notify_step_begin() {
  for (auto* o : observers_) o->on_step_begin();
}

void scheduler::notify_step_end() {
  for (auto* o : observers_) o->on_step_end();
}

namespace {

/// Serial and OpenMP: one node after another in topological order; parallelism lives inside the systems.
class sequential_scheduler final : public scheduler {
 public:
  explicit sequential_scheduler(std::unique_ptr<parallel> par) : scheduler(std::move(par)) {}
  void prepare(pipeline& p) override { set_pipeline(p); }
  void run_step(world& w) override {
    if (!pipeline_) throw pipeline_error("scheduler: run_step before prepare");
    notify_step_begin();
    for (auto k : pipeline_->order()) run_node(*pipeline_, k, w);
    notify_step_end();
  }
};

}  // namespace

std::unique_ptr<scheduler> make_scheduler(backend_kind kind, int threads) {
  if (threads < 1) throw input_error("--threads must be at least 1, got " + std::to_string(threads));
  switch (kind) {
    case backend_kind::serial:
    case backend_kind::openmp:
      return std::make_unique<sequential_scheduler>(make_parallel(kind, threads));
    case backend_kind::tbb:
      return make_tbb_scheduler(threads);
  }
  throw input_error("unknown backend");
}

}  // namespace swsph::engine
