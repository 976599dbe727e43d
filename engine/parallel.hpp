#pragma once
/// \file parallel.hpp
/// Backend-neutral data parallelism. Systems never call OpenMP or TBB: they call parallel_for /
/// parallel_reduce on the context's `parallel`, so one system runs unchanged under every backend.
/// Reductions are deterministic: fixed blocks, folded in block order, whatever the thread count.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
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

/// Runs per thread of the shares by cost below (OpenMP's static share gives each thread that many
/// consecutive runs; TBB takes them as its chunks).
inline constexpr std::size_t cost_runs_per_thread = 8;

/// Cuts [0, n) into `runs` consecutive runs of about equal cost, item i costing (prefix[i + 1] − prefix[i]) +
/// per_item (`prefix`: n + 1 non-decreasing running costs, e.g. a CSR list's offsets); first[r] .. first[r + 1]
/// is run r (runs + 1 entries). Binary searches only: O(runs log n).
inline void cost_runs(std::size_t n, std::span<const std::uint32_t> prefix, std::uint64_t per_item, std::size_t runs,
                      std::vector<std::size_t>& first) {
  first.assign(runs + 1, n);
  first[0] = 0;
  const std::uint64_t base = prefix[0];
  auto cost_to = [&](std::size_t r) { return std::uint64_t(prefix[r]) - base + per_item * r; };
  const std::uint64_t total = cost_to(n);
  for (std::size_t k = 1; k < runs; ++k) {
    const std::uint64_t target = total * k / runs;
    std::size_t lo = first[k - 1], hi = n;  // the first r with cost_to(r) >= target
    while (lo < hi) {
      const std::size_t mid = lo + (hi - lo) / 2;
      if (cost_to(mid) < target) lo = mid + 1;
      else hi = mid;
    }
    first[k] = lo;
  }
}

/// The same cut for costs given item by item: the items 0 .. n-1, item k costing cost(k), into at most `runs`
/// contiguous runs of about equal cost, run r being items first[r] .. first[r+1]-1 (one pass over the items;
/// the neighbour search shares its blocks out by their previous entries and its big targets by their
/// stencils with it). How the work is shared out only, never what is computed.
template <class Cost>
void balanced_runs(std::size_t n, std::size_t runs, Cost&& cost, std::vector<std::size_t>& first) {
  runs = std::min(runs, n);
  first.assign(runs + 1, n);
  first[0] = 0;
  double all = 0;
  for (std::size_t k = 0; k < n; ++k) all += cost(k);
  double acc = 0;
  for (std::size_t r = 1, k = 0; r < runs; ++r) {
    while (k < n && acc < all * static_cast<double>(r) / static_cast<double>(runs)) acc += cost(k++);
    first[r] = k;
  }
}

/// Calls g(run, begin, end) for the runs of about equal cost that cover [0, n) (cost_runs; at most
/// cost_runs_per_thread runs a thread), in parallel; loops of fewer than 2·particle_grain items run as one run
/// on the calling thread. For loops whose items differ in cost, such as a pair pass (a row costs its list's
/// entries): a share by count leaves one thread waiting for the other where rows are dense (on DBDB at
/// 0.005 m the rows split off at the end of the store, until the next cell sort). g sees every item once
/// whatever the cut, so results that depend on the items only are the same for any backend and thread count.
template <class G>
std::size_t for_each_run_by_cost(parallel& p, std::size_t n, std::span<const std::uint32_t> prefix,
                                 std::uint64_t per_item, G&& g) {
  if (n == 0) return 0;
  if (p.threads() == 1 || n < 2 * particle_grain) {
    g(std::size_t(0), std::size_t(0), n);
    return 1;
  }
  const std::size_t runs = cost_runs_per_thread * static_cast<std::size_t>(p.threads());
  std::vector<std::size_t> cuts;
  cost_runs(n, prefix, per_item, runs, cuts);
  p.for_range(runs, 1, [&](std::size_t r0, std::size_t r1) {
    for (std::size_t r = r0; r < r1; ++r)
      if (cuts[r] < cuts[r + 1]) g(r, cuts[r], cuts[r + 1]);
  });
  return runs;
}

/// Calls f(i) for every i in [0, n), in parallel, shared out by cost (for_each_run_by_cost).
template <class F>
void parallel_for_by_cost(parallel& p, std::size_t n, std::span<const std::uint32_t> prefix, std::uint64_t per_item,
                          F&& f) {
  for_each_run_by_cost(p, n, prefix, per_item, [&](std::size_t, std::size_t b, std::size_t e) {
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
