/// \file main.cpp
/// `swsph`: run a case, describe the build, benchmark the neighbour search.
///   swsph run CASE [--out DIR] [--threads N] [--backend serial|openmp|tbb] [--set k=v]... [--quiet]
///   swsph info [--case CASE]   (build, backends, registered systems and plug-ins)
///   swsph info --keys          (every case-file table and key, Markdown: docs/case_reference.md)
///   swsph bench-search [--sizes 1e4,1e5,1e6] [--threads 1,2] [--backend openmp,tbb] [--out FILE]
///   mpirun -np N swsph decompose CASE [--method bisection|hilbert] [--weight particles|neighbours] [--check]
///     (the case's set-up split among N ranks: owned particles, halos, bytes, times; apps/swsph/case_decompose.hpp)
/// Under mpirun with more than one rank, `run` steps one part of the case per rank (rank 0 writes the outputs of
/// the whole run, each rank its piece of the particle files; --checkpoint-every writes the one checkpoint of a
/// one-rank run, --restart reads one of any rank count; plug-ins not marked for MPI are refused), `decompose`
/// and `info` run, and every other command is refused with exit 2. A rank that fails ends all ranks
/// (MPI_Abort) with its message and status, so none waits for ever; a checkpoint no rank can read ends each
/// with its message (exit 2).
/// Bad input (missing case, unknown backend, --threads 0, malformed case) -> message naming it, exit 2.
/// A run that reaches an invalid state (NaN) -> message naming particle, step and time, outputs kept, exit 3.
/// SIGINT / SIGTERM -> checkpoint and outputs so far (or, during set-up, a message), exit 130 / 143.
/// A run that lost water (fluid removed other than through an open boundary, a wall crossed, or a balance
/// error over 1e-9) -> message, "mass_conserved": false in run_summary.json, exit 4.

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>
#include <tbb/version.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <unistd.h>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <new>
#include <optional>
#include <thread>

#include "apps/swsph/case_benchmark.hpp"
#include "apps/swsph/case_decompose.hpp"
#include "apps/swsph/case_prepare.hpp"
#include "apps/swsph/case_run.hpp"
#include "apps/swsph/search_benchmark.hpp"
#include "components/neighbours.hpp"
#include "components/particle.hpp"
#include "components/shallow_water.hpp"
#include "engine/comm.hpp"
#include "engine/error.hpp"
#include "engine/neighbour_list.hpp"
#include "engine/profiler.hpp"
#include "engine/real.hpp"
#include "engine/scheduler.hpp"
#include "systems/plugins/plugin_list.hpp"
#include "systems/setup/initial_particles.hpp"
#include "systems/solver/memory_estimate.hpp"
#include "systems/output/atomic_file.hpp"
#include "systems/solver/run_extension.hpp"
#include "systems/solver/simulation.hpp"
#include "systems/validation/case_metrics.hpp"
#include "systems/output/field_output.hpp"
#include "systems/output/output_frames.hpp"
#include "systems/output/run_progress.hpp"

