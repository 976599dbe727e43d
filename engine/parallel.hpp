#pragma once
/// \file parallel.hpp
/// Backend-neutral data parallelism. Systems never call OpenMP or TBB: they call parallel_for /
/// parallel_reduce on the context's `parallel`, so one system runs unchanged under every backend.
/// Reductions are deterministic: fixed blocks, folded in block order, whatever the thread count.

#include <algorithm>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace swsph::engine {

/// The scheduler backends.
enum class backend_kind { serial, openmp, tbb };

/// Parses "serial" | "openmp" | "tbb"; throws input_error naming the valid choices.
backend_kind backend_from_name(std::string_view name);
/// Name of a backend.
std::string_view backend_name(backend_kind k);

/// A data-parallel executor: runs f(begin, end) over contiguous chunks that cover [0, n).
class parallel {
 public:
  virtual ~parallel() = default;
  /// Backend name.
  virtual std::string_view name() const = 0;
  /// Worker threads used.
  virtual int threads() const = 0;
  /// Runs `f` over disjoint chunks covering [0, n); returns when all are done. `grain` is the smallest
  /// worthwhile chunk: loops of fewer than 2·grain items run on the calling thread.
  virtual void for_range(std::size_t n, std::size_t grain,
                         const std::function<void(std::size_t, std::size_t)>& f) = 0;
  /// Runs `f` inside this backend's thread pool (TBB: its arena), so tasks spawned by `f` use it.
  virtual void execute(const std::function<void()>& f) { f(); }
};

/// Creates the executor of a backend with `threads` workers (threads >= 1).
std::unique_ptr<parallel> make_parallel(backend_kind kind, int threads);

/// Default grain of per-particle loops.
inline constexpr std::size_t particle_grain = 128;

/// Calls f(i) for every i in [0, n), in parallel.
template <class F>
void parallel_for(parallel& p, std::size_t n, F&& f) {
  p.for_range(n, particle_grain, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) f(i);
  });
}

/// Block size of deterministic reductions (independent of backend and thread count).
inline constexpr std::size_t reduce_block = 2048;

/// Deterministic reduction: value = combine(... combine(init, map(0)) ..., map(n-1)), folded per fixed
/// block and then over blocks in order, so the result is bit-identical under every backend and thread count.
template <class T, class Map, class Combine>
T parallel_reduce(parallel& p, std::size_t n, T init, Map&& map, Combine&& combine) {
  const std::size_t blocks = (n + reduce_block - 1) / reduce_block;
  std::vector<T> partial(blocks, init);
  p.for_range(blocks, 1, [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k) {
      T acc = init;
      const std::size_t last = std::min(n, (k + 1) * reduce_block);
      for (std::size_t i = k * reduce_block; i < last; ++i) acc = combine(acc, map(i));
      partial[k] = acc;
    }
  });
  T acc = init;
  for (const auto& v : partial) acc = combine(acc, v);
  return acc;
}

}  // namespace swsph::engine
