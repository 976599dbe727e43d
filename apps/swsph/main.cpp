/// \file main.cpp
/// `swsph`: run a case, describe the build, benchmark the neighbour search.
///   swsph run CASE [--out DIR] [--steps N] [--threads N] [--backend serial|openmp|tbb] [--set k=v]...
///   swsph info [--case CASE]
///   swsph bench-search [--sizes 1e4,1e5,1e6] [--threads 1,2] [--backend openmp,tbb] [--out FILE]
/// Bad input (missing case, unknown backend, --threads 0, malformed case) -> message naming it, exit 2.

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>
#include <tbb/version.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "apps/swsph/builtin_systems.hpp"
#include "apps/swsph/search_benchmark.hpp"
#include "components/neighbours.hpp"
#include "engine/error.hpp"
#include "engine/neighbour_list.hpp"
#include "engine/profiler.hpp"
#include "engine/real.hpp"
#include "engine/scheduler.hpp"
#include "systems/setup/initial_particles.hpp"

namespace {

using namespace swsph;

struct common_options {
  int threads = 0;  // 0 = all hardware threads
  std::string backend = "openmp";
};

int resolved_threads(int requested) {
  if (requested < 0) throw engine::input_error("--threads must be at least 1, got " + std::to_string(requested));
  if (requested == 0) return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return requested;
}

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::size_t a = 0;
  while (a <= s.size()) {
    const auto b = s.find(',', a);
    const auto part = s.substr(a, b == std::string::npos ? std::string::npos : b - a);
    if (!part.empty()) out.push_back(part);
    if (b == std::string::npos) break;
    a = b + 1;
  }
  return out;
}

int cmd_run(const std::string& case_path, const std::string& out_dir, int steps, const common_options& o,
            const std::vector<std::string>& sets, const std::string& trace) {
  const auto backend = engine::backend_from_name(o.backend);
  const int threads = resolved_threads(o.threads);
  const auto cfg = systems::load_case(case_path, sets);
  if (!out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    if (ec) throw engine::input_error("cannot create output directory '" + out_dir + "': " + ec.message());
  }
  engine::world w;
  systems::generate_fluid(cfg, w.add_set("fluid"));
  engine::system_registry reg;
  apps::register_builtin_systems(reg);
  auto p = apps::make_case_pipeline(cfg, reg);
  for (auto& n : p.nodes()) n.sys->attach(w);
  spdlog::info("case '{}' ({}), {}-D, {} fluid particles, kernel {}", cfg.name, cfg.path, cfg.dimension,
               w.set("fluid").size(), cfg.kernel);
  spdlog::info("resolved schedule:\n{}", p.describe());
  spdlog::warn(
      "the SPH-SWE solver systems are not part of this build yet: 'run' executes the cell sort and the "
      "neighbour search on the case's initial particles only ({} steps); no physics is advanced",
      steps);
  auto sched = engine::make_scheduler(backend, threads);
  sched->prepare(p);
  engine::profiler prof;
  prof.enable_trace(!trace.empty());
  sched->add_observer(&prof);
  for (int k = 0; k < steps; ++k) sched->run_step(w);
  const auto& nl = w.get<engine::neighbour_list>(components::neighbours::fluid_fluid);
  const double per = w.set("fluid").size() ? static_cast<double>(nl.pairs()) / w.set("fluid").size() : 0.0;
  spdlog::info("backend {} with {} thread(s): {} directed fluid-fluid pairs ({:.2f} per particle)",
               sched->name(), sched->threads(), nl.pairs(), per);
  std::printf("%s", prof.table().c_str());
  if (!trace.empty()) prof.write_chrome_trace(trace);
  if (!out_dir.empty()) {
    std::ofstream dot(out_dir + "/pipeline.dot");
    dot << p.dump_dot();
    std::ofstream js(out_dir + "/search_summary.json");
    js << "{\"case\":\"" << cfg.name << "\",\"fluid_particles\":" << w.set("fluid").size()
       << ",\"fluid_fluid_pairs\":" << nl.pairs() << ",\"steps\":" << steps
       << ",\"seconds_per_step\":" << (prof.steps() ? prof.step_total_s() / prof.steps() : 0.0)
       << ",\"solver\":\"not yet implemented (search only)\"}\n";
    if (!dot || !js) throw engine::input_error("cannot write into output directory '" + out_dir + "'");
    spdlog::info("wrote {}/pipeline.dot and {}/search_summary.json", out_dir, out_dir);
  }
  return 0;
}