namespace {

using namespace swsph;

struct common_options {
  int threads = 0;  // 0 = all hardware threads
  std::string backend = "openmp";
};


std::vector<std::string> split_list(const std::string& s);

/// Parses "1,2" into thread counts >= 1.
std::vector<int> parse_threads(const std::string& list) {
  std::vector<int> out;
  for (const auto& s : split_list(list)) {
    int v = 0;
    try {
      v = std::stoi(s);
    } catch (...) {
      throw engine::input_error("--threads: '" + s + "' is not an integer");
    }
    if (v < 1) throw engine::input_error("--threads must be at least 1, got " + s);
    out.push_back(v);
  }
  return out;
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


int cmd_info(const std::string& case_path, bool keys, engine::communicator& comm) {
  if (keys) {
    std::fputs(systems::case_key_reference().c_str(), stdout);
    return 0;
  }
  std::printf("swsph %s\n", "0.1.0");
  std::printf("build: %s, real = %s, -march=native %s\n", SWSPH_BUILD_TYPE, real_name,
              SWSPH_NATIVE_FLAG ? "on" : "off");
  std::printf("backends: serial, openmp (OpenMP %d), tbb (oneTBB %s); hardware threads: %u\n", _OPENMP,
              TBB_VERSION_STRING, std::thread::hardware_concurrency());
  if (engine::mpi_built())
    std::printf("MPI: built with %s and Zoltan (SWSPH_MPI=ON); this process: %s\n",
                engine::mpi_library_version().c_str(), comm.describe().c_str());
  else
    std::printf("MPI: not built (SWSPH_MPI=OFF: install libopenmpi-dev and libtrilinos-zoltan-dev, reconfigure)\n");
  engine::system_registry reg;
  systems::register_solver_systems(reg);
  plugins::register_builtin_plugins(reg);
  std::printf("registered systems:\n");
  for (const auto* e : reg.entries())
    std::printf("  %-20s [%s] %s\n", e->name.c_str(), e->origin.c_str(), e->description.c_str());
  std::printf("plug-ins (enable with plugins = [\"name\"] in a case, keys in [plugin.name]):\n");
  for (const auto* p : reg.plugins()) {
    std::string systems;
    for (const auto& s : p->systems) systems += (systems.empty() ? "" : ", ") + s;
    std::printf("  %-20s %s\n    systems: %s\n", p->name.c_str(), p->description.c_str(), systems.c_str());
    for (const auto& k : p->keys)
      std::printf("    %-18s %s: %s\n", k.name.c_str(), std::string(engine::parameter_kind_name(k.kind)).c_str(),
                  k.description.c_str());
  }
  if (case_path.empty()) {
    std::printf("(give --case CASE for the schedule and DOT graph of a case)\n");
    return 0;
  }
  const auto cfg = systems::load_case(case_path);
  systems::simulation sim(cfg, engine::backend_kind::serial, 1, reg);
  sim.initialise();
  std::printf("schedule of %s:\n%s", cfg.name.c_str(), sim.step_pipeline().describe().c_str());
  std::printf("pipeline graph (DOT):\n%s", sim.step_pipeline().dump_dot().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // MPI (when the build has it and mpirun started this process) is initialised before anything else.
  std::unique_ptr<engine::communicator> comm;
  try {
    comm = engine::make_communicator(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "swsph: %s\n", e.what());
    return 1;
  }
  if (comm->size() > 1) {
    spdlog::set_pattern("[rank " + std::to_string(comm->rank()) + "] [%^%l%$] %v");
    if (comm->rank() != 0) spdlog::set_level(spdlog::level::warn);
  }
  CLI::App app{"swsph: shallow-water SPH (Vacondio SPH-SWE) on an ECS task-graph engine"};
  app.require_subcommand(1);
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, off")->capture_default_str();
  common_options o;

  auto* run = app.add_subcommand("run", "run a case file");
  apps::run_options ro;
  run->add_option("case", ro.case_path, "path to case.toml (or give --restart)");
  run->add_option("--out", ro.out_dir, "output directory (default out/<case name>)");
  run->add_flag("--quiet", ro.quiet, "no progress lines or timing table");
  run->add_flag("--particles-csv", ro.particles_csv, "write the fluid particles as particles_NNNN.csv at each output ([output] columns, with x, y)");
  run->add_option("--checkpoint-every", ro.checkpoint_every, "write DIR/checkpoint_t<T>.bin every T s of simulated time");
  run->add_option("--progress-every", ro.progress_every,
                  "without a terminal, a progress line every S s of wall time; DIR/progress.json then too")
      ->capture_default_str();
  run->add_option("--restart", ro.restart, "continue the run saved in this checkpoint");
  run->add_option("--max-memory", ro.max_memory,
                  "refuse a case whose estimated memory exceeds this size (8G, 512M; default: physical memory)");
  run->add_option("--end", ro.end, "end time [s] (with --restart: continue the run to this later time)");
  run->add_option("--threads", o.threads, "worker threads (default: all hardware threads)");
  run->add_option("--backend", o.backend, "serial, openmp or tbb")->capture_default_str();
  run->add_option("--set", ro.sets, "override a case key: table.key=value (repeatable)");
  run->add_option("--trace", ro.trace, "write a Chrome-trace JSON of every system call");

  auto* prep = app.add_subcommand("prepare", "build a case's particles, walls and bed without running; report them");
  apps::case_prepare_options po;
  prep->add_option("case", po.case_path, "path to case.toml")->required();
  prep->add_option("--out", po.out_dir, "output directory (default out/<case name>/prepare)");
  prep->add_option("--set", po.overrides, "override a case key (repeatable)");
  prep->add_option("--threads", po.threads, "worker threads (default: all hardware threads)");

  auto* info = app.add_subcommand("info", "build options, backends, registered systems, DOT graph");
  std::string info_case;
  info->add_option("--case", info_case, "describe the pipeline of this case");
  bool info_keys = false;
  info->add_flag("--keys", info_keys, "print every case-file table and key (Markdown, as docs/case_reference.md)");

  auto* cbench = app.add_subcommand("bench", "whole-step throughput of a case: particle-steps/s and R/C/A table");
  apps::case_benchmark_options cb;
  std::string cb_threads = "1,2", cb_backends = "openmp,tbb";
  cbench->add_option("case", cb.case_path, "path to case.toml")->required();
  cbench->add_option("--steps", cb.steps, "measured steps")->capture_default_str();
  cbench->add_option("--warmup", cb.warmup, "steps before measuring")->capture_default_str();
  cbench->add_option("--from", cb.from, "simulated time [s] reached (untimed) before the warm-up")
      ->check(CLI::NonNegativeNumber);
  cbench->add_option("--to", cb.to, "measure until this simulated time [s] instead of --steps")
      ->check(CLI::NonNegativeNumber);
  cbench->add_option("--threads", cb_threads, "thread counts")->capture_default_str();
  cbench->add_option("--backend", cb_backends, "backends")->capture_default_str();
  cbench->add_option("--set", cb.overrides, "override a case key (repeatable)");
  cbench->add_option("--out", cb.out_dir, "write bench.json here");

  auto* decompose = app.add_subcommand("decompose", "split a case's set-up among the MPI ranks: owned, halo, costs");
  apps::case_decompose_options dco;
  decompose->add_option("case", dco.case_path, "path to case.toml")->required();
  decompose->add_option("--method", dco.method, "bisection (straight cuts between the particles) or hilbert (space-filling curve)")->capture_default_str();
  decompose->add_option("--weight", dco.weight, "particles, or neighbours (pair cost)")->capture_default_str();
  decompose->add_flag("--check", dco.check, "verify every halo against the whole set (exit 3 if one is short)");
  decompose->add_option("--out", dco.out_dir, "write decompose.json here (default out/<case name>/decompose)");
  decompose->add_option("--set", dco.overrides, "override a case key (repeatable)");
  decompose->add_option("--threads", dco.threads, "worker threads per rank for the set-up")->capture_default_str();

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
    return comm->rank() == 0 ? app.exit(e) : (e.get_exit_code());
  }
  // A failure on one rank of several ends them all (MPI_Abort), so none waits in a collective for ever.
  const auto fail = [&](int status, const std::string& why) {
    if (comm->size() > 1) comm->abort(status, why);
    spdlog::error("{}", why);
    return status;
  };
  try {
    if (comm->size() > 1 && !*decompose && !*info && !*run) {
      if (comm->rank() == 0)
        spdlog::error("'{}' on {} ranks: only run, decompose and info run over several MPI ranks; run it on one rank",
                      app.get_subcommands().front()->get_name(), comm->size());
      return 2;
    }
    if (*decompose) return apps::run_case_decompose(dco, *comm);
    const auto lvl = spdlog::level::from_str(log_level);
    if (lvl == spdlog::level::off && log_level != "off")
      throw engine::input_error("unknown --log-level '" + log_level + "'");
    spdlog::set_level(lvl);
    if (o.threads < 0 || (run->count("--threads") && o.threads == 0))
      throw engine::input_error("--threads must be at least 1, got " + std::to_string(o.threads));
    if (*run) {
      ro.threads = o.threads;
      ro.backend = o.backend;
      return apps::run_case(ro, *comm);
    }
    if (*info) return comm->rank() == 0 ? cmd_info(info_case, info_keys, *comm) : 0;
    if (*prep) {
      po.threads = apps::resolved_threads(po.threads);  // 0: all hardware threads, as documented
      return apps::run_case_prepare(po);
    }
    if (*cbench) {
      cb.threads = parse_threads(cb_threads);
      cb.backends.clear();
      for (const auto& s : split_list(cb_backends)) cb.backends.push_back(engine::backend_from_name(s));
      if (cb.steps < 1) throw engine::input_error("--steps must be at least 1");
      if (cb.to > 0 && cb.to <= cb.from) throw engine::input_error("--to must be later than --from");
      return apps::run_case_benchmark(cb);
    }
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
      const std::vector<int> th = parse_threads(bench_threads);
      std::vector<engine::backend_kind> bk;
      for (const auto& s : split_list(bench_backends)) bk.push_back(engine::backend_from_name(s));
      return apps::run_search_benchmark(sz, th, bk, seconds, bench_out);
    }
  } catch (const engine::input_error& e) {
    return fail(2, e.what());
  } catch (const std::bad_alloc&) {
    return fail(2, "out of memory: the case needs more than this machine can give (the estimate checked before "
                   "set-up does not count particles added by splitting or plug-in columns); coarsen the spacing");
  } catch (const std::exception& e) {
    return fail(1, std::string("internal error: ") + e.what());
  }
  return 0;
}
