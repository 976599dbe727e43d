/// \file parallel.cpp
/// The three executors: serial (reference), OpenMP (static schedule, as in the seed), oneTBB.

#include "engine/parallel.hpp"

#include <omp.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "engine/error.hpp"

namespace swsph::engine {

backend_kind backend_from_name(std::string_view name) {
  if (name == "serial") return backend_kind::serial;
  if (name == "openmp") return backend_kind::openmp;
  if (name == "tbb") return backend_kind::tbb;
  throw input_error("unknown backend '" + std::string(name) + "' (expected serial, openmp or tbb)");
}

std::string_view backend_name(backend_kind k) {
  switch (k) {
    case backend_kind::serial: return "serial";
    case backend_kind::openmp: return "openmp";
    case backend_kind::tbb: return "tbb";
  }
  return "?";
}

namespace {

class serial_parallel final : public parallel {
 public:
  std::string_view name() const override { return "serial"; }
  int threads() const override { return 1; }
  void for_range(std::size_t n, std::size_t, const std::function<void(std::size_t, std::size_t)>& f) override {
    if (n) f(0, n);
  }
};

class openmp_parallel final : public parallel {
 public:
  explicit openmp_parallel(int threads) : threads_(threads) {}
  std::string_view name() const override { return "openmp"; }
  int threads() const override { return threads_; }
  void for_range(std::size_t n, std::size_t grain,
                 const std::function<void(std::size_t, std::size_t)>& f) override {
    if (n == 0) return;
    if (threads_ == 1 || n < 2 * grain || omp_in_parallel()) {
      f(0, n);
      return;
    }
    // Static schedule: thread t owns one contiguous block, as SCHEDULE(static) in the seed.
#pragma omp parallel num_threads(threads_)
    {
      const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
      const std::size_t nt = static_cast<std::size_t>(omp_get_num_threads());
      const std::size_t b = n * t / nt, e = n * (t + 1) / nt;
      if (b < e) f(b, e);
    }
  }

 private:
  int threads_;
};

class tbb_parallel final : public parallel {
 public:
  explicit tbb_parallel(int threads) : threads_(threads), arena_(threads) {}
  std::string_view name() const override { return "tbb"; }
  int threads() const override { return threads_; }
  void for_range(std::size_t n, std::size_t grain,
                 const std::function<void(std::size_t, std::size_t)>& f) override {
    if (n == 0) return;
    if (threads_ == 1 || n < 2 * grain) {
      f(0, n);
      return;
    }
    const std::size_t chunk = std::max<std::size_t>(grain, n / (8 * static_cast<std::size_t>(threads_)));
    arena_.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, chunk),
                        [&](const tbb::blocked_range<std::size_t>& r) { f(r.begin(), r.end()); });
    });
  }
  void execute(const std::function<void()>& f) override { arena_.execute(f); }

 private:
  int threads_;
  tbb::task_arena arena_;
};

}  // namespace

std::unique_ptr<parallel> make_parallel(backend_kind kind, int threads) {
  if (threads < 1) throw input_error("thread count must be at least 1, got " + std::to_string(threads));
  switch (kind) {
    case backend_kind::serial: return std::make_unique<serial_parallel>();
    case backend_kind::openmp: return std::make_unique<openmp_parallel>(threads);
    case backend_kind::tbb: return std::make_unique<tbb_parallel>(threads);
  }
  throw input_error("unknown backend");
}

}  // namespace swsph::engine
