#pragma once
/// \file search_benchmark.hpp
/// `swsph bench-search`: neighbour-search throughput (particles/s, pairs/s) on jittered 2-D lattices.

#include <string>
#include <vector>

#include "engine/parallel.hpp"

namespace swsph::apps {

/// Runs the benchmark for each size x backend x thread count; prints a table; writes JSON if `json_path`.
int run_search_benchmark(const std::vector<std::size_t>& sizes, const std::vector<int>& threads,
                         const std::vector<engine::backend_kind>& backends, double min_seconds,
                         const std::string& json_path);

}  // namespace swsph::apps
