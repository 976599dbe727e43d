/// \file case_run.cpp
/// `swsph run`: options, checks, the step loop with its outputs, signals and exit statuses (case_run.hpp).
#include "apps/swsph/case_run.hpp"

#include <spdlog/spdlog.h>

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
#include "components/neighbours.hpp"
#include "components/particle.hpp"
#include "components/shallow_water.hpp"
#include "engine/comm.hpp"
#include "engine/error.hpp"
#include "engine/halo_exchange.hpp"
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

#include <spdlog/spdlog.h>

namespace swsph::apps {

int resolved_threads(int requested) {
  if (requested < 0) throw engine::input_error("--threads must be at least 1, got " + std::to_string(requested));
  if (requested == 0) return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return requested;
}

namespace {

/// Exit status of a run that lost water (outputs complete, but the result must not be trusted).
constexpr int exit_lost_water = 4;
/// Largest |balance error| a run may end with and still count as conserving mass (a float build rounds each
/// split's masses to 6e-8, so it gets a tolerance scaled to its precision).
constexpr double balance_tolerance = sizeof(real) == sizeof(float) ? 1e-5 : 1e-9;

/// The signal (SIGINT or SIGTERM) that asked the run to stop, 0 while none has.
volatile std::sig_atomic_t g_interrupt = 0;
/// Over MPI: the signal the ranks stop on, agreed after every step (the largest any rank has seen), so that
/// every rank stops after the same step.
volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop_signal(int sig) { g_interrupt = sig; }
const char* signal_name(int sig) { return sig == SIGTERM ? "SIGTERM" : "SIGINT"; }

}  // namespace

int run_case(run_options ro, engine::communicator& comm) {
  // Over several MPI ranks every rank steps its part; rank 0 writes every output from the particles of all
  // ranks, gathered in id order (simulation::gather_begin), so the files are those of one run, but for the
  // particle files: each rank writes its piece of a .pvtu (field_output.hpp). A checkpoint is the one file of a
  // run on one rank, written by rank 0; a restart reads it on every rank, on any number of ranks
  // (systems/solver/checkpoint.cpp).
  const bool root = comm.rank() == 0, dist = comm.size() > 1;
  const auto backend = engine::backend_from_name(ro.backend);
  const int threads = resolved_threads(ro.threads);
  if (ro.case_path.empty() == ro.restart.empty())
    throw engine::input_error("give either a case file or --restart CHECKPOINT");
  if (ro.checkpoint_every < 0) throw engine::input_error("--checkpoint-every must be > 0 s");
  if (ro.end < 0) throw engine::input_error("--end must be a time > 0 s");
  if (ro.end > 0) ro.sets.push_back("time.end=" + systems::format_exact(ro.end));
  // A restart continues the checkpoint's case; --end and new output times extend it (run_extension.hpp).
  // Over MPI a checkpoint every rank fails to read (a corrupt file, another case's) ends each with its message
  // and exit 2; none waits for another (restore agrees before its first exchange).
  const auto on_every_rank = [&](const engine::input_error& e) {
    spdlog::error("{}", e.what());
    return 2;
  };
  systems::case_config saved;
  if (!ro.restart.empty()) {
    std::string failed;
    try {
      saved = systems::simulation::checkpoint_case(ro.restart);
    } catch (const engine::input_error& e) {
      if (!dist) throw;
      failed = e.what();
    }
    if (dist && comm.any(!failed.empty()))
      return on_every_rank(engine::input_error(
          failed.empty() ? "checkpoint '" + ro.restart + "': another rank could not read it" : failed));
  }
  const auto cfg = ro.restart.empty() ? systems::load_case(ro.case_path, ro.sets)
                   : ro.sets.empty()  ? saved
                                      : systems::extended_case(saved, ro.sets);
  if (ro.max_memory.empty())
    systems::check_memory(cfg, systems::physical_memory_bytes(), "physical memory");
  else
    systems::check_memory(cfg, systems::parse_memory_size(ro.max_memory, "--max-memory"), "--max-memory");
  auto& out_dir = ro.out_dir;
  if (out_dir.empty())
    out_dir = ro.restart.empty() ? "out/" + cfg.name
                                 : std::filesystem::path(ro.restart).parent_path().string() + "/restart";
  if (out_dir.empty()) out_dir = ".";
  {
    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    if (ec) throw engine::input_error("cannot create output directory '" + out_dir + "': " + ec.message());
    if (root) {
      std::ofstream probe(out_dir + "/.write_test");
      if (!probe) throw engine::input_error("output directory '" + out_dir + "' is not writable");
      probe.close();
      std::filesystem::remove(out_dir + "/.write_test", ec);
    }
  }
  engine::system_registry reg;
  systems::register_solver_systems(reg);
  plugins::register_builtin_plugins(reg);
  systems::simulation sim(cfg, backend, threads, reg);
  sim.set_communicator(comm);
  sim.check_distributable();
  // SIGINT (Ctrl-C) and SIGTERM (a batch scheduler's time limit) stop the run cleanly from here on: during
  // set-up with a message, during stepping with a checkpoint and the outputs so far; exit 128 + signal. Over
  // MPI a signal to any rank (srun --signal, or kill of the ranks) stops every rank after the same step, as
  // agreed after each step, with the checkpoint of the whole run (one during set-up: after the first step).
  sim.set_interrupt(dist ? &g_stop : &g_interrupt);
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  const auto stop_signal = [&] { return static_cast<int>(dist ? g_stop : g_interrupt); };
  double mass0 = 0;
  spdlog::info("setting up '{}' from {}", cfg.name, ro.restart.empty() ? cfg.path : ro.restart);
  try {
    if (ro.restart.empty()) {
      sim.initialise();
      mass0 = sim.global_mass();
    } else {
      try {
        mass0 = sim.restore(ro.restart);
      } catch (const engine::input_error& e) {
        if (!dist) throw;
        return on_every_rank(e);  // every rank: the reading is agreed before any exchange
      }
      try {
        if (!ro.sets.empty()) systems::check_extension(saved, cfg, sim.world().clock().time);
      } catch (const engine::input_error& e) {
        if (!dist) throw;
        return on_every_rank(e);  // the same case and time on every rank
      }
      spdlog::info("restarted from {} at t = {} s (step {})", ro.restart, sim.world().clock().time,
                   sim.world().clock().step);
    }
  } catch (const engine::interrupted_error& e) {
    spdlog::warn("{} by {}: no step was run, nothing to checkpoint", e.what(), signal_name(g_interrupt));
    std::ofstream js(out_dir + "/run_summary.json");
    js << "{\"case\":\"" << cfg.name << "\",\"steps\":0,\"completed\":false,\"stopped_in\":\"set-up\",\"signal\":\""
       << signal_name(g_interrupt) << "\"}\n";
    return 128 + g_interrupt;
  }
  sim.profiler().enable_trace(!ro.trace.empty());
  // Every rank computes the same bits of a global count or sum, so all take the same branches.
  const auto global_count = [&] { return dist ? sim.global_fluid_count() : sim.fluid_count(); };
  spdlog::info("case '{}' ({}), {}-D, {} fluid particles{}, kernel {}, stabiliser {}{}, backend {} x {}", cfg.name,
               cfg.path, cfg.dimension, global_count(),
               dist ? " over " + std::to_string(comm.size()) + " MPI ranks" : "",
               cfg.kernel, cfg.stabiliser, cfg.muscl ? " + MUSCL" : "",
               sim.scheduler().name(), sim.scheduler().threads());
  spdlog::info("resolved schedule:\n{}", sim.step_pipeline().describe());
  if (root) {
    std::ofstream dot(out_dir + "/pipeline.dot");
    dot << sim.step_pipeline().dump_dot();
  }
  // Outputs exist on rank 0 only, and are written inside gathered(): every rank's particles there.
  const auto gathered = [&](auto&& write) {
    sim.gather_begin();
    if (root) write();
    sim.gather_end();
  };
  const double t_start = sim.world().clock().time;
  std::optional<systems::case_metrics> metrics;
  std::optional<systems::field_output> fields;
  // Over MPI each rank writes its piece of a frame's particle file before the gather (field_output.hpp).
  if (dist && ro.restart.empty()) systems::field_output::write_piece(cfg, out_dir, sim, 0.0, false, comm.rank());
  gathered([&] {
    metrics.emplace(cfg, out_dir);
    metrics->observe(sim, t_start, false);
    fields.emplace(cfg, out_dir, sim, ro.particles_csv, comm.size());
    if (ro.restart.empty()) fields->write(sim, 0.0, false);
  });
  // Stops: outputs, checkpoints, the end; a restarted run continues with the stops after its time.
  auto outputs = systems::output_stops(cfg);
  std::vector<double> stops = outputs;
  if (ro.checkpoint_every > 0)
    for (double t = ro.checkpoint_every; t < cfg.t_end * (1 - 1e-12); t += ro.checkpoint_every) stops.push_back(t);
  std::sort(stops.begin(), stops.end());
  stops.erase(std::unique(stops.begin(), stops.end(),
                          [&](double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, cfg.t_end); }),
              stops.end());
  auto is_output = [&](double t) {
    return std::any_of(outputs.begin(), outputs.end(),
                       [&](double v) { return std::abs(v - t) <= 1e-9 * std::max(1.0, cfg.t_end); });
  };
  auto is_checkpoint = [&](double t) {
    if (ro.checkpoint_every <= 0) return false;
    const double k = std::round(t / ro.checkpoint_every);
    return k >= 1 && std::abs(k * ro.checkpoint_every - t) <= 1e-9 * std::max(1.0, cfg.t_end);
  };
  // One row per frame; a restart into the same directory keeps the rows before its time and goes on.
  const std::string balance_header = "time,total_mass,inflow_mass,outflow_mass,lost_mass,relative_drift";
  const bool balance_kept = root && t_start > 0 &&  // (rank 0 alone writes it)
                            systems::keep_series_before(out_dir + "/mass_balance.csv", balance_header, t_start);
  std::ofstream balance;
  if (root) {
    balance.open(out_dir + "/mass_balance.csv", balance_kept ? std::ios::app : std::ios::trunc);
    if (!balance_kept) balance << balance_header << "\n";
  }
  // Balance error (M − (M0 + in − out))/M0: lost mass is not accounted for, so it shows here too.
  double worst_balance = 0;
  auto balance_error = [&] {
    const auto [in, out] = sim.open_boundary_mass();
    return mass0 > 0 ? (sim.total_mass() - (mass0 + in - out)) / mass0 : 0.0;
  };
  auto log_balance = [&] {
    const double m = sim.total_mass();
    const auto [in, out] = sim.open_boundary_mass();
    const double e = balance_error();
    worst_balance = std::max(worst_balance, std::abs(e));
    char buf[240];
    std::snprintf(buf, sizeof buf, "%.10g,%.17g,%.17g,%.17g,%.17g,%.6e\n", sim.world().clock().time, m, in, out,
                  sim.lost().mass, e);
    balance << buf;
    balance.flush();
  };
  gathered(log_balance);
  // Collective over MPI (every rank's particles gathered to rank 0, which writes).
  auto checkpoint = [&](const std::string& name) {
    sim.save_checkpoint(out_dir + "/" + name, mass0);
    sim.save_checkpoint(out_dir + "/checkpoint_latest.bin", mass0);
    spdlog::info("checkpoint {}/{} at t = {} s", out_dir, name, sim.world().clock().time);
  };
  const auto t0 = std::chrono::steady_clock::now();
  std::uint64_t particle_steps = 0;
  int exit_code = 0;
  // Progress: an in-place line on a terminal, heartbeat lines when the log (stdout) or stderr goes elsewhere,
  // progress.json always.
  const std::size_t count0 = global_count();
  std::optional<systems::run_progress> progress;
  if (root)
    progress.emplace(systems::run_progress::options{out_dir, cfg.name, t_start, cfg.t_end, ro.progress_every, !ro.quiet,
                                 isatty(fileno(stderr)) != 0 && isatty(fileno(stdout)) != 0, {}, {}},
                     sim.world().clock().step, count0);
  if (root && !fields->frames().frames().empty())  // a restart into the same directory: the last frame kept
    progress->frame_written(fields->frames().frames().back().index, fields->frames().frames().back().time);
  std::size_t count = count0;  // fluid particles over every rank after the last step
  std::size_t rebalances_logged = 0;
  sim.set_step_callback([&] {
    const auto& c = sim.world().clock();
    // What every rank must agree on after a step, over MPI in one gather (it was three collectives, each a
    // point where a rank waits for the slowest): the largest signal seen (stops every rank after the same
    // step), the fluid count over the ranks, and whether rank 0 samples this step (gauges, maps).
    bool due = true;
    if (dist) {
      const auto signal = static_cast<std::uint64_t>(g_interrupt) & 0x7f;  // (signal numbers are below 128)
      const bool sample = root && (metrics->step_due(c.time) || fields->step_due(c.time));
      const auto all = comm.all_gather((static_cast<std::uint64_t>(sim.fluid_count()) << 8) | (signal << 1) |
                                       static_cast<std::uint64_t>(sample));
      std::uint64_t n = 0, top = 0;
      due = false;
      for (const auto v : all) {
        n += v >> 8;
        top = std::max(top, (v >> 1) & 0x7f);
        due = due || (v & 1) != 0;
      }
      if (g_stop == 0) g_stop = static_cast<std::sig_atomic_t>(top);
      count = static_cast<std::size_t>(n);
    } else {
      count = sim.fluid_count();
    }
    if (const auto* d = sim.distributed_state(); d && root && !ro.quiet)
      for (; rebalances_logged < d->balance.records.size(); ++rebalances_logged) {
        const auto& e = d->balance.records[rebalances_logged];
        spdlog::info("rebalanced at step {}: load imbalance {:.3f} -> {:.3f} ({} rows moved)", e.step, e.before,
                     e.after, e.rows);
      }
    // Gauges and maps sample some steps only; over MPI the particles are gathered for those.
    if (root) progress->after_step(c.time, c.dt, c.step, count);
    if (due)
      gathered([&] {
        metrics->after_step(sim);
        fields->after_step(sim);
      });
  });
  auto end_progress = [&](int status) {
    const auto& c = sim.world().clock();
    if (root) progress->finish(status, c.time, c.dt, c.step, count);
  };
  try {
    for (std::size_t k = 0; k < stops.size(); ++k) {
      if (stops[k] <= t_start + 1e-9 * std::max(1.0, cfg.t_end)) continue;
      const auto steps_before = sim.world().clock().step;
      const auto n = count;
      sim.advance_to(stops[k]);
      particle_steps += (sim.world().clock().step - steps_before) * n;
      if (sim.interrupted()) {
        spdlog::warn("interrupted by {} at t = {} s (step {}): writing a checkpoint and the outputs so far",
                     signal_name(stop_signal()), sim.world().clock().time, sim.world().clock().step);
        char name[64];
        std::snprintf(name, sizeof name, "checkpoint_step%06llu.bin",
                      static_cast<unsigned long long>(sim.world().clock().step));
        checkpoint(name);
        exit_code = 128 + stop_signal();
        break;
      }
      const bool last = k + 1 == stops.size();
      if (root) progress->clear_line();
      if (is_output(stops[k]) && dist)
        systems::field_output::write_piece(cfg, out_dir, sim, stops[k], last, comm.rank());
      if (is_output(stops[k]))
        gathered([&] {
          metrics->observe(sim, stops[k], last);
          fields->write(sim, stops[k], last);
          progress->frame_written(fields->frames().frame_at(stops[k]), stops[k]);
          log_balance();
        });
      if ((is_checkpoint(stops[k]) && !last) || (last && ro.checkpoint_every > 0)) {  // the end too: to extend
        char name[64];
        std::snprintf(name, sizeof name, "checkpoint_t%.6g.bin", stops[k]);
        checkpoint(name);
      }
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double done = (stops[k] - t_start) / std::max(1e-300, cfg.t_end - t_start);
      if (!ro.quiet)
        spdlog::info("t = {:.4g} / {:.4g} s, step {}, dt {:.3g} s, {} particles, {:.3g} particle-steps/s, ETA {:.0f} s",
                     stops[k], cfg.t_end, sim.world().clock().step, sim.world().clock().dt, count,
                     el > 0 ? static_cast<double>(particle_steps) / el : 0.0,
                     done > 0 ? el * (1 - done) / done : 0.0);
    }
  } catch (const engine::simulation_error& e) {
    if (dist) comm.abort(3, e.what());  // the other ranks would wait in the next collective
    spdlog::error("{}", e.what());
    exit_code = 3;
    try {
      checkpoint("checkpoint_failed.bin");  // the state that failed, for diagnosis
    } catch (const std::exception& ce) {
      spdlog::error("{}", ce.what());
    }
  } catch (const engine::input_error&) {  // e.g. an output that cannot be written: exit 2 (main)
    end_progress(2);
    throw;
  } catch (const std::exception&) {  // exit 1 (main)
    end_progress(1);
    throw;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (exit_code == 3) fields->write(sim, sim.world().clock().time, true);
  // Over several ranks: the load balance's log and the per-rank table of the systems that move rows.
  const std::string dist_table = sim.distributed_timing_table();
  const auto* dist_state = sim.distributed_state();
  std::string balance_json;
  if (dist_state) {
    const auto& b = dist_state->balance;
    balance_json = ",\"imbalance_checks\":" + std::to_string(b.checks) +
                   ",\"rebalances\":" + std::to_string(b.records.size()) + ",\"max_imbalance\":" +
                   systems::format_exact(b.max_imbalance) + ",\"last_imbalance\":" +
                   systems::format_exact(b.last_imbalance);
    double after = 0;
    for (const auto& e : b.records) after = std::max(after, e.after);
    balance_json += ",\"max_imbalance_after_rebalance\":" + systems::format_exact(after);
    // Steps whose depth solve grew a support past the halo radius near a cut (engine::extend_halo).
    balance_json += ",\"halo_extensions\":" + std::to_string(dist_state->halo_extensions);
    // Halo builds that chose the rows, and those that sent the kept rows again (mpi.halo_margin).
    balance_json += ",\"halo_rebuilds\":" + std::to_string(dist_state->halo_rebuilds) +
                    ",\"halo_kept_steps\":" + std::to_string(dist_state->halo_kept_steps);
    if (root)
      spdlog::info("load balance: {} checks, {} rebalances, largest imbalance {:.3f}, last {:.3f}", b.checks,
                   b.records.size(), b.max_imbalance, b.last_imbalance);
  }
  // Water lost: removed other than through an open boundary, through a wall, or a balance error.
  bool conserved = true;
  gathered([&] {
    worst_balance = std::max(worst_balance, std::abs(balance_error()));
    const auto gone = sim.lost();
    const double crossings = sim.counter_total("wall_crossings");
    conserved = gone.particles == 0 && crossings == 0 && worst_balance <= balance_tolerance;
    if (!conserved) {
      spdlog::error("water lost: {} fluid particles ({:.6g} kg, {:.3e} of the initial mass) left other than through "
                    "an open boundary, {} wall crossings, largest mass balance error {:.3e} (tolerance {:g}); "
                    "see mass_balance.csv",
                    gone.particles, gone.mass, mass0 > 0 ? gone.mass / mass0 : 0.0, crossings, worst_balance,
                    balance_tolerance);
      if (exit_code == 0) exit_code = exit_lost_water;
    }
    metrics->record_counts(sim);  // the final state, also when the run stopped between outputs
    metrics->set("wall_seconds", wall);
    metrics->set("steps", static_cast<double>(sim.world().clock().step));
    metrics->set("mass_balance_error", worst_balance);
    metrics->write_json();
    {
      std::ofstream js(out_dir + "/run_summary.json");
      js << "{\"case\":\"" << cfg.name << "\",\"backend\":\"" << sim.scheduler().name()
         << "\",\"threads\":" << sim.scheduler().threads() << ",\"steps\":" << sim.world().clock().step
         << ",\"time\":" << sim.world().clock().time << ",\"wall_seconds\":" << wall
         << ",\"particle_steps_per_second\":" << (wall > 0 ? static_cast<double>(particle_steps) / wall : 0.0)
         << ",\"fluid_particles\":" << sim.fluid_count() << (dist ? ",\"ranks\":" + std::to_string(comm.size()) : "")
         << balance_json
         // Rows sent to another owner after the integration, over every rank (a cut through a lattice column
         // sends rows across it by round-off).
         << (dist ? ",\"migrated_rows\":" +
                        std::to_string(static_cast<std::uint64_t>(sim.counter_total("migrated_rows")))
                  : std::string())
         << ",\"completed\":" << (exit_code == 0 ? "true" : "false")
         << ",\"mass_conserved\":" << (conserved ? "true" : "false") << ",\"lost_particles\":" << gone.particles
         << ",\"lost_mass\":" << gone.mass << ",\"mass_balance_error\":" << worst_balance
         << ",\"wall_crossings\":" << crossings << ",\"exit_status\":" << exit_code << "}\n";
    }
    if (!ro.trace.empty()) sim.profiler().write_chrome_trace(ro.trace);
    if (!ro.quiet) std::printf("%s%s%s", dist ? "rank 0:\n" : "", sim.profiler().table().c_str(), dist_table.c_str());
    std::printf("metrics (%s/metrics.json):\n", out_dir.c_str());
    for (const auto& [k, v] : metrics->values()) std::printf("  %-36s %.6g\n", k.c_str(), v);
    const double m = sim.total_mass();
    const auto [m_in, m_out] = sim.open_boundary_mass();
    spdlog::info("{} steps in {:.2f} s wall ({:.3g} particle-steps/s); mass {:.10g} kg (in {:.6g}, out {:.6g}), "
                 "balance error {:.3e}; outputs in {}",
                 sim.world().clock().step, wall, wall > 0 ? static_cast<double>(particle_steps) / wall : 0.0, m, m_in,
                 m_out, mass0 > 0 ? (m - (mass0 + m_in - m_out)) / mass0 : 0.0, out_dir);
  });
  if (dist && comm.any(!conserved) && exit_code == 0) exit_code = exit_lost_water;
  end_progress(exit_code);  // last, so that "completed" means every output is written
  return exit_code;
}

}  // namespace swsph::apps
