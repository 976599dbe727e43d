/// \file search_benchmark.cpp
/// Neighbour-search throughput benchmark (a benchmark, not a test: compare ratios within one run).

#include "apps/swsph/search_benchmark.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

#include "components/particle.hpp"
#include "engine/cell_grid.hpp"
#include "engine/error.hpp"
#include "systems/neighbour_search/neighbour_search.hpp"

namespace swsph::apps {

int run_search_benchmark(const std::vector<std::size_t>& sizes, const std::vector<int>& threads,
                         const std::vector<engine::backend_kind>& backends, double min_seconds,
                         const std::string& json_path) {
  std::string json = "{\"benchmark\":\"neighbour_search\",\"real\":\"" + std::string(real_name) + "\",\"runs\":[";
  bool first = true;
  std::printf("%10s %8s %7s %12s %10s %14s %14s %10s\n", "particles", "backend", "threads", "pairs/part",
              "ms/search", "particles/s", "pairs/s", "sort [ms]");
  for (const auto n : sizes) {
    // Jittered square lattice, h = 1.2 dx +-10 %, cell-sorted once (as the engine keeps the store).
    const auto side = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(n))));
    const double dx = 1.0 / static_cast<double>(side);
    std::vector<real> x, y, h;
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> jit(-0.2, 0.2), hv(0.9, 1.1);
    for (std::size_t k = 0; k < n; ++k) {
      const auto i = k % side, j = k / side;
      x.push_back(static_cast<real>((static_cast<double>(i) + 0.5 + jit(rng)) * dx));
      y.push_back(static_cast<real>((static_cast<double>(j) + 0.5 + jit(rng)) * dx));
      h.push_back(static_cast<real>(1.2 * dx * hv(rng)));
    }
    auto serial = engine::make_parallel(engine::backend_kind::serial, 1);
    engine::cell_grid g;
    const auto t_sort0 = std::chrono::steady_clock::now();
    g.build(x, y, real(2.4 * dx), *serial);
    const double sort_ms = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t_sort0).count();
    std::vector<real> xs(n), ys(n), hs(n);
    for (std::size_t k = 0; k < n; ++k) {
      xs[k] = x[g.order()[k]];
      ys[k] = y[g.order()[k]];
      hs[k] = h[g.order()[k]];
    }
    const systems::point_cloud cloud{xs, ys, hs};
    for (auto b : backends)
      for (int t : threads) {
        if (b == engine::backend_kind::serial && t != 1) continue;
        auto par = engine::make_parallel(b, t);
        systems::neighbour_builder nb;
        engine::neighbour_list nl;
        nb.build(*par, cloud, cloud, systems::search_criterion::symmetric, 2, true, nl);  // warm-up
        std::size_t reps = 0;
        const auto t0 = std::chrono::steady_clock::now();
        double el = 0;
        do {
          nb.build(*par, cloud, cloud, systems::search_criterion::symmetric, 2, true, nl);
          ++reps;
          el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        } while (el < min_seconds || reps < 3);
        const double per = el / static_cast<double>(reps);
        const double pps = static_cast<double>(n) / per, prs = static_cast<double>(nl.pairs()) / per;
        std::printf("%10zu %8s %7d %12.2f %10.3f %14.4g %14.4g %10.3f\n", n,
                    std::string(engine::backend_name(b)).c_str(), t,
                    static_cast<double>(nl.pairs()) / static_cast<double>(n), 1e3 * per, pps, prs, sort_ms);
        char buf[512];
        std::snprintf(buf, sizeof buf,
                      "%s{\"particles\":%zu,\"backend\":\"%s\",\"threads\":%d,\"pairs\":%zu,\"repetitions\":%zu,"
                      "\"seconds_per_search\":%.6g,\"particles_per_second\":%.6g,\"pairs_per_second\":%.6g}",
                      first ? "" : ",", n, std::string(engine::backend_name(b)).c_str(), t, nl.pairs(), reps, per,
                      pps, prs);
        json += buf;
        first = false;
      }
  }
  json += "]}\n";
  if (!json_path.empty()) {
    std::ofstream f(json_path);
    if (!f) throw engine::input_error("cannot write '" + json_path + "'");
    f << json;
    spdlog::info("wrote {}", json_path);
  }
  return 0;
}

}  // namespace swsph::apps
