#pragma once
/// \file case_benchmark.hpp
/// `swsph bench CASE`: runs a case for N steps (or up to a simulated time) after a warm-up, optionally from a
/// later simulated time (the untimed run there comes first), under each backend and thread count and
/// reports particle-steps per second, the per-system R/C/A table, Newton iterations per step, memory per
/// particle, and speed-up / parallel efficiency relative to 1 thread of the same backend measured in the same
/// invocation. A benchmark, not a test: compare ratios within one run.

#include <string>
#include <vector>

#include "engine/parallel.hpp"

namespace swsph::apps {

/// Options of one benchmark invocation.
struct case_benchmark_options {
  std::string case_path;                      ///< case.toml
  std::vector<std::string> overrides;         ///< --set values
  int steps = 100;                            ///< measured steps
  int warmup = 10;                            ///< steps before measuring
  double from = 0;                            ///< simulated time reached (untimed) before the warm-up [s]
  double to = 0;                              ///< measure until this simulated time instead of `steps` (0: off)
  std::vector<int> threads{1, 2};             ///< thread counts
  std::vector<engine::backend_kind> backends{engine::backend_kind::openmp, engine::backend_kind::tbb};
  std::string out_dir;                        ///< bench.json goes here (optional)
};

/// Runs the benchmark; returns the exit status.
int run_case_benchmark(const case_benchmark_options& o);

}  // namespace swsph::apps