int cmd_info(const std::string& case_path) {
  std::printf("swsph %s\n", "0.1.0");
  std::printf("build: %s, real = %s, -march=native %s\n", SWSPH_BUILD_TYPE, real_name,
              SWSPH_NATIVE_FLAG ? "on" : "off");
  std::printf("backends: serial, openmp (OpenMP %d), tbb (oneTBB %s); hardware threads: %u\n", _OPENMP,
              TBB_VERSION_STRING, std::thread::hardware_concurrency());
  engine::system_registry reg;
  apps::register_builtin_systems(reg);
  std::printf("registered systems:\n");
  for (const auto* e : reg.entries())
    std::printf("  %-20s [%s] %s\n", e->name.c_str(), e->origin.c_str(), e->description.c_str());
  systems::case_config cfg;
  if (!case_path.empty()) cfg = systems::load_case(case_path);
  auto p = apps::make_case_pipeline(cfg, reg);
  std::printf("schedule%s:\n%s", case_path.empty() ? " (default case settings)" : "", p.describe().c_str());
  std::printf("pipeline graph (DOT):\n%s", p.dump_dot().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swsph: shallow-water SPH (Vacondio SPH-SWE) on an ECS task-graph engine"};
  app.require_subcommand(1);
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, off")->capture_default_str();
  common_options o;

  auto* run = app.add_subcommand("run", "run a case file");
  std::string case_path, out_dir, trace;
  int steps = 10;
  std::vector<std::string> sets;
  run->add_option("case", case_path, "path to case.toml")->required();
  run->add_option("--out", out_dir, "output directory");
  run->add_option("--steps", steps, "steps to run (search-only mode)")->capture_default_str();
  run->add_option("--threads", o.threads, "worker threads (default: all hardware threads)");
  run->add_option("--backend", o.backend, "serial, openmp or tbb")->capture_default_str();
  run->add_option("--set", sets, "override a case key: table.key=value (repeatable)");
  run->add_option("--trace", trace, "write a Chrome-trace JSON of every system call");

  auto* info = app.add_subcommand("info", "build options, backends, registered systems, DOT graph");
  std::string info_case;
  info->add_option("--case", info_case, "describe the pipeline of this case");

  auto* bench = app.add_subcommand("bench-search", "neighbour-search throughput");
  std::string sizes = "1e4,1e5,1e6", bench_threads = "1,2", bench_backends = "openmp,tbb", bench_out;
  double seconds = 1.0;
  bench->add_option("--sizes", sizes, "particle counts")->capture_default_str();
  bench->add_option("--threads", bench_threads, "thread counts")->capture_default_str();
  bench->add_option("--backend", bench_backends, "backends")->capture_default_str();
  bench->add_option("--seconds", seconds, "minimum time per configuration")->capture_default_str();
  bench->add_option("--out", bench_out, "write the results as JSON");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    const auto lvl = spdlog::level::from_str(log_level);
    if (lvl == spdlog::level::off && log_level != "off")
      throw engine::input_error("unknown --log-level '" + log_level + "'");
    spdlog::set_level(lvl);
    if (o.threads < 0 || (run->count("--threads") && o.threads == 0))
      throw engine::input_error("--threads must be at least 1, got " + std::to_string(o.threads));
    if (*run) return cmd_run(case_path, out_dir, steps, o, sets, trace);
    if (*info) return cmd_info(info_case);
    if (*bench) {
      std::vector<std::size_t> sz;
      for (const auto& s : split_list(sizes)) {
        double v = 0;
        try {
          v = std::stod(s);
        } catch (...) {
          throw engine::input_error("--sizes: '" + s + "' is not a number");
        }
        if (!(v >= 1)) throw engine::input_error("--sizes: '" + s + "' must be at least 1");
        sz.push_back(static_cast<std::size_t>(v));
      }
      std::vector<int> th;
      for (const auto& s : split_list(bench_threads)) {
        int v = 0;
        try {
          v = std::stoi(s);
        } catch (...) {
          throw engine::input_error("--threads: '" + s + "' is not an integer");
        }
        if (v < 1) throw engine::input_error("--threads must be at least 1, got " + s);
        th.push_back(v);
      }
      std::vector<engine::backend_kind> bk;
      for (const auto& s : split_list(bench_backends)) bk.push_back(engine::backend_from_name(s));
      return apps::run_search_benchmark(sz, th, bk, seconds, bench_out);
    }
  } catch (const engine::input_error& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("internal error: {}", e.what());
    return 1;
  }
  return 0;
}
