/// \file case_benchmark.cpp
/// Throughput benchmark of whole solver steps on a case.

#include "apps/swsph/case_benchmark.hpp"

#include <spdlog/spdlog.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "components/neighbours.hpp"
#include "engine/error.hpp"
#include "engine/neighbour_list.hpp"
#include "engine/simd.hpp"
#include "engine/real.hpp"
#include "systems/plugins/plugin_list.hpp"
#include "systems/solver/simulation.hpp"

namespace swsph::apps {

namespace {
struct result {
  std::string backend;
  int threads;
  std::size_t particles;
  int steps;
  double wall;
  double pss;
  double newton_per_step;
  double bytes_per_particle;   // the store's own accounting (columns, neighbour lists, shared work arrays)
  double peak_rss_bytes;       // the OS's peak resident set (VmHWM) of this configuration
  double peak_rss_per_particle;  // that over the fluid particles at the end
  double base_rss_bytes;       // the resident set when the configuration starts (program, libraries, freed heap)
  double rss_above_startup_per_particle;  // (peak − that) over the fluid particles at the end
  double pairs_per_particle;   // fluid-fluid list entries per fluid particle, averaged over the steps
  double all_pairs_per_particle;  // every list (fluid, walls, bed, buffers) per fluid particle
  double lane_fill;            // fluid-fluid entries over the lanes of the lane-width blocks the SIMD passes read
  std::map<std::string, double> groups;  // R, C, A, other seconds
  std::vector<engine::system_timing> systems;
  double step_total;
};

/// A "VmHWM:" / "VmRSS:" line of /proc/self/status in bytes (0 where the file does not exist).
double proc_status_bytes(const char* key) {
  std::ifstream f("/proc/self/status");
  std::string line;
  const std::string k(key);
  while (std::getline(f, line))
    if (line.compare(0, k.size(), k) == 0) return 1024.0 * std::strtod(line.c_str() + k.size(), nullptr);
  return 0;
}

/// The OS's peak resident set size so far: VmHWM, else getrusage's ru_maxrss.
double peak_rss() {
  if (const double b = proc_status_bytes("VmHWM:"); b > 0) return b;
  struct rusage ru {};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) * 1024.0;
}

/// Restarts the peak from the current resident set (Linux /proc/self/clear_refs = 5), so each configuration
/// reports its own peak; returns false where the kernel does not support it (the peak then spans the run).
bool reset_peak_rss() {
  std::ofstream f("/proc/self/clear_refs");
  if (!f) return false;
  f << "5";
  f.close();
  return !f.fail();
}

std::string json_escape(const std::string& s) {
  std::string o;
  for (char c : s) o += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  return o;
}
}  // namespace

int run_case_benchmark(const case_benchmark_options& o) {
  const auto cfg = systems::load_case(o.case_path, o.overrides);
  engine::system_registry reg;
  systems::register_solver_systems(reg);
  plugins::register_builtin_plugins(reg);
  std::vector<result> results;
  for (auto b : o.backends)
    for (int t : o.threads) {
      if (b == engine::backend_kind::serial && t != 1) continue;
      // Freed memory of the previous configuration stays mapped in the allocator, so the peak of a later
      // configuration is an upper bound; the first is exact.
      const bool peak_reset = reset_peak_rss();
      const double base_rss = proc_status_bytes("VmRSS:");
      systems::simulation sim(cfg, b, t, reg);
      sim.initialise();
      const double far = 1e30;
      if (o.from > 0) sim.advance_to(o.from);
      for (int k = 0; k < o.warmup; ++k) sim.step(far);
      sim.profiler().reset();
      const std::size_t n0 = sim.fluid_count();
      const auto t0 = std::chrono::steady_clock::now();
      std::uint64_t particle_steps = 0;
      int steps = 0;
      auto more = [&] {
        return o.to > 0 ? sim.world().clock().time < o.to * (1 - 1e-12) : steps < o.steps;
      };
      double ff_pairs = 0, ff_lanes = 0;
      namespace nb = components::neighbours;
      while (more()) {
        particle_steps += sim.fluid_count();
        sim.step(o.to > 0 ? o.to : far);
        ++steps;
        const auto& ff = sim.world().get<engine::neighbour_list>(nb::fluid_fluid);
        ff_pairs += static_cast<double>(ff.pairs());
        std::size_t blocks = 0;
        for (std::size_t i = 0; i < ff.sources(); ++i)
          blocks += (ff.offset[i + 1] - ff.offset[i] + engine::lanes - 1) / engine::lanes;
        ff_lanes += static_cast<double>(blocks * engine::lanes);
      }
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      result r;
      r.backend = std::string(engine::backend_name(b));
      r.threads = t;
      r.particles = n0;
      r.steps = steps;
      r.wall = wall;
      r.pss = static_cast<double>(particle_steps) / wall;
      const auto& c = sim.profiler().counters();
      auto it = c.find("newton_iterations");
      r.newton_per_step = it == c.end() || steps == 0 ? 0.0 : it->second.total / steps;
      r.bytes_per_particle = static_cast<double>(sim.memory_bytes()) / static_cast<double>(sim.fluid_count());
      r.peak_rss_bytes = peak_rss();
      r.peak_rss_per_particle = r.peak_rss_bytes / static_cast<double>(sim.fluid_count());
      r.base_rss_bytes = base_rss;
      r.rss_above_startup_per_particle = (r.peak_rss_bytes - base_rss) / static_cast<double>(sim.fluid_count());
      const double mean_particles = steps ? static_cast<double>(particle_steps) / steps : 1.0;
      r.pairs_per_particle = steps ? ff_pairs / steps / mean_particles : 0.0;
      r.lane_fill = ff_lanes > 0 ? ff_pairs / ff_lanes : 0.0;
      auto pc = c.find("neighbour_pairs");
      r.all_pairs_per_particle = pc == c.end() || pc->second.reports == 0
                                     ? 0.0
                                     : pc->second.total / static_cast<double>(pc->second.reports) / mean_particles;
      for (auto g : {engine::timing_group::search, engine::timing_group::depth, engine::timing_group::acceleration,
                     engine::timing_group::other})
        r.groups[std::string(engine::timing_group_name(g))] = sim.profiler().group_total_s(g);
      r.systems = sim.profiler().systems();
      r.step_total = sim.profiler().step_total_s();
      std::printf("\n== %s, %s x %d: %zu particles, %d steps in %.3f s: %.4g particle-steps/s, %.1f Newton "
                  "iterations/step (%.2f per particle), %.0f bytes/particle\n",
                  cfg.name.c_str(), r.backend.c_str(), t, n0, steps, wall, r.pss, r.newton_per_step,
                  r.newton_per_step / static_cast<double>(n0), r.bytes_per_particle);
      // The resident set before the case is built is the program and its shared libraries (GDAL and its
      // dependencies alone map about 35 MiB on Debian 12) plus heap a previous configuration freed: shown
      // apart, so the bytes per particle above it are what the particles cost.
      std::printf("   memory: peak resident (OS) %.1f MiB = %.0f bytes/particle%s (%.1f MiB resident before the "
                  "case was built; %.0f bytes/particle above it); accounted %.0f bytes/particle; "
                  "pairs per particle: %.1f fluid-fluid, %.1f all lists; SIMD lane fill %.0f %% of %zu lanes\n",
                  r.peak_rss_bytes / (1024.0 * 1024.0), r.peak_rss_bytes / static_cast<double>(sim.fluid_count()),
                  peak_reset ? "" : " (peak of the whole process)", r.base_rss_bytes / (1024.0 * 1024.0),
                  r.rss_above_startup_per_particle,
                  r.bytes_per_particle, r.pairs_per_particle, r.all_pairs_per_particle, 100 * r.lane_fill,
                  engine::lanes);
      std::printf("%s", sim.profiler().table().c_str());
      results.push_back(std::move(r));
    }
  // Speed-up and efficiency relative to 1 thread of the same backend.
  std::printf("\n| backend | threads | particles | particle-steps/s | R(t) [s] | C(t) [s] | A(t) [s] | other [s] | "
              "speed-up | efficiency | peak RSS B/particle | pairs/particle |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::ostringstream js;
  js << "{\"case\":\"" << json_escape(cfg.name) << "\",\"real\":\"" << real_name << "\",\"steps\":" << o.steps
     << ",\"warmup\":" << o.warmup << ",\"from\":" << o.from << ",\"to\":" << o.to << ",\"runs\":[";
  for (std::size_t k = 0; k < results.size(); ++k) {
    const auto& r = results[k];
    double base = 0;
    for (const auto& q : results)
      if (q.backend == r.backend && q.threads == 1) base = q.pss;
    const double sp = base > 0 ? r.pss / base : 0.0, eff = sp / r.threads;
    std::printf("| %s | %d | %zu | %.4g | %.3f | %.3f | %.3f | %.3f | %.2f | %.0f %% | %.0f | %.1f |\n",
                r.backend.c_str(), r.threads, r.particles, r.pss, r.groups.at("R"), r.groups.at("C"),
                r.groups.at("A"), r.groups.at("other"), sp, 100 * eff, r.peak_rss_per_particle, r.pairs_per_particle);
    js << (k ? "," : "") << "{\"backend\":\"" << r.backend << "\",\"threads\":" << r.threads
       << ",\"particles\":" << r.particles << ",\"steps\":" << r.steps << ",\"wall_seconds\":" << r.wall
       << ",\"particle_steps_per_second\":" << r.pss << ",\"newton_iterations_per_step\":" << r.newton_per_step
       << ",\"bytes_per_particle\":" << r.bytes_per_particle << ",\"peak_rss_bytes\":" << r.peak_rss_bytes
       << ",\"peak_rss_bytes_per_particle\":" << r.peak_rss_per_particle
       << ",\"startup_rss_bytes\":" << r.base_rss_bytes
       << ",\"peak_rss_above_startup_bytes_per_particle\":"
       << r.rss_above_startup_per_particle
       << ",\"pairs_per_particle\":" << r.pairs_per_particle
       << ",\"all_pairs_per_particle\":" << r.all_pairs_per_particle << ",\"simd_lanes\":" << engine::lanes
       << ",\"simd_lane_fill\":" << r.lane_fill << ",\"speed_up\":" << sp
       << ",\"parallel_efficiency\":" << eff << ",\"R_seconds\":" << r.groups.at("R")
       << ",\"C_seconds\":" << r.groups.at("C") << ",\"A_seconds\":" << r.groups.at("A")
       << ",\"other_seconds\":" << r.groups.at("other") << ",\"step_seconds\":" << r.step_total << ",\"systems\":[";
    for (std::size_t s = 0; s < r.systems.size(); ++s) {
      const auto& t = r.systems[s];
      js << (s ? "," : "") << "{\"name\":\"" << t.name << "\",\"group\":\"" << engine::timing_group_name(t.group)
         << "\",\"calls\":" << t.calls << ",\"total_seconds\":" << t.total_s << ",\"min_seconds\":" << t.min_s
         << ",\"max_seconds\":" << t.max_s << "}";
    }
    js << "]}";
  }
  js << "],\"peak_rss_bytes\":" << peak_rss() << "}\n";
  if (!o.out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.out_dir, ec);
    std::ofstream f(o.out_dir + "/bench.json");
    if (!f) throw engine::input_error("cannot write '" + o.out_dir + "/bench.json'");
    f << js.str();
    spdlog::info("wrote {}/bench.json", o.out_dir);
  }
  return 0;
}

}  // namespace swsph::apps
